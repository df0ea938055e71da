// run_ve_choose: BLOB's VE or the plant's linearisation, whichever predicts
// the held-out rollouts better at the bridging horizon (ve_choose.hpp).
#include "tools/train/ve_choose.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/blob/quantizer.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/train/ve_fit_data.hpp"
#include "tools/train/ve_linearise.hpp"
#include "tools/train/ve_log.hpp"

namespace imb::train {
namespace {

// `imb ve log`'s simulation with its exploration (the blob's actor, OU noise),
// noise-free samples and no gaps: every row continues the previous one until a restart.
std::vector<LoggedStep> rollouts(const HostBlob& blob, int rows, std::uint64_t seed) {
  VeLogOptions explore;
  explore.rows = rows;
  explore.seed = seed;
  explore.sensor_noise = 0;
  explore.drop_share = 0;
  std::vector<LoggedStep> steps;
  for (const LoggedTransition& t : simulate_transition_log(blob, explore).rows) {
    LoggedStep s;
    s.s.assign(t.s.begin(), t.s.end());
    s.next.assign(t.next.begin(), t.next.end());
    s.action = static_cast<float>(t.action);
    s.continues = t.continues;
    s.split = Split::calibration;
    steps.push_back(std::move(s));
  }
  return steps;
}

// `imb blob quantize`'s defaults (QuantizeOptions): uniform samples a network, seed + its index.
std::vector<std::uint8_t> as_fixed16(const HostBlob& blob, std::uint16_t version) {
  const QuantizeOptions defaults;
  std::vector<InputRows> calibration;
  for (std::size_t i = 0; i < blob.networks.size(); ++i)
    calibration.push_back(calibration_inputs(blob.networks[i], nullptr, defaults.samples, defaults.seed + i));
  return encode_blob(quantize_blob(blob, calibration, defaults.headroom_bits), version);
}

struct Candidate {
  const char* name;
  std::vector<std::uint8_t> bytes;  // as written
  std::vector<double> k_rms;        // per channel, at the horizon
  double score = 0;                 // Σ (RMS / the VE's output scale)²: k_step_score's units
};

void measure(Candidate& c, const std::vector<std::uint8_t>& run_bytes, const std::vector<LoggedStep>& steps,
             int horizon, const std::vector<float>& delta_scale) {
  const PredictRows predict = [&run_bytes](const std::vector<std::vector<float>>& rows) {
    return run_core_network(run_bytes, Role::ve, rows);
  };
  std::size_t windows = 0;
  c.k_rms = k_step_rms(predict, steps, Split::calibration, horizon, windows);
  if (windows == 0) throw cli::UsageError("--rows: no rollout window of " + std::to_string(horizon) + " steps");
  c.score = k_step_score(c.k_rms, delta_scale);
}

}  // namespace

int run_ve_choose(const VeChooseOptions& opt) {
  if (opt.rows < 1 || opt.horizon < 0) throw cli::UsageError("--rows must be >= 1, --horizon >= 0");
  check_requested_plant(opt.plant);
  const std::vector<std::uint8_t> bytes = read_file(opt.blob);
  const HostBlob base = decode_named_blob(bytes, opt.blob);
  blob_plant(base, opt.blob, opt.plant);
  const HostNetwork* ve = base.find(Role::ve);
  if (ve == nullptr) throw std::runtime_error(opt.blob + ": has no VE network");
  if (base.number_type != NumberType::float32)
    throw std::runtime_error(opt.blob + ": not a float32 blob (choose on the float blob; --fixed16 compares as Fixed16)");
  const int horizon = opt.horizon > 0 ? opt.horizon : base.bridge_horizon_steps;
  if (horizon < 1) throw std::runtime_error(opt.blob + ": carries no bridging horizon; give --horizon");

  std::vector<Candidate> candidates;
  candidates.push_back({"own", bytes, {}, 0});
  try {
    const plants::ObservationModel model = plant_observation_model(base, opt.blob, opt.plant);
    candidates.push_back({"linear", encode_blob(linearised_blob(base, model, opt.blob), blob_version(bytes)), {}, 0});
  } catch (const std::runtime_error& e) {
    std::printf("only the blob's own VE: %s\n", e.what());
  }
  std::vector<float> delta_scale;
  for (float s : ve->output_scale) delta_scale.push_back(1.0f / s);
  const std::vector<LoggedStep> steps = rollouts(base, opt.rows, opt.seed);
  for (Candidate& c : candidates)
    measure(c, opt.fixed16 ? as_fixed16(decode_named_blob(c.bytes, opt.blob), blob_version(bytes)) : c.bytes, steps,
            horizon, delta_scale);

  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i)
    if (candidates[i].score < candidates[best].score) best = i;
  std::printf("%d-step open-loop error on %d held-out rollout transitions (the actor exploring, seed %llu), %s, RMS per "
              "channel:\n",
              horizon, opt.rows, static_cast<unsigned long long>(opt.seed), opt.fixed16 ? "Fixed16" : "float");
  for (const Candidate& c : candidates) {
    std::printf("%-8s score %-12.6g", c.name, c.score);
    for (double v : c.k_rms) std::printf(" %12.6g", v);
    std::printf("%s\n", &c == &candidates[best] ? "  <- chosen" : "");
  }
  write_file(opt.out, candidates[best].bytes);
  std::printf("wrote %s: %s with %s VE\n", opt.out.c_str(), opt.blob.c_str(), best == 0 ? "its own" : "the linear");
  return 0;
}

}  // namespace imb::train
