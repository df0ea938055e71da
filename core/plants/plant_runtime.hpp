#pragma once
// A plant's product, generic over its profile (core/plants/plant_profile.hpp):
// the three compiled networks loaded from one blob, and the control
// configuration the blob decides. A plant folder's runtime.hpp instantiates
// these for its profile. S is float or Fixed16 and must match the blob's
// number type.
#include <cstdint>
#include <span>

#include "core/base/status.hpp"
#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/control/control_config.hpp"
#include "core/control/control_step.hpp"
#include "core/plants/plant_profile.hpp"

namespace imbrt {

// L = DenseT: the weights are copied into these objects; L = DenseViewT:
// they point into the blob they were loaded from, which must stay valid and
// unchanged for as long as they are used.
template <PlantProfile P, class S, template <class, int, int, Activation> class L = DenseT>
struct PlantNetworks {
  typename P::template Actor<S, L> actor;
  typename P::template Ve<S, L> ve;
  typename P::template Fallback<S, L> fallback;
  BlobMetadata metadata{};
};

// The control step over these networks (what a plant's firmware runs).
template <PlantProfile P, class S, template <class, int, int, Activation> class L = DenseT>
using PlantControlStep = ControlStepT<P, typename P::template Actor<S, L>, typename P::template Ve<S, L>,
                                      typename P::template Fallback<S, L>>;

// Parses and loads actor, VE and fallback all-or-nothing: on any failure
// `out` is unchanged. In place (L = DenseViewT), `blob` must be a v2 blob at
// an aligned address and outlive `out`'s use (see PlantNetworks).
template <PlantProfile P, class S, template <class, int, int, Activation> class L>
Status load_plant_networks(std::span<const std::byte> blob, PlantNetworks<P, S, L>& out) {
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
// error bound: P::kVeBoundSafety × bound, at least the profile's floor,
// per dimension; an entry of 0 (not calibrated), or a bound of another
// dimension (refused by the loader anyway), keeps the configured bound.
template <PlantProfile P>
constexpr typename P::State residual_bound_from_blob(const typename P::State& configured, const BlobMetadata& m) {
  typename P::State out = configured;
  if (m.ve_bound_dim != P::kStateDim) return out;
  for (int k = 0; k < P::kStateDim; ++k) {
    const float b = m.ve_bound[k];
    if (!(b > 0.0f) || !(b < 1e30f)) continue;  // also NaN/Inf from metadata that skipped the reader
    const float scaled = P::kVeBoundSafety * b;
    out[k] = scaled > P::kResidualFloorAbs[k] ? scaled : P::kResidualFloorAbs[k];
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
template <PlantProfile P>
constexpr ControlConfigT<P> configure_from_blob(ControlConfigT<P> cfg, const BlobMetadata& m) {
  constexpr std::uint64_t kMaxTicks = 0xFFFFFFFFu;
  auto saturated = [](std::uint64_t v) { return static_cast<std::uint32_t>(v < kMaxTicks ? v : kMaxTicks); };
  if (m.control_period_us != 0) cfg.period_ticks = m.control_period_us;
  const std::uint32_t extra = cfg.failsafe.stop_horizon_ticks > cfg.failsafe.bridge_horizon_ticks
                                  ? cfg.failsafe.stop_horizon_ticks - cfg.failsafe.bridge_horizon_ticks
                                  : 0u;
  const std::uint64_t bridge = std::uint64_t{m.bridge_horizon_steps} * cfg.period_ticks;
  cfg.failsafe.bridge_horizon_ticks = saturated(bridge);
  cfg.failsafe.stop_horizon_ticks = saturated(bridge + extra);
  cfg.validator.residual_abs = residual_bound_from_blob<P>(cfg.validator.residual_abs, m);
  return cfg;
}

}  // namespace imbrt
