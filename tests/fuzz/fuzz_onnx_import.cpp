// libFuzzer target: `imb blob import`'s model reader (tools/blob/onnx_read*.cpp)
// on arbitrary bytes, for a small shape and the cart-pole actor's. Any input
// either throws std::runtime_error or yields a network of exactly the wanted
// shape with consistent sizes, which the writer exports and the reader reads
// back bit for bit.
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/onnx_network.hpp"

namespace imb {
const char* build_commit() { return "fuzz"; }  // the writer's producer_version (tools/common/provenance.cpp)
}  // namespace imb

namespace {

using imb::Activation;

const imb::NetworkShape kShapes[] = {
    {{{3, 2, Activation::relu}, {2, 1, Activation::tanh}}, false},
    {{{4, 64, Activation::relu}, {64, 64, Activation::relu}, {64, 1, Activation::tanh}}, false},
    {{{2, 2, Activation::identity}}, true},
};

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

bool consistent(const imb::HostNetwork& n, const imb::NetworkShape& want) {
  if (n.layers.size() != want.layers.size() || n.residual != want.residual) return false;
  for (std::size_t k = 0; k < n.layers.size(); ++k) {
    const imb::HostLayer& l = n.layers[k];
    if (l.in != want.layers[k].in || l.out != want.layers[k].out || l.activation != want.layers[k].activation ||
        l.weight.size() != static_cast<std::size_t>(l.in) * static_cast<std::size_t>(l.out) ||
        l.bias.size() != static_cast<std::size_t>(l.out))
      return false;
  }
  const auto in = static_cast<std::size_t>(want.input_dim()), out = static_cast<std::size_t>(want.output_dim());
  return n.input_offset.size() == in && n.input_scale.size() == in && n.output_scale.size() == out &&
         n.output_offset.size() == out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (const imb::NetworkShape& want : kShapes) {
    imb::HostNetwork n;
    try {
      n = imb::onnx_to_network({data, size}, "fuzz.onnx", imbrt::Role::actor, want);
    } catch (const std::runtime_error&) {
      continue;
    }
    if (!consistent(n, want)) std::abort();
    const std::string again = imb::network_to_onnx(n);
    const imb::HostNetwork back = imb::onnx_to_network(
        {reinterpret_cast<const std::uint8_t*>(again.data()), again.size()}, "again.onnx", n.role, want);
    for (std::size_t k = 0; k < n.layers.size(); ++k)
      if (!same_bits(n.layers[k].weight, back.layers[k].weight) || !same_bits(n.layers[k].bias, back.layers[k].bias))
        std::abort();
    if (!same_bits(n.input_offset, back.input_offset) || !same_bits(n.input_scale, back.input_scale) ||
        !same_bits(n.output_scale, back.output_scale) || !same_bits(n.output_offset, back.output_offset))
      std::abort();
  }
  return 0;
}
