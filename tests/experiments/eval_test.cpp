// imb eval: the trace is the true trajectory, in round-trip-exact doubles, and
// the actor's action is scaled by the blob's action_scale.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/example_blob.hpp"
#include "sim/cartpole.hpp"
#include "tools/experiments/report_commands.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<TraceRow> parse_trace(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,step,x,x_dot,theta,theta_dot,force_n");
  std::vector<TraceRow> rows;
  while (std::getline(in, line)) {
    TraceRow r;
    char* p = line.data();
    r.episode = static_cast<int>(std::strtol(p, &p, 10));
    r.step = static_cast<int>(std::strtol(p + 1, &p, 10));
    r.state.resize(4);
    double* fields[] = {&r.state[0], &r.state[1], &r.state[2], &r.state[3], &r.actuator};
    for (double* f : fields) {
      EXPECT_EQ(*p, ',');
      *f = std::strtod(p + 1, &p);
    }
    EXPECT_EQ(*p, '\0') << line;
    rows.push_back(r);
  }
  return rows;
}

TEST(Eval, TraceRoundTripsEveryDoubleExactly) {
  const auto blob = encode_blob(make_example_blob(7));
  EvalOptions o;
  o.episodes = 3;
  o.seed = 5;
  o.record_trace = true;
  const EvalResult r = evaluate_blob(blob, o);
  ASSERT_EQ(r.lengths.size(), 3u);
  std::size_t total = 0;
  for (int l : r.lengths) total += static_cast<std::size_t>(l);
  ASSERT_EQ(r.trace.size(), total);

  const fs::path file = test::fresh_dir("trace") / "trace.csv";
  write_trace_csv(file, r);
  const auto back = parse_trace(file);
  ASSERT_EQ(back.size(), r.trace.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(back[i].episode, r.trace[i].episode);
    EXPECT_EQ(back[i].step, r.trace[i].step);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_TRUE(same_bits(back[i].state[k], r.trace[i].state[k]));
    EXPECT_TRUE(same_bits(back[i].actuator, r.trace[i].actuator));
  }
}

TEST(Eval, TraceIsTheTrajectoryOfThePlantUnderTheLoggedForces) {
  const auto blob = encode_blob(make_example_blob(11));
  EvalOptions o;
  o.episodes = 2;
  o.record_trace = true;
  o.friction = 0.1;
  const EvalResult r = evaluate_blob(blob, o);
  const fs::path file = test::fresh_dir("replay") / "trace.csv";
  write_trace_csv(file, r);
  const auto rows = parse_trace(file);  // replay from what a user would read back
  plant::CartPoleParams params;
  params.friction = 0.1;
  int checked = 0;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    if (rows[i + 1].episode != rows[i].episode) continue;
    const plant::CartPoleState next = plant::cartpole_dynamics(
        params, {rows[i].state[0], rows[i].state[1], rows[i].state[2], rows[i].state[3]}, rows[i].actuator);
    // Not bit-exact: with -march=native GCC contracts a*b+c into FMAs
    // differently depending on where the plant is inlined, so replaying in
    // another translation unit may differ in the last bit. Exactness of the
    // file itself is the round-trip test's job.
    ASSERT_NEAR(next.x, rows[i + 1].state[0], 1e-12) << "row " << i;
    ASSERT_NEAR(next.x_dot, rows[i + 1].state[1], 1e-12) << "row " << i;
    ASSERT_NEAR(next.theta, rows[i + 1].state[2], 1e-12) << "row " << i;
    ASSERT_NEAR(next.theta_dot, rows[i + 1].state[3], 1e-12) << "row " << i;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(rows.size()) - o.episodes);
}

// An actor whose output is exactly 0.25 whatever the state (all weights and
// biases zero: tanh(0) = 0, then physical = 0·1 + 0.25).
HostBlob constant_actor_blob(float action_scale) {
  HostBlob b = make_example_blob(3);
  b.action_scale = action_scale;
  for (HostNetwork& n : b.networks) {
    if (n.role != Role::actor) continue;
    for (HostLayer& l : n.layers) {
      std::fill(l.weight.begin(), l.weight.end(), 0.0f);
      std::fill(l.bias.begin(), l.bias.end(), 0.0f);
    }
    n.output_scale = {1.0f};
    n.output_offset = {0.25f};
  }
  return b;
}

