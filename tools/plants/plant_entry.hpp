#pragma once
// A registered plant: its runtime profile and its simulation task, checked
// against each other (the profile's channels are the simulation's
// observation), and the folder of its scenario files.
#include <algorithm>
#include <cstddef>

#include "core/plants/plant_profile.hpp"
#include "sim/plant_sim.hpp"

namespace imb::plants {

// A string literal as a template argument (a registration line's folder).
template <std::size_t N>
struct FolderText {
  char text[N];
  constexpr FolderText(const char (&s)[N]) { std::copy_n(s, N, text); }  // NOLINT: implicit on purpose
};

// kScenarios: the folder of the plant's fault scenarios (its default set is
// default_set.toml there), relative to the source tree unless absolute;
// empty: core/plants/<plant_id>/scenarios. Read through
// campaign::plant_scenario_dir (tools/campaign/campaign.hpp), the one reader.
template <imbrt::PlantProfile P, plant::PlantTask T, FolderText kScenarios = "">
  requires plant::SimulationOf<typename T::Sim, P> && (T::Sim::kObservationDim == P::kStateDim)
struct Plant {
  using Profile = P;
  using Task = T;
  using Sim = typename T::Sim;
  static constexpr const char* kId = P::kPlantId;
  static constexpr int kDim = P::kStateDim;
  static constexpr const char* kScenarioDir = kScenarios.text;
};

template <class... Plants>
struct PlantList {};

}  // namespace imb::plants
