// run_ve_fit: log -> training and held-out splits -> VE ensemble -> blob
// with the VE and its calibrated bound, and the held-out errors reported.
#include "tools/train/ve_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/csv_input.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/sha256.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_plant.hpp"
#include "tools/train/ve_bound.hpp"
#include "tools/train/ve_ensemble.hpp"

namespace imb::train {
namespace {

using State = std::vector<float>;

struct LoggedStep {
  State s, next;
  float action = 0;
  bool continues = false;  // s is the previous row's next state
  bool held_out = false;
};

std::vector<LoggedStep> read_log(const std::string& path, const std::string& text, const PlantShapes& plant,
                                 const VeFitOptions& opt) {
  std::vector<std::string> columns = plant.state_names;
  columns.push_back("action");
  for (const std::string& n : plant.state_names) columns.push_back("next_" + n);
  const int width = static_cast<int>(columns.size());
  std::istringstream in(text);
  const CsvTable t = read_csv(in, path, columns, width);
  if (t.columns != width)
    throw std::runtime_error(path + ": " + std::to_string(t.columns) + " columns, a transition has " + std::to_string(width));
  std::vector<LoggedStep> steps;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::vector<float>& v = t.rows[r];
    const std::size_t dim = plant.state_names.size();
    LoggedStep s;
    s.s.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(dim));
    s.next.assign(v.begin() + static_cast<std::ptrdiff_t>(dim + 1), v.begin() + static_cast<std::ptrdiff_t>(2 * dim + 1));
    s.action = v[dim];
    if (!(s.action >= -1.0f && s.action <= 1.0f))
      throw std::runtime_error(path + " line " + std::to_string(t.row_lines[r]) + ": action " + std::to_string(s.action) +
                               " outside [-1, 1] (the normalised action the actuator applied)");
    s.continues = !steps.empty() && steps.back().next == s.s;
    s.held_out = held_out_step(static_cast<std::int64_t>(r) / opt.block_rows, opt.heldout_share);
    steps.push_back(s);
  }
  return steps;
}

Transition transition_of(const LoggedStep& s) {
  Transition t{};
  for (std::size_t k = 0; k < s.s.size(); ++k) {
    t.obs[k] = s.s[k];
    t.next_obs[k] = s.next[k];
  }
  t.action = s.action;
  t.validation = s.held_out;
  return t;
}

// Offset = mean, scale = 1 / standard deviation of each state channel over
// the training rows; delta_scale the same for the change of state.
void measure_normalisation(const std::vector<LoggedStep>& steps, const PlantShapes& plant, ObsNormaliser& norm,
                           VeParams& ve) {
  const std::size_t dim = plant.state_names.size();
  std::vector<double> sum(dim), sq(dim), dsum(dim), dsq(dim);
  ve.delta_scale.assign(dim, 1.0f);
  double n = 0;
  for (const LoggedStep& s : steps) {
    if (s.held_out) continue;
    n += 1;
    for (std::size_t k = 0; k < dim; ++k) {
      const double d = static_cast<double>(s.next[k]) - s.s[k];
      sum[k] += s.s[k];
      sq[k] += static_cast<double>(s.s[k]) * s.s[k];
      dsum[k] += d;
      dsq[k] += d * d;
    }
  }
  for (std::size_t k = 0; k < dim; ++k) {
    const double mean = sum[k] / n, sd = std::sqrt(std::max(0.0, sq[k] / n - mean * mean));
    const double dmean = dsum[k] / n, dsd = std::sqrt(std::max(0.0, dsq[k] / n - dmean * dmean));
    if (!(sd > 0) || !(dsd > 0))
      throw std::runtime_error("the log's " + plant.state_names[k] +
                               " never changes: nothing to fit its dynamics from");
    norm.offset[k] = static_cast<float>(mean);
    norm.scale[k] = static_cast<float>(1.0 / sd);
    ve.delta_scale[k] = static_cast<float>(1.0 / dsd);
  }
}