TEST(Eval, ForceIsActionScaleTimesActionAndLengthsMatchAnIndependentRollout) {
  EvalOptions o;
  o.episodes = 4;
  o.seed = 99;
  o.record_trace = true;
  const EvalResult r = evaluate_blob(encode_blob(constant_actor_blob(8.0f)), o);
  for (const TraceRow& row : r.trace) ASSERT_EQ(row.actuator, 2.0);  // 8 N · 0.25

  // Same resets (same generator, same draw order), constant 2 N, Gym's limits.
  std::mt19937_64 rng(99);
  plant::CartPole resetter;
  const plant::CartPoleParams p;
  for (int episode = 0; episode < 4; ++episode) {
    plant::CartPoleState s = resetter.reset(rng);
    int steps = 0;
    do {
      s = plant::cartpole_dynamics(p, s, 2.0);
      ++steps;
    } while (std::abs(s.x) <= p.x_limit && std::abs(s.theta) <= p.theta_limit && steps < p.max_steps);
    EXPECT_EQ(r.lengths[episode], steps) << "episode " << episode + 1;
  }
}

TEST(Eval, SameSeedSameLengthsOtherSeedOtherStarts) {
  const auto blob = encode_blob(make_example_blob(5));
  EvalOptions o;
  o.episodes = 3;
  o.record_trace = true;
  const EvalResult a = evaluate_blob(blob, o), b = evaluate_blob(blob, o);
  EXPECT_EQ(a.lengths, b.lengths);
  o.seed = 1;
  const EvalResult c = evaluate_blob(blob, o);
  EXPECT_FALSE(same_bits(a.trace.front().state[0], c.trace.front().state[0]));
}

TEST(Eval, FixedPointTwinRunsTheFixed16ActorCloseToTheFloatOne) {
  // The committed example blob and its quantised twin (tests/data/README.md).
  const fs::path data = IMB_TEST_DATA_DIR;
  EvalOptions o;
  o.episodes = 5;
  o.record_trace = true;
  const EvalResult f = evaluate_blob(read_file((data / "example_actor_float.imb").string()), o);
  o.fixed = true;
  const EvalResult q = evaluate_blob(read_file((data / "example_actor_fixed.imb").string()), o);
  EXPECT_FALSE(f.fixed_point);
  EXPECT_TRUE(q.fixed_point);
  // Same seed, same reset states: the first force of every episode differs only
  // by quantisation error (well under 1 % of the 20 N range).
  int compared = 0;
  for (const TraceRow& a : f.trace)
    for (const TraceRow& b : q.trace)
      if (a.step == 0 && b.step == 0 && a.episode == b.episode) {
        EXPECT_EQ(a.state[0], b.state[0]);
        EXPECT_NEAR(a.actuator, b.actuator, 0.2) << "episode " << a.episode;
        ++compared;
      }
  EXPECT_EQ(compared, 5);
}

TEST(Eval, TheCommittedTrainedBlobBalancesForTheWholeEpisode) {
  // tests/data/TRAINED.md: this actor held the pole for 2000 steps in 100/100 episodes, within
  // 0.05 rad of upright (issue 9's control-quality goal; the limit is 0.2095).
  const fs::path blob = fs::path(IMB_TEST_DATA_DIR) / "trained_cartpole.imb";
  EvalOptions o;
  o.episodes = 10;
  o.seed = 3;
  const EvalResult r = evaluate_blob(read_file(blob.string()), o);
  for (int length : r.lengths) EXPECT_EQ(length, plant::CartPoleParams{}.max_steps);
  EXPECT_LT(r.worst_abs_theta, 0.07);
  EXPECT_LT(r.worst_abs_x, 1.0);
}

std::string error_of(const std::vector<std::uint8_t>& blob, const EvalOptions& o) {
  try {
    evaluate_blob(blob, o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Eval, RefusedBlobsReportTheStatusName) {
  auto blob = encode_blob(make_example_blob(1));
  EvalOptions o;
  o.episodes = 1;
  EXPECT_EQ(error_of(blob, o), "(no error)");
  auto corrupt = blob;
  corrupt[corrupt.size() / 2] ^= 0x40;
  EXPECT_EQ(error_of(corrupt, o).rfind("crc_mismatch", 0), 0u);
  EXPECT_EQ(error_of({blob.begin(), blob.begin() + 100}, o).rfind("truncated", 0), 0u);
  o.fixed = true;  // a float blob is not a fixed-point one
  EXPECT_EQ(error_of(blob, o).rfind("number_type_mismatch", 0), 0u);
}

}  // namespace
}  // namespace imb
