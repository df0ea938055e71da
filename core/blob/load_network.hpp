#pragma once
// Loading a parsed blob into compiled models (the Prepare half of a
// Prepare/Eval split): everything is validated first, then committed, so a
// failed load changes nothing and the model already loaded stays usable.
// Models of DenseT layers get copies of the weights (any readable version);
// models of DenseViewT layers (core/nn/dense_view.hpp) are bound to the
// weights in the blob's own bytes, which must then be a v2 blob starting at a
// multiple of blob::kArrayAlignment, and must outlive the model unchanged.
//
//   BlobView view;                               // views into `bytes`
//   if (parse_blob(bytes, view) != Status::ok) ...
//   CartpoleActor<float> actor;  CartpoleVe<float> ve;  CartpoleFallback<float> fb;
//   Status s = load_network(view, Role::actor, actor);                   // one network
//   Status t = load_networks(view, LoadTarget{Role::actor, actor},       // several, all or nothing
//                            LoadTarget{Role::ve, ve}, LoadTarget{Role::fallback, fb});
#include "core/base/attributes.hpp"
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>

#include "core/blob/blob_reader.hpp"
#include "core/blob/blob_view.hpp"
#include "core/base/byte_io.hpp"
#include "core/nn/dense_view.hpp"
#include "core/nn/fixed16.hpp"
#include "core/nn/mlp.hpp"
#include "core/base/status.hpp"

