// `imb ve fit` through the built imb on a log made here from the cart-pole
// simulator as a data logger on a real system would record it: an
// exploratory policy (LQR + Gaussian action noise), sensor noise on every
// logged state, dropped samples (gaps) and episode restarts. The fitted VE
// must predict noise-free steps far better than "no change", the blob must
// carry its bound, the report must count the log's runs, and a bad row is
// refused naming its line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "sim/cartpole.hpp"
#include "sim/lqr.hpp"
#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/host_forward.hpp"

namespace {
namespace fs = std::filesystem;
using imb::plant::CartPoleParams;
using imb::plant::CartPoleState;

const std::string kBase = std::string(IMB_TEST_DATA_DIR) + "/trained_cartpole.imb";

struct Log {
  std::string csv;
  int rows = 0, runs = 0;
};

// `rows` logged transitions; `bad_action_row` >= 0 writes action 1.5 there.
Log make_log(int rows, std::uint64_t seed, int bad_action_row = -1) {
  const CartPoleParams p;
  const auto k = imb::plant::lqr_gains(p);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> action_noise(0.0, 0.3), sensor(0.0, 1e-4);
  std::uniform_real_distribution<double> start(-0.05, 0.05), drop(0.0, 1.0);
  Log log;
  log.csv = "x,x_dot,theta,theta_dot,action,next_x,next_x_dot,next_theta,next_theta_dot\n";
  CartPoleState s{start(rng), start(rng), start(rng), start(rng)};
  auto measure = [&](const CartPoleState& t) {
    return std::array<double, 4>{t.x + sensor(rng), t.x_dot + sensor(rng), t.theta + sensor(rng), t.theta_dot + sensor(rng)};
  };
  std::array<double, 4> seen = measure(s);
  bool continues = false;
  for (int line = 0; log.rows < rows; ++line) {
    double a = -(k[0] * seen[0] + k[1] * seen[1] + k[2] * seen[2] + k[3] * seen[3]) + action_noise(rng);
    a = std::max(-1.0, std::min(1.0, a));
    const CartPoleState next = imb::plant::cartpole_dynamics(p, s, p.force_mag * a);
    const std::array<double, 4> seen_next = measure(next);
    if (drop(rng) >= 0.02) {  // 2% of the samples never reach the log
      char row[512];
      std::snprintf(row, sizeof row, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", seen[0], seen[1], seen[2],
                    seen[3], log.rows == bad_action_row ? 1.5 : a, seen_next[0], seen_next[1], seen_next[2],
                    seen_next[3]);
      log.csv += row;
      log.runs += continues ? 0 : 1;
      ++log.rows;
      continues = true;
    } else {
      continues = false;
    }
    s = next;
    seen = seen_next;
    if (std::fabs(s.x) > 2.0 || std::fabs(s.theta) > 0.18 || line % 400 == 399) {  // an operator's restart
      s = {start(rng), start(rng), start(rng), start(rng)};
      seen = measure(s);
      continues = false;
    }
  }
  return log;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(VeFitCli, FitsAVeFromANoisyGappyLogIntoTheBlob) {
  const fs::path dir = imb_test::fresh_dir("ve_fit/fit");
  const Log log = make_log(6000, 3);
  write(dir / "log.csv", log.csv);
  const auto r = imb_test::imb({"ve", "fit", (dir / "log.csv").string(), (dir / "out.imb").string(), "--base", kBase,
                                "--members", "2", "--steps", "1500", "--horizon", "10"},
                               dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("6000 transitions in " + std::to_string(log.runs) + " runs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("k=10 RMS"), std::string::npos) << r.out;
  const imb::HostBlob blob = imb::decode_named_blob(imb::read_file((dir / "out.imb").string()), "out.imb");
  ASSERT_EQ(blob.ve_bound.size(), 4u);
  for (float b : blob.ve_bound) EXPECT_TRUE(std::isfinite(b) && b > 0.0f);
  EXPECT_NE(blob.provenance.find("+ve fit log="), std::string::npos) << blob.provenance;
  const imb::HostNetwork* ve = blob.find(imbrt::Role::ve);
  ASSERT_NE(ve, nullptr);
  // Fresh noise-free steps the fit never saw: the VE beats "no change" by far on every channel.
  const CartPoleParams p;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<double, 4> err{}, still{};
  for (int i = 0; i < 500; ++i) {
    const CartPoleState s{0.5 * u(rng), 0.5 * u(rng), 0.08 * u(rng), 0.5 * u(rng)};
    const double a = 0.8 * u(rng);
    const CartPoleState n = imb::plant::cartpole_dynamics(p, s, p.force_mag * a);
    const std::vector<float> in{static_cast<float>(s.x), static_cast<float>(s.x_dot), static_cast<float>(s.theta),
                                static_cast<float>(s.theta_dot), static_cast<float>(a)};
    const auto out = imb::host_forward(*ve, in).physical_output;
    const auto sa = imb::plant::as_array(s), na = imb::plant::as_array(n);
    for (int c = 0; c < 4; ++c) {
      err[c] += std::pow(out[c] - na[c], 2);
      still[c] += std::pow(sa[c] - na[c], 2);
    }
  }
  for (int c = 0; c < 4; ++c) EXPECT_LT(err[c], 0.25 * still[c]) << "channel " << c;
}

TEST(VeFitCli, ReportsTheSplitsTheChosenMemberAndTheComparedVeOnTheSameRows) {
  const fs::path dir = imb_test::fresh_dir("ve_fit/compare");
  write(dir / "log.csv", make_log(6000, 5).csv);
  const auto r = imb_test::imb({"ve", "fit", (dir / "log.csv").string(), (dir / "out.imb").string(), "--base", kBase,
                                "--members", "2", "--steps", "600", "--check-every", "200", "--horizon", "5", "10",
                                "--compare", kBase},
                               dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* want : {" validation, ", " calibration\n", "(the blob's VE)", "k=5 RMS", "k=10 RMS",
                           "step size 0.001 -> 1e-05"})
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
  EXPECT_NE(r.out.find(kBase + "'s VE on the same rows:"), std::string::npos) << r.out;
  // A blob without a VE has nothing to compare: refused before anything is fitted or written.
  const std::string no_ve = (dir / "no_ve.imb").string();
  ASSERT_EQ(imb_test::imb({"blob", "import", no_ve, "--actor", std::string(IMB_TEST_DATA_DIR) + "/pytorch_actor.onnx"}, dir)
                .exit_code,
            0);
  const auto bad = imb_test::imb({"ve", "fit", (dir / "log.csv").string(), (dir / "bad.imb").string(), "--base", kBase,
                                  "--compare", no_ve},
                                 dir);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find(no_ve + ": no VE to compare with"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.imb"));
}

TEST(VeFitCli, AnActionOutsideTheRangeIsRefusedNamingTheLine) {
  const fs::path dir = imb_test::fresh_dir("ve_fit/bad_action");
  write(dir / "log.csv", make_log(1000, 4, 500).csv);
  const auto r = imb_test::imb({"ve", "fit", (dir / "log.csv").string(), (dir / "out.imb").string(), "--base", kBase},
                               dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((dir / "log.csv").string() + " line 502: action 1.5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.imb"));
}

TEST(VeFitCli, ALogWithoutTheTransitionColumnsIsRefused) {
  const fs::path dir = imb_test::fresh_dir("ve_fit/columns");
  write(dir / "log.csv", "x,x_dot,theta,theta_dot\n0,0,0,0\n");
  const auto r = imb_test::imb({"ve", "fit", (dir / "log.csv").string(), (dir / "out.imb").string(), "--base", kBase},
                               dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((dir / "log.csv").string()), std::string::npos) << r.err;
}

}  // namespace
