#pragma once
// This project's plant list: one registration line a plant, as
// tools/plants/plant_registry.hpp is imbrt's own. main() adds it to the
// installed trainer (imb::train::add_plants) before it trains.
#include "servo/profile.hpp"
#include "servo/sim.hpp"
#include "tools/plants/plant_entry.hpp"

namespace servo {

using Plant = imb::plants::Plant<Profile, ServoTask>;
using OwnPlants = imb::plants::PlantList<Plant>;

}  // namespace servo
