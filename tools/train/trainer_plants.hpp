#pragma once
// The trainer's plants at run time: every plant of the compile-time registry
// (tools/plants/plant_registry.hpp) and any a program adds before it trains —
// a plant defined outside this repository, against the installed package
// (examples/own-plant/, docs/architecture.md "Adding a plant"):
//
//   imb::train::add_plants(imb::plants::PlantList<imb::plants::Plant<MyProfile, MyTask>>{});
//   imb::train::run_training(imb::train::TrainConfig("my-plant"), options);
//
// Everything plant-specific that tools/train and `imb eval` do goes through
// one entry here (made by trainer_plant_of<Plant>(), the same templates for a
// registered and an added plant), so an added plant trains, exports and is
// tested exactly as a registered one. Add plants before the first TrainConfig
// of them and before any training thread starts; the table is not locked.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tools/plants/plant_dispatch.hpp"  // plants::UnknownPlant
#include "tools/plants/plant_entry.hpp"
#include "tools/train/blob_eval.hpp"
#include "tools/train/train_plant.hpp"

namespace imb::train {

struct TrainConfig;

struct TrainerPlant {
  std::string id;
  int dim = 0;      // observation channels (obs.scale, ve.delta_scale)
  int lqr_dim = 0;  // LQR coordinates (export.lqr_q)
  bool has_friction = false;
  std::unique_ptr<TrainPlant> (*make)(const TrainConfig&) = nullptr;
  PlantFacts (*facts)(const TrainConfig&) = nullptr;
  std::vector<double> (*fallback)(const TrainConfig&) = nullptr;  // throws std::invalid_argument
  void (*defaults)(TrainConfig&) = nullptr;                       // the plant's default keys
  EvalResult (*evaluate)(const std::vector<std::uint8_t>&, const EvalOptions&) = nullptr;
};

// The entry of plant P (tools/plants/plant_entry.hpp's Plant<Profile, Task>);
// defined in tools/train/trainer_plant_of.hpp.
template <class P>
TrainerPlant trainer_plant_of();

// The plant with this id; throws plants::UnknownPlant naming the known ones.
const TrainerPlant& trainer_plant(std::string_view id);
bool is_trainer_plant(std::string_view id);
std::vector<std::string> trainer_plant_ids();  // registered first, then added, in order

// Adds a plant; throws std::invalid_argument for an id already known.
void add_trainer_plant(TrainerPlant plant);

}  // namespace imb::train
