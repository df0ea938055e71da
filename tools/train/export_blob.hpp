#pragma once
// Trainer networks -> HostBlob (docs/blob-format.md) for core/: the actor
// (role actor), the VE (role ve, residual, normalisation in physical units)
// and the LQR fallback (role fallback, 4 -> 1 identity, weights -K).
// The runtime is compiled for the cart-pole shapes of core/plants/cartpole/profile.hpp,
// so any other trained shape is refused here with a clear message.
#include <array>
#include <string>
#include <vector>

#include "core/plants/cartpole/profile.hpp"
#include "tools/blob/host_blob.hpp"
#include "tools/train/mlp.hpp"
#include "tools/train/replay_buffer.hpp"
#include "tools/train/virtual_env.hpp"

namespace imb::train {

struct ExportInputs {
  const Mlp* actor = nullptr;  // required
  const Mlp* ve = nullptr;     // optional (ddpg has none)
  ObsNormaliser obs_norm;
  VeParams ve_params;           // delta_scale
  std::array<double, imbrt::cartpole::Profile::kStateDim> lqr_gains{};
  int bridge_horizon_steps = 50;
  float action_scale = 10.0f;
  std::string provenance;
};

// Throws std::invalid_argument when a network does not have the product shape.
HostBlob make_cartpole_blob(const ExportInputs& in);

// The hidden-layer widths of the actor and VE core is compiled for: a run
// with other ddpg.actor_hidden or ve.hidden could not be exported.
std::vector<int> compiled_actor_hidden();
std::vector<int> compiled_ve_hidden();

// HostNetwork of one trained Mlp (weights transposed to row-major out x in).
HostNetwork to_host_network(const Mlp& net, Role role);

// The blob's VE network of a trained VE (the product shape, residual, inputs
// normalised with `norm`, outputs scaled back by 1 / delta_scale): the one
// conversion, for make_cartpole_blob and `imb ve fit`.
HostNetwork ve_host_network(const Mlp& ve, const ObsNormaliser& norm, const VeParams& params);

}  // namespace imb::train
