// The noise-free plant test of a blob's actor, through core's reader, loader
// and compiled model (the firmware's code path): `imb eval` and the end of
// every `imb train` run.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <span>
#include <stdexcept>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "sim/cartpole.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/train/blob_eval.hpp"

namespace imb {
namespace {

[[noreturn]] void refuse(imbrt::Status s, const std::string& what) {
  throw std::runtime_error(std::string(imbrt::to_string(s)) + ": " + what);
}

template <class Scalar>
void run_episodes(const imbrt::BlobView& view, const EvalOptions& o, EvalResult& result) {
  // ~17 KB of weights: on the heap, not the stack.
  auto actor = std::make_unique<imbrt::CartpoleActor<Scalar>>();
  if (const imbrt::Status s = imbrt::load_network(view, imbrt::Role::actor, *actor); s != imbrt::Status::ok)
    refuse(s, "the blob's actor does not load into CartpoleActor");

  plant::CartPoleParams params;
  params.friction = o.friction;
  plant::CartPole plant(params);
  std::mt19937_64 rng(o.seed);
  // The actor's unit action means action_scale newtons; the plant takes
  // force_mag newtons per unit, so convert through newtons.
  const double plant_per_actor = static_cast<double>(result.action_scale) / params.force_mag;
  result.max_steps = params.max_steps;
  double sum_theta2 = 0;
  std::int64_t total_steps = 0;
  for (int episode = 1; episode <= o.episodes; ++episode) {
    plant.reset(rng);
    int steps = 0;
    for (;;) {
      const plant::CartPoleState s = plant.state();
      result.worst_abs_theta = std::max(result.worst_abs_theta, std::abs(s.theta));
      result.worst_abs_x = std::max(result.worst_abs_x, std::abs(s.x));
      sum_theta2 += s.theta * s.theta;
      ++total_steps;
      std::array<float, 4> in{static_cast<float>(s.x), static_cast<float>(s.x_dot),
                              static_cast<float>(s.theta), static_cast<float>(s.theta_dot)};
      std::array<float, 1> out{};
      actor->forward(in, out);
      const double plant_action = plant_per_actor * static_cast<double>(out[0]);
      if (o.record_trace)
        result.trace.push_back({episode, steps, s.x, s.x_dot, s.theta, s.theta_dot,
                                params.force_mag * plant::clamp_action(plant_action)});
      const plant::StepResult r = plant.step(plant_action);
      ++steps;
      if (r.terminated || r.truncated) break;
    }
    result.lengths.push_back(steps);
  }
  result.rms_theta = std::sqrt(sum_theta2 / static_cast<double>(std::max<std::int64_t>(total_steps, 1)));
}

}  // namespace

int EvalResult::balanced() const {
  return static_cast<int>(std::count_if(lengths.begin(), lengths.end(), [&](int n) { return n >= max_steps; }));
}

EvalResult evaluate_blob(const std::vector<std::uint8_t>& blob, const EvalOptions& o) {
  if (o.episodes < 1) throw cli::UsageError("--episodes must be >= 1");
  imbrt::BlobView view;
  const auto bytes = std::as_bytes(std::span<const std::uint8_t>(blob));
  if (const imbrt::Status s = imbrt::parse_blob(bytes, view); s != imbrt::Status::ok)
    refuse(s, "blob refused by the reader");
  EvalResult result;
  result.fixed_point = view.number_type == imbrt::NumberType::fixed16;
  result.action_scale = view.metadata.action_scale;
  if (!std::isfinite(result.action_scale) || result.action_scale <= 0)
    refuse(imbrt::Status::invalid_argument, "metadata action_scale must be finite and > 0");
  if (o.fixed && !result.fixed_point)
    refuse(imbrt::Status::number_type_mismatch,
           "--fixed needs a fixed-point blob; make one with `imb blob quantize IN OUT`");
  if (result.fixed_point) run_episodes<imbrt::Fixed16>(view, o, result);
  else run_episodes<float>(view, o, result);
  return result;
}

}  // namespace imb
