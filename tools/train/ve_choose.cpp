// run_ve_choose: BLOB's VE or the plant's linearisation, whichever predicts
// the held-out rollouts better at the bridging horizon (ve_choose.hpp).
#include "tools/train/ve_choose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/host_forward.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/blob/quantizer.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_plant.hpp"
#include "tools/train/ve_fit_data.hpp"
#include "tools/train/ve_linearise.hpp"

namespace imb::train {
namespace {

constexpr double kExploreSigma = 0.2;  // `imb ve log`'s exploration: OU noise σ 0.2 over 25 steps
constexpr double kExploreSteps = 25;
constexpr int kRestartSteps = 400;

// The plant under the blob's actor plus exploration, noise-free samples, no
// gaps: every row continues the previous one until a restart.
std::vector<LoggedStep> rollouts(const HostBlob& blob, int rows, std::uint64_t seed) {
  const HostNetwork* actor = blob.find(Role::actor);
  if (actor == nullptr) throw std::runtime_error("no actor network to roll out");
  const std::unique_ptr<TrainPlant> plant = make_train_plant(TrainConfig(blob.plant_id));
  const int dim = plant->dim();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kExploreSigma);
  const auto as_state = [dim](const Obs& o) { return LoggedState(o.begin(), o.begin() + dim); };
  std::vector<LoggedStep> steps;
  Obs state = plant->reset(rng);
  double explore = 0;
  int since_reset = 0;
  while (static_cast<int>(steps.size()) < rows) {
    LoggedStep s;
    s.s = as_state(state);
    explore = explore * (1.0 - 1.0 / kExploreSteps) + std::sqrt(2.0 / kExploreSteps) * noise(rng);
    const double a = std::clamp(static_cast<double>(host_forward(*actor, s.s).physical_output[0]) + explore, -1.0, 1.0);
    Obs next{};
    const plant::StepResult r = plant->step(a, next);
    s.action = static_cast<float>(a);
    s.next = as_state(next);
    s.continues = since_reset > 0;
    s.split = Split::calibration;
    steps.push_back(std::move(s));
    state = next;
    if (r.terminated || r.truncated || ++since_reset >= kRestartSteps) {
      state = plant->reset(rng);
      since_reset = 0;
    }
  }
  return steps;
}

// `imb blob quantize`'s defaults: 10,000 uniform samples a network (seed 1 + its index), 1 bit of headroom.
std::vector<std::uint8_t> as_fixed16(const HostBlob& blob, std::uint16_t version) {
  std::vector<InputRows> calibration;
  for (std::size_t i = 0; i < blob.networks.size(); ++i)
    calibration.push_back(calibration_inputs(blob.networks[i], nullptr, 10000, 1 + i));
  return encode_blob(quantize_blob(blob, calibration, 1), version);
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
  c.score = k_step_score(predict, steps, Split::calibration, horizon, delta_scale);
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
