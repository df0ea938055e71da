// The trainer's plant table (tools/train/trainer_plants.hpp): the registry's
// plants (tools/plants/) and those a program adds; the one place tools/train
// visits the registry.
#include "tools/train/train_plant.hpp"

#include <stdexcept>
#include <utility>

#include "tools/common/quoted_text.hpp"
#include "tools/plants/plant_dispatch.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/trainer_plant_of.hpp"
#include "tools/train/trainer_plants.hpp"

namespace imb::train {

namespace {

template <class... Ps>
std::vector<TrainerPlant> entries(plants::PlantList<Ps...>) {
  return {trainer_plant_of<Ps>()...};
}

std::vector<TrainerPlant>& table() {
  static std::vector<TrainerPlant> t = entries(plants::Registered{});
  return t;
}

const TrainerPlant* find(std::string_view id) {
  for (const TrainerPlant& p : table())
    if (p.id == id) return &p;
  return nullptr;
}

}  // namespace

std::vector<std::string> trainer_plant_ids() {
  std::vector<std::string> ids;
  for (const TrainerPlant& p : table()) ids.push_back(p.id);
  return ids;
}

bool is_trainer_plant(std::string_view id) { return find(id) != nullptr; }

const TrainerPlant& trainer_plant(std::string_view id) {
  if (const TrainerPlant* p = find(id)) return *p;
  std::string known;
  for (const std::string& k : trainer_plant_ids()) known += (known.empty() ? "" : ", ") + k;
  throw plants::UnknownPlant("unknown plant " + quoted_text(std::string(id)) + " (known plants: " + known + ")");
}

void add_trainer_plant(TrainerPlant plant) {
  if (find(plant.id) != nullptr) throw std::invalid_argument("plant " + quoted_text(plant.id) + " is already known");
  table().push_back(std::move(plant));
}

std::unique_ptr<TrainPlant> make_train_plant(const TrainConfig& c) { return trainer_plant(c.plant.id).make(c); }

PlantFacts plant_facts(const TrainConfig& c) { return trainer_plant(c.plant.id).facts(c); }

std::vector<double> fallback_weights(const TrainConfig& c) { return trainer_plant(c.plant.id).fallback(c); }

void apply_plant_defaults(TrainConfig& c, const std::string& plant) { trainer_plant(plant).defaults(c); }

TrainConfig::TrainConfig() : TrainConfig(plants::default_plant_id()) {}
TrainConfig::TrainConfig(const std::string& plant) { apply_plant_defaults(*this, plant); }

}  // namespace imb::train
