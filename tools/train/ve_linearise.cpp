// run_ve_linearise: a blob's VE replaced by its plant's linearisation, in the
// VE's own shape (ve_linearise.hpp says how the network computes it).
#include "tools/train/ve_linearise.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb::train {
namespace {

constexpr const char* kProvenanceMark = " +ve linearised";

std::size_t at(int row, int col, int cols) { return static_cast<std::size_t>(row * cols + col); }

[[noreturn]] void refuse(const std::string& file, const std::string& why) { throw std::runtime_error(file + ": " + why); }

}  // namespace

HostNetwork linear_ve_network(const HostNetwork& ve, const plants::ObservationModel& model, const std::string& file) {
  const int in = ve.input_dim(), dim = model.dim;
  if (in != dim + 1 || ve.output_dim() != dim)
    refuse(file, "its VE is " + std::to_string(in) + " -> " + std::to_string(ve.output_dim()) + ", the plant's model " +
                     std::to_string(dim + 1) + " -> " + std::to_string(dim));
  const std::size_t layers = ve.layers.size();
  for (std::size_t k = 0; k + 1 < layers; ++k) {
    const HostLayer& l = ve.layers[k];
    if (l.activation != Activation::relu || l.out < 2 * in)
      refuse(file, "VE layer " + std::to_string(k) + " (" + std::to_string(l.out) + " units, " +
                       imbrt::to_string(l.activation) + ") cannot carry the linear model: it needs relu and at least " +
                       std::to_string(2 * in) + " units (relu(z) and relu(-z) of each input)");
  }
  if (ve.layers.back().activation != Activation::identity)
    refuse(file, "the VE's output layer is " + std::string(imbrt::to_string(ve.layers.back().activation)) +
                     ", the linear model needs identity");
  for (float s : ve.input_scale)
    if (!(s != 0.0f) || !std::isfinite(s)) refuse(file, "the VE has a zero or non-finite input scale");
  for (float s : ve.output_scale)
    if (!(s != 0.0f) || !std::isfinite(s)) refuse(file, "the VE has a zero or non-finite output scale");

  // y = W z + b in the output scaling: physical = y · out_scale + out_offset (+ s if residual),
  // z = (p − in_offset) · in_scale, and the model's F p + c with F = [A | B] (minus [I | 0] if residual).
  std::vector<double> w(static_cast<std::size_t>(dim * in)), bias(static_cast<std::size_t>(dim));
  for (int j = 0; j < dim; ++j) {
    const double out_scale = ve.output_scale[static_cast<std::size_t>(j)];
    double b = model.c[static_cast<std::size_t>(j)] - ve.output_offset[static_cast<std::size_t>(j)];
    for (int i = 0; i < in; ++i) {
      double f = i < dim ? model.at(j, i) : model.b[static_cast<std::size_t>(j)];
      if (ve.residual && i == j) f -= 1.0;
      b += f * ve.input_offset[static_cast<std::size_t>(i)];
      w[at(j, i, in)] = f / (static_cast<double>(ve.input_scale[static_cast<std::size_t>(i)]) * out_scale);
    }
    bias[static_cast<std::size_t>(j)] = b / out_scale;
  }

  HostNetwork out = ve;
  for (std::size_t k = 0; k < layers; ++k) {
    HostLayer& l = out.layers[k];
    l.weight.assign(static_cast<std::size_t>(l.out * l.in), 0.0f);
    l.bias.assign(static_cast<std::size_t>(l.out), 0.0f);
    l.weight_q.clear();
    l.bias_q.clear();
    const bool first = k == 0, last = k + 1 == layers;
    if (!last) {
      for (int i = 0; i < in; ++i) {
        // relu(z_i) and relu(−z_i) from the input; passed through unchanged after it.
        l.weight[at(2 * i, first ? i : 2 * i, l.in)] = 1.0f;
        l.weight[at(2 * i + 1, first ? i : 2 * i + 1, l.in)] = first ? -1.0f : 1.0f;
      }
      continue;
    }
    for (int j = 0; j < dim; ++j) {
      l.bias[static_cast<std::size_t>(j)] = static_cast<float>(bias[static_cast<std::size_t>(j)]);
      for (int i = 0; i < in; ++i) {
        const float v = static_cast<float>(w[at(j, i, in)]);
        if (first) {  // a single-layer VE: W z + b directly
          l.weight[at(j, i, l.in)] = v;
        } else {
          l.weight[at(j, 2 * i, l.in)] = v;
          l.weight[at(j, 2 * i + 1, l.in)] = -v;
        }
      }
    }
  }
  return out;
}

plants::ObservationModel plant_observation_model(const HostBlob& blob, const std::string& file,
                                                 const std::string& requested_plant) {
  const PlantIdentity plant = blob_plant(blob, file, requested_plant);
  try {
    return plants::visit_plant(plant.plant_id, []<class P>() { return plants::default_observation_model<P>(); });
  } catch (const plants::NoLinearModel& e) {
    refuse(file, e.what());
  }
  return {};
}

HostBlob linearised_blob(HostBlob blob, const plants::ObservationModel& model, const std::string& file) {
  if (blob.number_type != NumberType::float32)
    refuse(file, "not a float32 blob (linearise the float blob, then `imb blob quantize` it)");
  HostNetwork* ve = nullptr;
  for (HostNetwork& n : blob.networks)
    if (n.role == Role::ve) ve = &n;
  if (ve == nullptr) refuse(file, "has no VE network to replace");
  *ve = linear_ve_network(*ve, model, file);
  blob.ve_bound.clear();  // it bounded the replaced VE's error
  const std::string mark = kProvenanceMark;
  const std::size_t room = imbrt::blob::metadata::kProvenanceSize - mark.size();
  if (blob.provenance.size() > room) {  // cut the base's text at a word, not inside one
    const std::size_t space = blob.provenance.rfind(' ', room);
    blob.provenance.resize(space == std::string::npos ? room : space);
  }
  blob.provenance += mark;
  return blob;
}

int run_ve_linearise(const VeLineariseOptions& opt) {
  check_requested_plant(opt.plant);
  const std::vector<std::uint8_t> bytes = read_file(opt.blob);
  const HostBlob base = decode_named_blob(bytes, opt.blob);
  const plants::ObservationModel model = plant_observation_model(base, opt.blob, opt.plant);
  const HostBlob out = linearised_blob(base, model, opt.blob);
  write_file(opt.out, encode_blob(out, blob_version(bytes)));
  std::printf("wrote %s: %s with its VE replaced by plant '%s''s linearisation at its operating point "
              "(s' = A s + B a + c)%s; provenance: %s\n",
              opt.out.c_str(), opt.blob.c_str(), out.plant_id.c_str(),
              base.ve_bound.empty() ? "" : "; the replaced VE's error bound dropped", out.provenance.c_str());
  const int dim = model.dim;
  std::printf("A (row: next channel)        B          c\n");
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j < dim; ++j) std::printf(" %12.6g", model.at(i, j));
    std::printf("   %12.6g %12.6g\n", model.b[static_cast<std::size_t>(i)], model.c[static_cast<std::size_t>(i)]);
  }
  return 0;
}

}  // namespace imb::train
