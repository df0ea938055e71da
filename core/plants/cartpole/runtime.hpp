#pragma once
// The cart-pole product: the generic networks, loader and control step
// (core/plants/plant_runtime.hpp, core/control/) instantiated for this plant.
// S is float or Fixed16 and must match the blob's number type.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/control/control_config.hpp"
#include "core/control/control_step.hpp"
#include "core/control/sample.hpp"
#include "core/control/validator.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/plants/plant_runtime.hpp"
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

// The generic product (core/plants/plant_runtime.hpp) for this plant.
template <class S, template <class, int, int, Activation> class L = DenseT>
using CartpoleNetworks = PlantNetworks<cartpole::Profile, S, L>;
template <class S>
using CartpoleNetworksInPlace = CartpoleNetworks<S, DenseViewT>;

template <class S, template <class, int, int, Activation> class L = DenseT>
using CartpoleControlStep = cartpole::ControlStep<CartpoleActor<S, L>, CartpoleVe<S, L>, CartpoleFallback<S, L>>;

// Parses and loads actor, VE and fallback all-or-nothing (load_plant_networks).
template <class S, template <class, int, int, Activation> class L>
Status load_cartpole_networks(std::span<const std::byte> blob, CartpoleNetworks<S, L>& out) {
  return load_plant_networks(blob, out);
}

}  // namespace imbrt
