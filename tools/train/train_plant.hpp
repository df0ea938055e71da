#pragma once
// The trainer's view of its plant (any registered plant: tools/plants/):
// real episodes on the simulation, and the task's rules for the VE's
// predicted observations (score, termination, the reset distribution).
// Everything is in observations (the simulation's observe(), in double):
// what the buffer stores, the networks see and the VE predicts.
#include <array>
#include <memory>
#include <random>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/plant_sim.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/train/mlp.hpp"

namespace imb::train {

// The largest observation any plant may have; a run uses its plant's dim().
inline constexpr int kMaxObsDim = 16;
using Obs = std::array<double, kMaxObsDim>;  // the first dim() entries are the plant's

struct TrainConfig;

class TrainPlant {
 public:
  virtual ~TrainPlant() = default;
  virtual const char* id() const = 0;
  virtual int dim() const = 0;
  virtual int max_steps() const = 0;
  // The real plant: a reset from its distribution, one step (the next
  // observation into `next`), whether the episode so far survived (the task's
  // one definition, sim/<plant>.hpp).
  virtual Obs reset(std::mt19937_64& rng) = 0;
  virtual plant::StepResult step(double action, Obs& next) = 0;
  virtual bool survived() const = 0;
  // A draw from the reset distribution, the plant untouched (simulated starts).
  virtual Obs draw_start(std::mt19937_64& rng) const = 0;
  // The task's per-step score with the run's shaping (before reward_scale).
  virtual double score(const Obs& s, double action, const Obs& s2) const = 0;
  // The plant's own reward, unshaped (what episodes.csv's reward sums).
  virtual double reward(const Obs& s, double action, const Obs& s2) const = 0;
  virtual bool failed(const Obs& s2) const = 0;
  virtual double failure_score() const = 0;
  virtual double episode_measure(int steps, double score) const = 0;
};

// The plant of cfg.plant.id with cfg's settings; throws std::invalid_argument
// for an unknown plant.
std::unique_ptr<TrainPlant> make_train_plant(const TrainConfig& cfg);

// What the trainer's config checks and export need of a registered plant:
// its runtime shapes, read off the profile by their one owner
// (tools/blob/plant_shapes.hpp), and its task's facts for cfg's simulation.
struct PlantFacts {
  PlantShapes runtime;                  // identity, channels, the networks the runtime compiles
  int lqr_dim = 0;                      // export.lqr_q entries
  bool has_friction = false, shapes = false;
  double action_scale = 0;              // physical units per unit action, of cfg's simulation
  std::string id() const { return std::string(runtime.identity.plant_id); }
  int dim() const { return static_cast<int>(runtime.state_names.size()); }  // observation channels
};
PlantFacts plant_facts(const TrainConfig& cfg);  // throws std::invalid_argument for an unknown plant

// The exported LQR fallback a = w · s + bias on the observation: the gains of
// export.lqr_q / lqr_r on the plant's linearisation (sim/lqr.hpp), mapped by
// its task. Throws std::invalid_argument naming the keys when there is none
// or it does not stabilise the linearised plant.
std::vector<double> fallback_weights(const TrainConfig& cfg);

// Any registered plant's task as a TrainPlant.
template <plant::PlantTask Task>
class TaskPlant final : public TrainPlant {
 public:
  using Sim = typename Task::Sim;
  static constexpr int kDim = Sim::kObservationDim;
  static_assert(kDim <= kMaxObsDim);

  TaskPlant(const char* id, const typename Sim::Params& params, const plant::RewardShaping& shaping)
      : id_(id), sim_(params), shaping_(shaping) {}

  const char* id() const override { return id_; }
  int dim() const override { return kDim; }
  int max_steps() const override { return sim_.params().max_steps; }
  Obs reset(std::mt19937_64& rng) override {
    survival_ = {};
    survival_.on_state(sim_.params(), sim_.reset(rng));
    return observe(sim_.state());
  }
  plant::StepResult step(double action, Obs& next) override {
    const plant::StepResult r = sim_.step(action);
    survival_.on_state(sim_.params(), sim_.state());
    next = observe(sim_.state());
    return r;
  }
  bool survived() const override { return survival_.survived(sim_.params(), sim_.steps()); }
  Obs draw_start(std::mt19937_64& rng) const override {
    Sim fresh(sim_.params());
    return observe(fresh.reset(rng));
  }
  double score(const Obs& s, double action, const Obs& s2) const override {
    return Task::score(sim_.params(), head(s), action, head(s2), shaping_);
  }
  double reward(const Obs& s, double action, const Obs& s2) const override {
    return Task::score(sim_.params(), head(s), action, head(s2), plant::RewardShaping{});
  }
  bool failed(const Obs& s2) const override { return Task::failed(sim_.params(), head(s2)); }
  double failure_score() const override { return Task::failure_score(sim_.params(), shaping_); }
  double episode_measure(int steps, double score) const override { return Task::episode_measure(steps, score); }

  static Obs observe(const typename Sim::State& s) {
    const auto o = Sim::observe(s);
    Obs out{};
    for (int k = 0; k < kDim; ++k) out[static_cast<std::size_t>(k)] = o[static_cast<std::size_t>(k)];
    return out;
  }
  static std::array<double, kDim> head(const Obs& o) {
    std::array<double, kDim> out;
    for (int k = 0; k < kDim; ++k) out[static_cast<std::size_t>(k)] = o[static_cast<std::size_t>(k)];
    return out;
  }

 private:
  const char* id_;
  Sim sim_;
  plant::RewardShaping shaping_;
  typename Task::Survival survival_{};
};

}  // namespace imb::train
