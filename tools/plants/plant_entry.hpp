#pragma once
// A registered plant: its runtime profile and its simulation task, checked
// against each other (the profile's channels are the simulation's observation).
#include "core/plants/plant_profile.hpp"
#include "sim/plant_sim.hpp"

namespace imb::plants {

template <imbrt::PlantProfile P, plant::PlantTask T>
  requires plant::SimulationOf<typename T::Sim, P> && (T::Sim::kObservationDim == P::kStateDim)
struct Plant {
  using Profile = P;
  using Task = T;
  using Sim = typename T::Sim;
  static constexpr const char* kId = P::kPlantId;
  static constexpr int kDim = P::kStateDim;
};

template <class... Plants>
struct PlantList {};

}  // namespace imb::plants
