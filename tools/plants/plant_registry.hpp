#pragma once
// The one list of plants (docs/architecture.md, "Adding a plant"): one
// registration line a plant, tying its plant_id to its runtime profile
// (core/plants/<plant>/profile.hpp) and its simulation task (sim/<plant>.hpp).
// Host code selects a plant by plant_id through tools/plants/plant_dispatch.hpp;
// this is the only file outside a plant's own that names plants.
#include "core/plants/cartpole/profile.hpp"
#include "core/plants/pendulum/profile.hpp"
#include "sim/cartpole.hpp"
#include "sim/pendulum.hpp"
#include "tools/plants/plant_entry.hpp"

namespace imb::plants {

// The first is the default plant (`--plant` not given). The third argument
// is the plant's scenario folder when it is not core/plants/<plant_id>/scenarios.
using Registered = PlantList<                                                              //
    Plant<imbrt::cartpole::Profile, plant::CartPoleTask, "targets/fault_host/scenarios">,  //
    Plant<imbrt::pendulum::Profile, plant::PendulumTask>>;                                 //

}  // namespace imb::plants