double rms(const std::vector<double>& e) {
  double s = 0;
  for (double x : e) s += x * x;
  return e.empty() ? 0 : std::sqrt(s / static_cast<double>(e.size()));
}

// Per channel, the held-out error of the blob's VE run `horizon` steps from
// each logged state with the logged actions, against the log (RMS).
std::vector<double> k_step_rms(const std::vector<std::uint8_t>& blob, const std::vector<LoggedStep>& steps,
                                       int horizon, std::size_t& windows) {
  std::vector<std::size_t> starts;
  for (std::size_t j = 0; j + static_cast<std::size_t>(horizon) <= steps.size(); ++j) {
    bool ok = true;
    for (int i = 0; i < horizon && ok; ++i)
      ok = steps[j + i].held_out && (i == 0 || steps[j + i].continues);
    if (ok) starts.push_back(j);
  }
  windows = starts.size();
  const std::size_t dim = steps.empty() ? 0 : steps.front().s.size();
  std::vector<double> out(dim);
  if (starts.empty()) return out;
  InputRows state(starts.size());
  for (std::size_t w = 0; w < starts.size(); ++w) state[w].assign(steps[starts[w]].s.begin(), steps[starts[w]].s.end());
  for (int i = 0; i < horizon; ++i) {
    InputRows rows = state;
    for (std::size_t w = 0; w < starts.size(); ++w) rows[w].push_back(steps[starts[w] + i].action);
    state = run_core_network(blob, Role::ve, rows);
  }
  for (std::size_t k = 0; k < dim; ++k) {
    std::vector<double> e;
    for (std::size_t w = 0; w < starts.size(); ++w)
      e.push_back(state[w][k] - steps[starts[w] + horizon - 1].next[k]);
    out[k] = rms(e);
  }
  return out;
}

}  // namespace

