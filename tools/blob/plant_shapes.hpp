#pragma once
// What a blob for a plant must hold, as data: its identity, action scale and
// the compiled shape (layers, activations, residual) of each network role,
// read off the plant's profile (core/plants/plant_profile.hpp). The
// importer checks a model against this instead of naming a plant.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/plants/plant_profile.hpp"
#include "tools/blob/host_blob.hpp"
#include "tools/blob/plant_check.hpp"

namespace imb {

struct LayerShape {
  int in = 0;
  int out = 0;
  Activation activation = Activation::identity;
  bool operator==(const LayerShape&) const = default;
};

struct NetworkShape {
  std::vector<LayerShape> layers;
  bool residual = false;  // output = input[0:out] + f(input)
  int input_dim() const { return layers.empty() ? 0 : layers.front().in; }
  int output_dim() const { return layers.empty() ? 0 : layers.back().out; }
};

struct PlantShapes {
  PlantIdentity identity;
  float action_scale = 1.0f;
  NetworkShape actor, ve, fallback;
  std::vector<std::string> state_names;  // the profile's channel names, in state order
  // The fallback's gains (action = gains · state) when the plant has a
  // linearisation the host can compute them from; empty otherwise.
  std::vector<float> linear_fallback_gains;
  const NetworkShape& of(Role role) const { return role == Role::ve ? ve : role == Role::fallback ? fallback : actor; }
};

// The layer shapes a compiled core model has: what the runtime will load.
template <class Model>
NetworkShape compiled_network_shape() {
  NetworkShape s;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (s.layers.push_back({Model::template Layer<I>::kIn, Model::template Layer<I>::kOut,
                         Model::template Layer<I>::kActivation}),
     ...);
  }(std::make_index_sequence<Model::kLayers>{});
  s.residual = Model::kResidual;
  return s;
}

template <imbrt::PlantProfile P>
PlantShapes plant_shapes_of() {
  PlantShapes s;
  s.identity = identity_of<P>();
  s.action_scale = P::kActionScale;
  s.state_names.assign(P::kStateNames.begin(), P::kStateNames.end());
  s.actor = compiled_network_shape<typename P::template Actor<float>>();
  s.ve = compiled_network_shape<typename P::template Ve<float>>();
  s.fallback = compiled_network_shape<typename P::template Fallback<float>>();
  return s;
}

// "4->64 relu->64 relu->1 tanh".
std::string describe(const NetworkShape& shape);

// The registered plant called `name`, read off its profile through the
// registry (tools/plants/), or plants::UnknownPlant (a usage error) naming
// the known ones: the one owner of a plant's shapes, for the blob tools and
// the trainer (tools/train/train_plant.hpp). plant_shapes_named also
// computes the default linear fallback's gains (an LQR: `imb blob import`, `imb ve fit`).
PlantShapes plant_shapes_named(std::string_view name);
PlantShapes plant_runtime_shapes(std::string_view name);  // without linear_fallback_gains

}  // namespace imb
