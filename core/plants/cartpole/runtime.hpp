#pragma once
// The cart-pole product: the three compiled networks, loaded from one blob,
// and the control step over them. S is float or Fixed16 and must match the
// blob's number type.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/control/control_config.hpp"
#include "core/control/control_step.hpp"
#include "core/control/sample.hpp"
#include "core/control/validator.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/base/status.hpp"

namespace imbrt {

// The generic control code instantiated for this plant.
namespace cartpole {
inline constexpr int kStateDim = Profile::kStateDim;
using StateVector = Profile::State;
using SensorSample = SensorSampleT<Profile>;
using ValidatorConfig = ValidatorConfigT<Profile>;
using SampleValidator = SampleValidatorT<Profile>;
using EnvelopeConfig = EnvelopeConfigT<Profile>;
using ControlConfig = ControlConfigT<Profile>;
using StepOutput = StepOutputT<Profile>;
template <class Actor, class Ve, class Fallback>
using ControlStep = ControlStepT<Profile, Actor, Ve, Fallback>;
}  // namespace cartpole

// L = DenseT: the weights are copied into these objects; L = DenseViewT
// (CartpoleNetworksInPlace): they point into the blob they were loaded
// from, which must stay valid and unchanged for as long as they are used.
template <class S, template <class, int, int, Activation> class L = DenseT>
struct CartpoleNetworks {
  CartpoleActor<S, L> actor;
  CartpoleVe<S, L> ve;
  CartpoleFallback<S, L> fallback;
  BlobMetadata metadata{};
};
template <class S>
using CartpoleNetworksInPlace = CartpoleNetworks<S, DenseViewT>;

template <class S, template <class, int, int, Activation> class L = DenseT>
using CartpoleControlStep = cartpole::ControlStep<CartpoleActor<S, L>, CartpoleVe<S, L>, CartpoleFallback<S, L>>;

// Parses and loads actor, VE and fallback all-or-nothing: on any failure
// `out` is unchanged. In place (L = DenseViewT), `blob` must be a v2 blob at
// an aligned address and outlive `out`'s use (see CartpoleNetworks).
template <class S, template <class, int, int, Activation> class L>
Status load_cartpole_networks(std::span<const std::byte> blob, CartpoleNetworks<S, L>& out) {
  BlobSummary summary;  // not a BlobView: one network view at a time keeps the loader's stack small
  if (Status s = validate_blob(blob, summary); s != Status::ok) return s;
  if (Status s = load_networks(blob, summary, LoadTarget{Role::actor, out.actor}, LoadTarget{Role::ve, out.ve},
                               LoadTarget{Role::fallback, out.fallback});
      s != Status::ok)
    return s;
  out.metadata = summary.metadata;
  return Status::ok;
}

// The validator's one-step residual bound from the blob's calibrated VE
// error bound: Profile::kVeBoundSafety × bound, at least the profile's floor,
// per dimension; an entry of 0 (not calibrated), or a bound of another
// dimension (refused by the loader anyway), keeps the configured bound.
constexpr cartpole::StateVector residual_bound_from_blob(const cartpole::StateVector& configured, const BlobMetadata& m) {
  using cartpole::Profile;
  cartpole::StateVector out = configured;
  if (m.ve_bound_dim != Profile::kStateDim) return out;
  for (int k = 0; k < Profile::kStateDim; ++k) {
    const float b = m.ve_bound[k];
    if (!(b > 0.0f) || !(b < 1e30f)) continue;  // also NaN/Inf from metadata that skipped the reader
    const float scaled = Profile::kVeBoundSafety * b;
    out[k] = scaled > Profile::kResidualFloorAbs[k] ? scaled : Profile::kResidualFloorAbs[k];
  }
  return out;
}

// The blob decides the control period, the bridging horizon and (when it
// carries a calibrated VE bound) the one-step residual bound; 0 steps
// means no bridging (a missing sample hands straight to the fallback).
// The stop horizon keeps its distance beyond the bridging horizon.
// parse_blob's metadata ranges keep period × horizon far below 2^32; the
// 64-bit arithmetic and saturation here only guard metadata that did not come
// through the reader, so a horizon can never wrap to a short one.
constexpr cartpole::ControlConfig configure_from_blob(cartpole::ControlConfig cfg, const BlobMetadata& m) {
  constexpr std::uint64_t kMaxTicks = 0xFFFFFFFFu;
  auto saturated = [](std::uint64_t v) { return static_cast<std::uint32_t>(v < kMaxTicks ? v : kMaxTicks); };
  if (m.control_period_us != 0) cfg.period_ticks = m.control_period_us;
  const std::uint32_t extra = cfg.failsafe.stop_horizon_ticks > cfg.failsafe.bridge_horizon_ticks
                                  ? cfg.failsafe.stop_horizon_ticks - cfg.failsafe.bridge_horizon_ticks
                                  : 0u;
  const std::uint64_t bridge = std::uint64_t{m.bridge_horizon_steps} * cfg.period_ticks;
  cfg.failsafe.bridge_horizon_ticks = saturated(bridge);
  cfg.failsafe.stop_horizon_ticks = saturated(bridge + extra);
  cfg.validator.residual_abs = residual_bound_from_blob(cfg.validator.residual_abs, m);
  return cfg;
}

}  // namespace imbrt