int run_ve_fit(const VeFitOptions& opt) {
  if (opt.members < 1 || opt.steps < 1 || opt.batch < 1 || opt.horizon < 1 || opt.block_rows < 1 ||
      !(opt.heldout_share > 0 && opt.heldout_share < 1))
    throw cli::UsageError("--members, --steps, --batch, --horizon, --block-rows must be >= 1, --heldout in (0, 1)");
  HostBlob blob = decode_named_blob(read_file(opt.base), opt.base);
  if (blob.number_type != NumberType::float32) throw std::runtime_error(opt.base + ": not a float32 blob");
  const PlantShapes plant = plant_shapes_named(blob.plant_id);
  const int dim = static_cast<int>(plant.state_names.size());
  const PlantFacts facts = plant_facts(TrainConfig(blob.plant_id));
  const std::string log_text = read_input_file(opt.log, input_kind::kCsv);
  const std::vector<LoggedStep> steps = read_log(opt.log, log_text, plant, opt);
  ReplayBuffer train(steps.size(), dim), heldout(steps.size(), dim);
  std::size_t runs = 0;
  for (const LoggedStep& s : steps) {
    (s.held_out ? heldout : train).add(transition_of(s));
    runs += s.continues ? 0 : 1;
  }
  if (train.size() < static_cast<std::size_t>(opt.batch) || heldout.size() == 0)
    throw std::runtime_error(opt.log + ": " + std::to_string(train.size()) + " training and " +
                             std::to_string(heldout.size()) + " held-out rows: too few to fit and calibrate a VE");
  ObsNormaliser norm(dim);
  VeParams params;
  measure_normalisation(steps, plant, norm, params);

  std::mt19937_64 init_rng(opt.seed), rng0(opt.seed + 0x9e3779b97f4a7c15ULL);
  std::vector<std::mt19937_64> member_init, member_batch;
  for (int m = 1; m < opt.members; ++m) {
    member_init.emplace_back(opt.seed * 1000 + 100 + static_cast<std::uint64_t>(m));
    member_batch.emplace_back(opt.seed * 1000 + 200 + static_cast<std::uint64_t>(m));
  }
  VeEnsemble ensemble(params, norm, init_rng, std::move(member_init), std::move(member_batch));
  const double loss = ensemble.train(train, norm, rng0, opt.batch, opt.steps);
  Batch held;
  recent_into(heldout, norm, static_cast<int>(heldout.size()), held);
  const VeCalibration cal = ensemble.calibrate(held);

  // The blob: the base's networks with member 0 as its VE, and its bound.
  std::vector<HostNetwork> networks;
  for (HostNetwork& n : blob.networks) {
    if (n.role == Role::ve) continue;
    networks.push_back(std::move(n));
    if (networks.back().role == Role::actor) networks.push_back(ve_host_network(ensemble.member(0).net(), norm, params, facts));
  }
  blob.networks = std::move(networks);
  const std::string log_hash =
      sha256_hex({reinterpret_cast<const std::uint8_t*>(log_text.data()), log_text.size()}).substr(0, 16);
  const std::string suffix = " +ve fit log=" + log_hash;
  const std::size_t room = imbrt::blob::metadata::kProvenanceSize - suffix.size();
  if (blob.provenance.size() > room) {  // cut the base's text at a word, not inside one
    const std::size_t space = blob.provenance.rfind(' ', room);
    blob.provenance.resize(space == std::string::npos ? room : space);
  }
  blob.provenance += suffix;
  blob.ve_bound.clear();
  std::vector<std::uint8_t> bytes = encode_blob(blob);
  blob.ve_bound = measure_ve_bound(bytes, heldout);
  bytes = encode_blob(blob);

  std::printf("log %s: %zu transitions in %zu runs (%zu gaps or restarts); %zu training, %zu held out\n", opt.log.c_str(),
              steps.size(), runs, runs - 1, train.size(), heldout.size());
  std::printf("ensemble: %d members, %d Adam steps each, last loss %.4g; disagreement factor (q %.2f) %.3g\n",
              opt.members, opt.steps, loss, cal.quantile, cal.factor_all);
  InputRows rows(heldout.size());
  for (std::size_t i = 0; i < heldout.size(); ++i) {
    rows[i].assign(heldout.obs(i), heldout.obs(i) + dim);
    rows[i].push_back(heldout.action(i));
  }
  const InputRows predicted = run_core_network(bytes, Role::ve, rows);
  std::size_t windows = 0;
  const std::vector<double> k_rms = k_step_rms(bytes, steps, opt.horizon, windows);
  std::printf("held-out error (the blob's VE through core), physical units:\n");
  std::printf("%-12s %14s %14s %14s %14s\n", "channel", "one-step RMS", "no-change RMS", "bound (p99.9)",
              ("k=" + std::to_string(opt.horizon) + " RMS").c_str());
  for (int k = 0; k < dim; ++k) {
    std::vector<double> e, still;
    for (std::size_t i = 0; i < heldout.size(); ++i) {
      e.push_back(predicted[i][k] - heldout.next_obs(i)[k]);
      still.push_back(static_cast<double>(heldout.obs(i)[k]) - heldout.next_obs(i)[k]);
    }
    std::printf("%-12s %14.6g %14.6g %14.6g %14.6g\n", plant.state_names[static_cast<std::size_t>(k)].c_str(), rms(e),
                rms(still), blob.ve_bound[static_cast<std::size_t>(k)], k_rms[static_cast<std::size_t>(k)]);
  }
  std::printf("k-step: %zu held-out windows of %d contiguous steps\n", windows, opt.horizon);
  write_file(opt.out, bytes);
  std::printf("wrote %s: %s with the fitted VE and its bound; provenance: %s\n", opt.out.c_str(), opt.base.c_str(),
              blob.provenance.c_str());
  return 0;
}

}  // namespace imb::train
