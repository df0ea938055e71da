#include "tools/train/export_blob.hpp"

#include <stdexcept>
#include <utility>

#include "tools/train/train_config.hpp"

namespace imb::train {

namespace {

std::string describe(const std::vector<LayerSpec>& l) {
  std::string s = std::to_string(l.front().in);
  for (const auto& x : l) s += "->" + std::to_string(x.out);
  return s;
}

void require_shape(const Mlp& net, const NetworkShape& want, const char* what, const std::string& plant) {
  const auto& got = net.layers();
  const auto& layers = want.layers;
  bool same = got.size() == layers.size();
  for (std::size_t i = 0; same && i < got.size(); ++i)
    same = got[i].in == layers[i].in && got[i].out == layers[i].out && got[i].act == layers[i].activation;
  if (!same) {
    std::vector<LayerSpec> product;
    for (const LayerShape& l : layers) product.push_back({l.in, l.out, l.activation});
    throw std::invalid_argument(std::string("cannot export the ") + what + ": trained shape " +
                                describe(got) + " is not the product shape " + describe(product) +
                                " that core/plants/" + plant + "/profile.hpp compiles");
  }
}

std::vector<int> hidden_widths(const NetworkShape& shape) {
  std::vector<int> w;
  for (std::size_t i = 0; i + 1 < shape.layers.size(); ++i) w.push_back(shape.layers[i].out);
  return w;
}

}  // namespace

std::vector<int> compiled_actor_hidden(const TrainConfig& c) { return hidden_widths(plant_facts(c).runtime.actor); }
std::vector<int> compiled_ve_hidden(const TrainConfig& c) { return hidden_widths(plant_facts(c).runtime.ve); }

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

HostNetwork ve_host_network(const Mlp& net, const ObsNormaliser& norm, const VeParams& params, const PlantFacts& plant) {
  require_shape(net, plant.runtime.ve, "VE", plant.id());
  HostNetwork ve = to_host_network(net, Role::ve);
  ve.residual = plant.runtime.ve.residual;
  for (std::size_t k = 0; k < static_cast<std::size_t>(plant.dim()); ++k) {
    ve.input_offset[k] = norm.offset[k];
    ve.input_scale[k] = norm.scale[k];
    ve.output_scale[k] = 1.0f / params.delta_scale[k];  // network predicts delta * delta_scale
  }
  return ve;
}

HostBlob make_plant_blob(const ExportInputs& in, const PlantFacts& plant) {
  if (in.actor == nullptr) throw std::invalid_argument("cannot export: no actor");
  require_shape(*in.actor, plant.runtime.actor, "actor", plant.id());
  const int dim = plant.dim();
  HostBlob blob;
  blob.number_type = NumberType::float32;
  blob.plant_id = plant.id();
  blob.control_period_us = plant.runtime.identity.control_period_us;
  blob.bridge_horizon_steps = static_cast<std::uint16_t>(in.bridge_horizon_steps);
  blob.action_scale = in.action_scale;
  blob.provenance = in.provenance.substr(0, 96);

  HostNetwork actor = to_host_network(*in.actor, Role::actor);
  for (std::size_t k = 0; k < static_cast<std::size_t>(dim); ++k) {
    actor.input_offset[k] = in.obs_norm.offset[k];
    actor.input_scale[k] = in.obs_norm.scale[k];
  }
  blob.networks.push_back(std::move(actor));

  if (in.ve != nullptr) {
    blob.networks.push_back(ve_host_network(*in.ve, in.obs_norm, in.ve_params, plant));
  }

  if (in.fallback_weights.size() != static_cast<std::size_t>(dim))
    throw std::invalid_argument("cannot export: the fallback needs one weight per channel");
  std::vector<float> weights(in.fallback_weights.size());  // a = -K s
  for (std::size_t k = 0; k < weights.size(); ++k) weights[k] = static_cast<float>(in.fallback_weights[k]);
  HostNetwork fb = linear_fallback_network(weights);
  blob.networks.push_back(std::move(fb));
  return blob;
}

}  // namespace imb::train
