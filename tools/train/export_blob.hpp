#pragma once
// Trainer networks -> HostBlob (docs/blob-format.md) for core/: the actor
// (role actor), the VE (role ve, residual, normalisation in physical units)
// and the LQR fallback (role fallback, state -> 1 identity, weights -K), for
// the run's plant. The runtime is compiled for the shapes of the plant's
// profile (core/plants/<plant>/profile.hpp), so any other trained shape is
// refused here with a clear message.
#include <string>
#include <vector>

#include "tools/blob/host_blob.hpp"
#include "tools/train/mlp.hpp"
#include "tools/train/replay_buffer.hpp"
#include "tools/train/train_plant.hpp"
#include "tools/train/virtual_env.hpp"

namespace imb::train {

struct TrainConfig;

struct ExportInputs {
  const Mlp* actor = nullptr;  // required
  const Mlp* ve = nullptr;     // optional (ddpg has none)
  ObsNormaliser obs_norm;
  VeParams ve_params;                    // delta_scale
  std::vector<double> fallback_weights;  // a = w · s (fallback_weights(cfg))
  int bridge_horizon_steps = 50;
  float action_scale = 10.0f;
  std::string provenance;
};

// Throws std::invalid_argument when a network does not have the plant's shape.
HostBlob make_plant_blob(const ExportInputs& in, const PlantFacts& plant);

// The hidden-layer widths of the actor and VE core is compiled for, for the
// run's plant: a run with other ddpg.actor_hidden or ve.hidden could not be exported.
std::vector<int> compiled_actor_hidden(const TrainConfig& c);
std::vector<int> compiled_ve_hidden(const TrainConfig& c);

// HostNetwork of one trained Mlp (weights transposed to row-major out x in).
HostNetwork to_host_network(const Mlp& net, Role role);

// The blob's VE network of a trained VE (the product shape, residual, inputs
// normalised with `norm`, outputs scaled back by 1 / delta_scale): the one
// conversion, for make_plant_blob and `imb ve fit`.
HostNetwork ve_host_network(const Mlp& ve, const ObsNormaliser& norm, const VeParams& params, const PlantFacts& plant);

}  // namespace imb::train
