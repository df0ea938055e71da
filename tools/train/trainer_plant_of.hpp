#pragma once
// trainer_plant_of<Plant>(): one plant's entry of the trainer's table
// (tools/train/trainer_plants.hpp) — its simulation as the trainer's plant,
// the facts the config checks and export need, its LQR fallback, its default
// keys and the noise-free plant test of a blob (`imb eval`, the end of every
// run) through core's reader, loader and compiled model (the firmware's code
// path). A header, so that a program with its own plant instantiates the same
// code as the registered plants (train_plant.cpp).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "tools/plants/lqr_fallback.hpp"
#include "tools/plants/plant_entry.hpp"
#include "tools/train/blob_eval.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/trainer_plants.hpp"

namespace imb::train {

namespace plant_of_detail {

template <class P>
typename P::Sim::Params params_of(const TrainConfig& c) {
  return P::Task::make_params(c.plant.max_steps, c.plant.friction);
}

[[noreturn]] inline void refuse(imbrt::Status s, const std::string& what) {
  throw std::runtime_error(std::string(imbrt::to_string(s)) + ": " + what);
}

// "force" in "N" -> force_n: the trace's actuator column.
inline std::string actuator_column(const char* name, const char* unit) {
  std::string s = std::string(name) + "_";
  for (const char* c = unit; *c != '\0'; ++c)
    if (std::isalnum(static_cast<unsigned char>(*c))) s += static_cast<char>(std::tolower(static_cast<unsigned char>(*c)));
  return s;
}

template <class Plant, class Scalar>
void run_episodes(const imbrt::BlobView& view, const EvalOptions& o, EvalResult& result) {
  using Profile = typename Plant::Profile;
  using Task = typename Plant::Task;
  using Sim = typename Plant::Sim;
  constexpr int n = Plant::kDim;
  // Tens of KB of weights: on the heap, not the stack.
  auto actor = std::make_unique<typename Profile::template Actor<Scalar>>();
  if (const imbrt::Status s = imbrt::load_network(view, imbrt::Role::actor, *actor); s != imbrt::Status::ok)
    refuse(s, std::string("the blob's actor does not load into plant '") + Plant::kId + "''s Actor");

  const typename Sim::Params params = Task::make_params(typename Sim::Params{}.max_steps, o.friction);
  Sim plant(params);
  std::mt19937_64 rng(o.seed);
  // The actor's unit action means action_scale physical units; the plant
  // takes action_scale(params) per unit, so convert through physical units.
  const double plant_per_actor = static_cast<double>(result.action_scale) / Task::action_scale(params);
  result.max_steps = params.max_steps;
  result.has_position = Task::kHasPosition;
  double sum_theta2 = 0;
  std::int64_t total_steps = 0;
  for (int episode = 1; episode <= o.episodes; ++episode) {
    plant.reset(rng);
    typename Task::Survival survival{};
    int steps = 0;
    double ret = 0;
    for (;;) {
      const typename Sim::State s = plant.state();
      survival.on_state(params, s);
      const double theta = Task::angle(s);
      result.worst_abs_theta = std::max(result.worst_abs_theta, std::abs(theta));
      if constexpr (Task::kHasPosition) result.worst_abs_x = std::max(result.worst_abs_x, std::abs(Task::position(s)));
      sum_theta2 += theta * theta;
      ++total_steps;
      const auto obs = Sim::observe(s);
      std::array<float, n> in{};
      for (int k = 0; k < n; ++k) in[static_cast<std::size_t>(k)] = static_cast<float>(obs[static_cast<std::size_t>(k)]);
      std::array<float, 1> out{};
      actor->forward(in, out);
      const double plant_action = plant_per_actor * static_cast<double>(out[0]);
      if (o.record_trace)
        result.trace.push_back({episode, steps, std::vector<double>(obs.begin(), obs.end()),
                                Task::action_scale(params) * plant::clamp_action(plant_action)});
      const plant::StepResult r = plant.step(plant_action);
      ret += r.reward;
      ++steps;
      if (r.terminated || r.truncated) break;
    }
    survival.on_state(params, plant.state());
    result.lengths.push_back(steps);
    result.returns.push_back(ret);
    result.survived.push_back(survival.survived(params, steps) ? 1 : 0);
  }
  result.rms_theta = std::sqrt(sum_theta2 / static_cast<double>(std::max<std::int64_t>(total_steps, 1)));
}

template <class Plant>
EvalResult evaluate(const std::vector<std::uint8_t>& blob, const EvalOptions& o) {
  imbrt::BlobView view;
  const auto bytes = std::as_bytes(std::span<const std::uint8_t>(blob));
  if (const imbrt::Status s = imbrt::parse_blob(bytes, view); s != imbrt::Status::ok)
    refuse(s, "blob refused by the reader");
  EvalResult result;
  result.plant = Plant::kId;
  for (const char* c : Plant::Profile::kStateNames) result.channels.emplace_back(c);
  result.actuator_column = actuator_column(Plant::Profile::kActionName, Plant::Profile::kActionUnit);
  result.fixed_point = view.number_type == imbrt::NumberType::fixed16;
  result.action_scale = view.metadata.action_scale;
  if (!std::isfinite(result.action_scale) || result.action_scale <= 0)
    refuse(imbrt::Status::invalid_argument, "metadata action_scale must be finite and > 0");
  if (o.fixed && !result.fixed_point)
    refuse(imbrt::Status::number_type_mismatch,
           "--fixed needs a fixed-point blob; make one with `imb blob quantize IN OUT`");
  if (result.fixed_point) run_episodes<Plant, imbrt::Fixed16>(view, o, result);
  else run_episodes<Plant, float>(view, o, result);
  return result;
}

template <class P>
PlantFacts facts(const TrainConfig& c) {
  using Profile = typename P::Profile;
  using Task = typename P::Task;
  PlantFacts f;
  f.runtime = plant_shapes_of<Profile>();  // the one owner of the shapes (tools/blob/plant_shapes.hpp)
  f.lqr_dim = Task::kLqrDim;
  f.has_friction = Task::kHasFriction;
  f.shapes = Task::kShapes;
  f.action_scale = Task::action_scale(params_of<P>(c));
  return f;
}

template <class P>
void defaults(TrainConfig& c) {
  using Task = typename P::Task;
  c.plant.id = P::kId;
  c.plant.max_steps = typename P::Sim::Params{}.max_steps;
  c.obs_scale.assign(Task::kDefaultObsScale.begin(), Task::kDefaultObsScale.end());
  c.ve.delta_scale.assign(Task::kDefaultDeltaScale.begin(), Task::kDefaultDeltaScale.end());
  c.lqr.q.assign(Task::kDefaultLqrQ.begin(), Task::kDefaultLqrQ.end());
  c.lqr.r = Task::kDefaultLqrR;
  c.gate.arm_score = Task::kDefaultArmScore;
  c.pt.threshold = Task::kDefaultPtThreshold;
}

}  // namespace plant_of_detail

template <class P>
TrainerPlant trainer_plant_of() {
  TrainerPlant t;
  t.id = P::kId;
  t.dim = P::kDim;
  t.lqr_dim = P::Task::kLqrDim;
  t.has_friction = P::Task::kHasFriction;
  t.make = [](const TrainConfig& c) -> std::unique_ptr<TrainPlant> {
    return std::make_unique<TaskPlant<typename P::Task>>(P::kId, plant_of_detail::params_of<P>(c), c.reward);
  };
  t.facts = &plant_of_detail::facts<P>;
  t.fallback = [](const TrainConfig& c) {
    return plants::lqr_fallback_weights<P>(plant_of_detail::params_of<P>(c), c.lqr.q, c.lqr.r);
  };
  t.defaults = &plant_of_detail::defaults<P>;
  t.evaluate = &plant_of_detail::evaluate<P>;
  return t;
}

// A program's own plant list (tools/plants/plant_entry.hpp), added in order.
template <class... Ps>
void add_plants(plants::PlantList<Ps...>) {
  (add_trainer_plant(trainer_plant_of<Ps>()), ...);
}

}  // namespace imb::train
