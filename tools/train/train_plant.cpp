// The trainer's plant hooks, from the registry (tools/plants/): the one place
// tools/train visits it.
#include "tools/train/train_plant.hpp"

#include <stdexcept>
#include <utility>

#include "tools/plants/lqr_fallback.hpp"
#include "tools/plants/plant_dispatch.hpp"
#include "tools/train/train_config.hpp"

namespace imb::train {

namespace {

template <class P>
typename P::Sim::Params params_of(const TrainConfig& c) {
  return P::Task::make_params(c.plant.max_steps, c.plant.friction);
}

}  // namespace

std::unique_ptr<TrainPlant> make_train_plant(const TrainConfig& c) {
  return plants::visit_plant(c.plant.id, [&]<class P>() -> std::unique_ptr<TrainPlant> {
    return std::make_unique<TaskPlant<typename P::Task>>(P::kId, params_of<P>(c), c.reward);
  });
}

PlantFacts plant_facts(const TrainConfig& c) {
  return plants::visit_plant(c.plant.id, [&]<class P>() {
    using Task = typename P::Task;
    PlantFacts f;
    f.runtime = plant_shapes_of<typename P::Profile>();
    f.lqr_dim = Task::kLqrDim;
    f.has_friction = Task::kHasFriction;
    f.shapes = Task::kShapes;
    f.action_scale = Task::action_scale(params_of<P>(c));
    return f;
  });
}

std::vector<double> fallback_weights(const TrainConfig& c) {
  return plants::visit_plant(c.plant.id,
                             [&]<class P>() { return plants::lqr_fallback_weights<P>(params_of<P>(c), c.lqr.q, c.lqr.r); });
}

void apply_plant_defaults(TrainConfig& c, const std::string& plant) {
  plants::visit_plant(plant, [&]<class P>() {
    using Task = typename P::Task;
    c.plant.id = P::kId;
    c.plant.max_steps = typename P::Sim::Params{}.max_steps;
    c.obs_scale.assign(Task::kDefaultObsScale.begin(), Task::kDefaultObsScale.end());
    c.ve.delta_scale.assign(Task::kDefaultDeltaScale.begin(), Task::kDefaultDeltaScale.end());
    c.lqr.q.assign(Task::kDefaultLqrQ.begin(), Task::kDefaultLqrQ.end());
    c.lqr.r = Task::kDefaultLqrR;
    c.gate.arm_score = Task::kDefaultArmScore;
    c.pt.threshold = Task::kDefaultPtThreshold;
  });
}

TrainConfig::TrainConfig() : TrainConfig(plants::default_plant_id()) {}
TrainConfig::TrainConfig(const std::string& plant) { apply_plant_defaults(*this, plant); }

}  // namespace imb::train
