#include "tools/train/export_blob.hpp"

#include <array>
#include <stdexcept>
#include <utility>

#include "core/plants/cartpole/profile.hpp"

namespace imb::train {

namespace {

using Plant = imbrt::cartpole::Profile;

// The layer shapes a compiled core model has: what the runtime will load.
template <class Model>
std::vector<LayerSpec> compiled_shape() {
  std::vector<LayerSpec> s;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (s.push_back({Model::template Layer<I>::kIn, Model::template Layer<I>::kOut, Model::template Layer<I>::kActivation}),
     ...);
  }(std::make_index_sequence<Model::kLayers>{});
  return s;
}

std::string describe(const std::vector<LayerSpec>& l) {
  std::string s = std::to_string(l.front().in);
  for (const auto& x : l) s += "->" + std::to_string(x.out);
  return s;
}

void require_shape(const Mlp& net, const std::vector<LayerSpec>& want, const char* what) {
  const auto& got = net.layers();
  bool same = got.size() == want.size();
  for (std::size_t i = 0; same && i < got.size(); ++i)
    same = got[i].in == want[i].in && got[i].out == want[i].out && got[i].act == want[i].act;
  if (!same)
    throw std::invalid_argument(std::string("cannot export the ") + what + ": trained shape " +
                                describe(got) + " is not the product shape " + describe(want) +
                                " that core/plants/cartpole/profile.hpp compiles");
}

std::vector<int> hidden_widths(const std::vector<LayerSpec>& layers) {
  std::vector<int> w;
  for (std::size_t i = 0; i + 1 < layers.size(); ++i) w.push_back(layers[i].out);
  return w;
}

}  // namespace

std::vector<int> compiled_actor_hidden() { return hidden_widths(compiled_shape<Plant::Actor<float>>()); }
std::vector<int> compiled_ve_hidden() { return hidden_widths(compiled_shape<Plant::Ve<float>>()); }

HostNetwork to_host_network(const Mlp& net, Role role) {
  HostNetwork h;
  h.role = role;
  for (int l = 0; l < static_cast<int>(net.layers().size()); ++l) {
    const auto& spec = net.layers()[l];
    HostLayer hl;
    hl.in = spec.in;
    hl.out = spec.out;
    hl.activation = spec.act;
    const auto w = net.weight(l);
    hl.weight.resize(static_cast<std::size_t>(spec.in) * spec.out);
    for (int o = 0; o < spec.out; ++o)
      for (int i = 0; i < spec.in; ++i) hl.weight[static_cast<std::size_t>(o) * spec.in + i] = w(o, i);
    const auto b = net.bias(l);
    hl.bias.assign(b.data(), b.data() + spec.out);
    h.layers.push_back(std::move(hl));
  }
  h.input_offset.assign(net.in_dim(), 0.0f);
  h.input_scale.assign(net.in_dim(), 1.0f);
  h.output_scale.assign(net.out_dim(), 1.0f);
  h.output_offset.assign(net.out_dim(), 0.0f);
  return h;
}

HostNetwork ve_host_network(const Mlp& net, const ObsNormaliser& norm, const VeParams& params) {
  require_shape(net, compiled_shape<Plant::Ve<float>>(), "VE");
  HostNetwork ve = to_host_network(net, Role::ve);
  ve.residual = Plant::Ve<float>::kResidual;
  for (int k = 0; k < kObsDim; ++k) {
    ve.input_offset[k] = norm.offset[k];
    ve.input_scale[k] = norm.scale[k];
    ve.output_scale[k] = 1.0f / params.delta_scale[k];  // network predicts delta * delta_scale
  }
  return ve;
}

HostBlob make_cartpole_blob(const ExportInputs& in) {
  if (in.actor == nullptr) throw std::invalid_argument("cannot export: no actor");
  require_shape(*in.actor, compiled_shape<Plant::Actor<float>>(), "actor");
  HostBlob blob;
  blob.number_type = NumberType::float32;
  blob.plant_id = Plant::kPlantId;
  blob.control_period_us = Plant::kControlPeriodUs;
  blob.bridge_horizon_steps = static_cast<std::uint16_t>(in.bridge_horizon_steps);
  blob.action_scale = in.action_scale;
  blob.provenance = in.provenance.substr(0, 96);

  HostNetwork actor = to_host_network(*in.actor, Role::actor);
  for (int k = 0; k < kObsDim; ++k) {
    actor.input_offset[k] = in.obs_norm.offset[k];
    actor.input_scale[k] = in.obs_norm.scale[k];
  }
  blob.networks.push_back(std::move(actor));

  if (in.ve != nullptr) {
    blob.networks.push_back(ve_host_network(*in.ve, in.obs_norm, in.ve_params));
  }

  std::array<float, Plant::kStateDim> minus_k{};  // a = -K s
  for (int k = 0; k < Plant::kStateDim; ++k) minus_k[k] = static_cast<float>(-in.lqr_gains[k]);
  HostNetwork fb = linear_fallback_network(minus_k);
  blob.networks.push_back(std::move(fb));
  return blob;
}

}  // namespace imb::train