namespace imbrt {

namespace detail {

template <class Scalar>
constexpr NumberType number_type_of_scalar() {
  return std::is_same_v<Scalar, float> ? NumberType::float32 : NumberType::fixed16;
}
template <class Model>
constexpr NumberType number_type_of() {
  return number_type_of_scalar<typename Model::ScalarType>();
}

template <class Model, std::size_t... I>
constexpr bool in_place_layers(std::index_sequence<I...>) {
  constexpr bool all = (Model::template Layer<I>::kInPlace && ...);
  constexpr bool none = (!Model::template Layer<I>::kInPlace && ...);
  static_assert(all || none, "a model's layers are all in place or all owning");
  return all;
}
// True when Model reads its weights in place from the blob.
template <class Model>
constexpr bool is_in_place() {
  return in_place_layers<Model>(std::make_index_sequence<Model::kLayers>{});
}

inline bool aligned_for_in_place(std::span<const std::byte> array) {
  return reinterpret_cast<std::uintptr_t>(array.data()) % blob::kArrayAlignment == 0;
}

// What check_layer needs to know of a compiled layer. The checks themselves
// are one function for every shape (flash: one copy, not one a layer type).
struct LayerSpec {
  int in = 0;
  int out = 0;
  Activation activation = Activation::identity;
  bool in_place = false;
  int stride = 0;  // in-place layers: the kernel's row stride
};

IMBRT_LOAD_TIME [[gnu::noinline]] inline Status check_layer_spec(const LayerView& l, NumberType type, const LayerSpec& spec) {
  if (l.in != spec.in || l.out != spec.out || l.activation != spec.activation) return Status::shape_mismatch;
  const std::size_t w = blob::weight_bytes(type);
  const auto out = static_cast<std::size_t>(spec.out);
  if (l.weight.size() != w * static_cast<std::size_t>(l.row_stride) * out || l.bias.size() != 4u * out)
    return Status::truncated;
  if (spec.in_place) {
    if (l.row_stride != spec.stride) return Status::needs_v2_layout;
    if (!aligned_for_in_place(l.weight) || !aligned_for_in_place(l.bias)) return Status::misaligned_blob;
  }
  if (type == NumberType::float32) {
    if (!blob::all_finite(l.weight) || !blob::all_finite(l.bias)) return Status::non_finite;
  } else {
    if (!blob::frac_ok(l.weight_frac_bits) || !blob::frac_ok(l.output_frac_bits)) return Status::bad_q_format;
    if (!blob::accumulator_headroom_ok(l)) return Status::bad_q_format;
  }
  return Status::ok;
}


// Integer normalisation parameters of a fixed-point network; false when a
// scale or offset does not fit the Q16.16 / int16 ranges.
// One copy for every shape; the arrays hold `in` and `out` entries (nullptr:
// only check that every value converts).
IMBRT_LOAD_TIME [[gnu::noinline]] inline bool make_fixed_normalisation_arrays(const NetworkView& n, int in, int out,
                                                              std::int32_t* input_offset_q16,
                                                              fx::QMultiplier* input_multiplier,
                                                              fx::QMultiplier* output_multiplier,
                                                              std::int32_t* output_offset_q16) {
  const int last_frac = n.layers[n.layer_count - 1].output_frac_bits;
  std::int32_t offset = 0;
  fx::QMultiplier multiplier;
  for (int i = 0; i < in; ++i) {
    if (!fx::make_q16(le::f32_at(n.input_offset, i), offset)) return false;
    if (!fx::make_multiplier(le::f32_at(n.input_scale, i), n.input_frac_bits - fx::kPhysicalFracBits, multiplier))
      return false;
    if (input_offset_q16 != nullptr) input_offset_q16[i] = offset;
    if (input_multiplier != nullptr) input_multiplier[i] = multiplier;
  }
  for (int j = 0; j < out; ++j) {
    if (!fx::make_q16(le::f32_at(n.output_offset, j), offset)) return false;
    if (!fx::make_multiplier(le::f32_at(n.output_scale, j), fx::kPhysicalFracBits - last_frac, multiplier))
      return false;
    if (output_offset_q16 != nullptr) output_offset_q16[j] = offset;
    if (output_multiplier != nullptr) output_multiplier[j] = multiplier;
  }
  return true;
}

template <int In, int Out>
bool make_fixed_normalisation(const NetworkView& n, NormalisationT<Fixed16, In, Out>& q) {
  q.input_frac_bits = n.input_frac_bits;
  return make_fixed_normalisation_arrays(n, In, Out, q.input_offset_q16.data(), q.input_multiplier.data(),
                                         q.output_multiplier.data(), q.output_offset_q16.data());
}

template <class Layer>
void commit_layer_copy(const LayerView& l, int in_frac, Layer& layer) {
  for (int o = 0; o < Layer::kOut; ++o) {
    for (int i = 0; i < Layer::kIn; ++i) {
      const std::size_t at = static_cast<std::size_t>(o) * l.row_stride + i;
      if constexpr (std::is_same_v<typename Layer::Scalar, float>) {
        layer.weight(o, i) = le::f32_at(l.weight, at);
      } else {
        layer.set_weight(o, i, le::i16_at(l.weight, at));
      }
    }
    if constexpr (std::is_same_v<typename Layer::Scalar, float>) {
      layer.bias[o] = le::f32_at(l.bias, o);
    } else {
      layer.bias[o] = le::i32_at(l.bias, o);
    }
  }
  if constexpr (!std::is_same_v<typename Layer::Scalar, float>) {
    layer.set_formats(in_frac, l.weight_frac_bits, l.output_frac_bits);
  }
}

template <class Layer>
void commit_layer(const LayerView& l, int in_frac, Layer& layer) {
  using Scalar = typename Layer::Scalar;
  if constexpr (Layer::kInPlace) {
    // check_layer proved v2 rows and alignment; the bytes are little-endian values.
    using W = std::conditional_t<std::is_same_v<Scalar, float>, float, std::int16_t>;
    using B = std::conditional_t<std::is_same_v<Scalar, float>, float, std::int32_t>;
    layer.bind(reinterpret_cast<const W*>(l.weight.data()), reinterpret_cast<const B*>(l.bias.data()));
    if constexpr (!std::is_same_v<Scalar, float>) layer.set_formats(in_frac, l.weight_frac_bits, l.output_frac_bits);
  } else {
    commit_layer_copy(l, in_frac, layer);
  }
}

template <class Model, std::size_t... I>
void commit_layers(const NetworkView& n, Model& model, std::index_sequence<I...>) {
  (commit_layer(n.layers[I], I == 0 ? n.input_frac_bits : n.layers[I == 0 ? 0 : I - 1].output_frac_bits,
                std::get<I>(model.layers)),
   ...);
}

}  // namespace detail

namespace detail {
// What check_network needs to know of a compiled model.
struct NetworkSpec {
  NumberType type = NumberType::float32;
  bool in_place = false;
  int layers = 0;
  int in = 0;
  int out = 0;
  bool residual = false;
  const LayerSpec* layer = nullptr;  // `layers` entries
};

template <class Layer>
constexpr LayerSpec layer_spec() {
  if constexpr (Layer::kInPlace) {
    // The kernel's row stride is the v2 layout's (checked at compile time),
    // so a v2 view has the rows the kernel reads; then only the address can be wrong.
    static_assert(blob::weight_row_stride(2, number_type_of_scalar<typename Layer::Scalar>(), Layer::kIn) ==
                  Layer::kStride);
    return LayerSpec{Layer::kIn, Layer::kOut, Layer::kActivation, true, Layer::kStride};
  } else {
    return LayerSpec{Layer::kIn, Layer::kOut, Layer::kActivation, false, 0};
  }
}
template <class Model, std::size_t... I>
constexpr std::array<LayerSpec, Model::kLayers> layer_specs(std::index_sequence<I...>) {
  return {layer_spec<typename Model::template Layer<I>>()...};
}
template <class Model>
inline constexpr std::array<LayerSpec, Model::kLayers> kLayerSpecs =
    layer_specs<Model>(std::make_index_sequence<Model::kLayers>{});

// check_network's body, one copy for every model (flash).
IMBRT_LOAD_TIME [[gnu::noinline]] inline Status check_network_spec(NumberType type, const NetworkView* n,
                                                                   const NetworkSpec& spec) {
  if (n == nullptr) return Status::missing_network;
  if (type != spec.type) return Status::number_type_mismatch;
  if (spec.in_place && !blob::has_aligned_layout(n->format_version)) return Status::needs_v2_layout;
  if (n->layer_count != spec.layers || n->input_dim != spec.in || n->output_dim != spec.out ||
      n->residual != spec.residual)
    return Status::shape_mismatch;
  for (int i = 0; i < spec.layers; ++i) {
    if (Status s = check_layer_spec(n->layers[i], type, spec.layer[i]); s != Status::ok) return s;
  }
  const auto in = static_cast<std::size_t>(spec.in), out = static_cast<std::size_t>(spec.out);
  if (n->input_offset.size() != 4u * in || n->input_scale.size() != 4u * in || n->output_scale.size() != 4u * out ||
      n->output_offset.size() != 4u * out)
    return Status::truncated;
  if (!blob::normalisation_ok(*n)) return Status::non_finite;
  if (spec.type == NumberType::fixed16) {
    if (!blob::frac_ok(n->input_frac_bits)) return Status::bad_q_format;
    if (!make_fixed_normalisation_arrays(*n, spec.in, spec.out, nullptr, nullptr, nullptr, nullptr))
      return Status::bad_q_format;
  }
  return Status::ok;
}
}  // namespace detail

// Validates network view `n` (nullptr: the blob has none) of a blob of
// number type `type` against Model's compiled shape, touching no model.
template <class Model>
Status check_network(NumberType type, const NetworkView* n) {
  static constexpr detail::NetworkSpec kSpec{detail::number_type_of<Model>(), detail::is_in_place<Model>(),
                                             Model::kLayers,  Model::kIn, Model::kOut, Model::kResidual,
                                             detail::kLayerSpecs<Model>.data()};
  return detail::check_network_spec(type, n, kSpec);
}

// Validates network `role` of `blob` against Model's compiled shape without
// touching any model. On success `*found` points at the network's view.
template <class Model>
Status check_network(const BlobView& blob, Role role, const NetworkView** found = nullptr) {
  const NetworkView* n = blob.find(role);
  if (Status s = check_network<Model>(blob.number_type, n); s != Status::ok) return s;
  if (found != nullptr) *found = n;
  return Status::ok;
}

// Copies a network that check_network accepted into `model`. Cannot fail.
template <class Model>
void commit_network(const NetworkView& n, Model& model) {
  detail::commit_layers(n, model, std::make_index_sequence<Model::kLayers>{});
  if constexpr (detail::number_type_of<Model>() == NumberType::float32) {
    for (int i = 0; i < Model::kIn; ++i) {
      model.norm.input_offset[i] = le::f32_at(n.input_offset, i);
      model.norm.input_scale[i] = le::f32_at(n.input_scale, i);
    }
    for (int j = 0; j < Model::kOut; ++j) {
      model.norm.output_scale[j] = le::f32_at(n.output_scale, j);
      model.norm.output_offset[j] = le::f32_at(n.output_offset, j);
    }
  } else {
    detail::make_fixed_normalisation(n, model.norm);
  }
}

template <class Model>
Status load_network(const BlobView& blob, Role role, Model& model) {
  const NetworkView* n = nullptr;
  if (Status s = check_network<Model>(blob, role, &n); s != Status::ok) return s;
  commit_network(*n, model);
  return Status::ok;
}

// One model to fill from a blob, for load_networks.
template <class Model>
struct LoadTarget {
  Role role;
  Model& model;
};
template <class Model>
LoadTarget(Role, Model&) -> LoadTarget<Model>;

// Loads several networks of one blob all-or-nothing: every target is checked
// before any is written; the first failure is returned and nothing changes.
template <class... Models>
Status load_networks(const BlobView& blob, LoadTarget<Models>... targets) {
  Status s = Status::ok;
  ((s = (s == Status::ok ? check_network<Models>(blob, targets.role) : s)), ...);
  if (s != Status::ok) return s;
  (commit_network(*blob.find(targets.role), targets.model), ...);
  return Status::ok;
}

// The same from a blob validate_blob accepted, reading one network view at a
// time (find_network) so the stack holds one NetworkView, not a BlobView.
template <class... Models>
Status load_networks(std::span<const std::byte> validated, const BlobSummary& summary, LoadTarget<Models>... targets) {
  NetworkView n;
  auto view_of = [&](Role role) { return find_network(validated, summary, role, n) == Status::ok ? &n : nullptr; };
  Status s = Status::ok;
  ((s = (s == Status::ok ? check_network<Models>(summary.number_type, view_of(targets.role)) : s)), ...);
  if (s != Status::ok) return s;
  ((view_of(targets.role), commit_network(n, targets.model)), ...);
  return Status::ok;
}

}  // namespace imbrt
