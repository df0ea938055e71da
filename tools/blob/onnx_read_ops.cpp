// The operator chain of onnx_to_network: which node becomes which part of a
// blob network, and every refusal that names a node.
#include <climits>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/onnx_model_reader.hpp"

namespace imb {
namespace onnx_detail {
namespace {

constexpr const char* kSupported =
    "imbrt reads Gemm, MatMul (+ Add), Relu, Tanh, Identity, Flatten, and Sub/Add/Mul by a constant on the "
    "input or the final output";

float float_attribute(const onnx::NodeProto& n, const char* name, float fallback) {
  for (const onnx::AttributeProto& a : n.attribute())
    if (a.name() == name) return a.f();
  return fallback;
}

std::int64_t int_attribute(const onnx::NodeProto& n, const char* name, std::int64_t fallback) {
  for (const onnx::AttributeProto& a : n.attribute())
    if (a.name() == name) return a.i();
  return fallback;
}

}  // namespace

void ModelReader::add_layer(int node, const Constant& w, bool transposed, float alpha, const Constant* bias,
                            float beta) {
  if (out_scale_ || out_offset_)
    refuse(node, "a layer after the output scale/offset: only a final scale/offset folds into the blob");
  if (layers_.size() >= static_cast<std::size_t>(imbrt::kMaxLayers))
    refuse(node, "more layers than a blob network holds (" + std::to_string(imbrt::kMaxLayers) + ")");
  if (w.dims.size() != 2) refuse(node, "the weight is not a matrix");
  const auto rows = static_cast<int>(w.dims[0]), cols = static_cast<int>(w.dims[1]);
  HostLayer l;
  l.in = transposed ? cols : rows;
  l.out = transposed ? rows : cols;
  if (l.in != width())
    refuse(node, "takes " + std::to_string(l.in) + " inputs where the network has " + std::to_string(width()));
  if (l.out < 1 || l.out > imbrt::kMaxDim) refuse(node, "output width " + std::to_string(l.out));
  l.weight.resize(static_cast<std::size_t>(l.in) * static_cast<std::size_t>(l.out));
  for (int o = 0; o < l.out; ++o)
    for (int i = 0; i < l.in; ++i) {
      const float v = w.values[transposed ? static_cast<std::size_t>(o) * l.in + i : static_cast<std::size_t>(i) * l.out + o];
      l.weight[static_cast<std::size_t>(o) * l.in + i] = alpha == 1.0f ? v : alpha * v;
    }
  l.bias.assign(static_cast<std::size_t>(l.out), 0.0f);
  if (bias != nullptr) {
    l.bias = per_channel(node, *bias, l.out);
    if (beta != 1.0f)
      for (float& b : l.bias) b *= beta;
  }
  layers_.push_back(std::move(l));
  activated_.push_back(false);
}

// Sub/Add (offset) or Mul (scale) by a constant: on the input before the
// first layer, on the output after the last.
void ModelReader::affine(int node, const Constant& c, bool multiply, bool negate) {
  const bool on_input = layers_.empty();
  auto& scale = on_input ? in_scale_ : out_scale_;
  auto& offset = on_input ? in_offset_ : out_offset_;
  std::vector<float> v = per_channel(node, c, width());
  if (multiply) {
    if (scale) refuse(node, "a second scale");
    if (!on_input && out_offset_) refuse(node, "a scale after the output offset: the blob scales, then offsets");
    scale = std::move(v);
    return;
  }
  if (offset) refuse(node, "a second offset");
  if (on_input && in_scale_) refuse(node, "an offset after the input scale: the blob's input is (x - offset) * scale");
  // The blob subtracts its input offset and adds its output offset.
  const bool subtract = on_input ? !negate : negate;
  if (subtract)
    for (float& x : v) x = -x;
  offset = std::move(v);
}

void ModelReader::apply(int node, const std::string& data_in) {
  const onnx::NodeProto& n = g_.node(node);
  const std::string& op = n.op_type();
  if (!n.domain().empty() && n.domain() != "ai.onnx")
    refuse(node, "operator domain " + quoted_text(n.domain()) + " is not ONNX's default one");
  if (n.output_size() != 1) refuse(node, std::to_string(n.output_size()) + " outputs; " + kSupported);
  const bool data_first = n.input_size() > 0 && n.input(0) == data_in;
  const bool pending = bias_pending_;
  bias_pending_ = false;
  if (op == "Identity") return;
  if (op == "Flatten") {
    if (int_attribute(n, "axis", 1) != 1) refuse(node, "Flatten with axis other than 1 reshapes the features");
    return;
  }
  if (op == "Gemm") {
    if (!data_first) refuse(node, "the network's data must be operand A");
    if (int_attribute(n, "transA", 0) != 0) refuse(node, "transA=1 transposes the batch");
    const Constant* bias = n.input_size() > 2 && !n.input(2).empty() ? &constant_operand(node, 2) : nullptr;
    add_layer(node, constant_operand(node, 1), int_attribute(n, "transB", 0) != 0, float_attribute(n, "alpha", 1.0f),
              bias, float_attribute(n, "beta", 1.0f));
    return;
  }
  if (op == "MatMul") {
    if (!data_first || n.input_size() != 2) refuse(node, "the network's data must be the left operand");
    add_layer(node, constant_operand(node, 1), false, 1.0f, nullptr, 1.0f);
    bias_pending_ = true;
    return;
  }
  if (op == "Relu" || op == "Tanh") {
    if (layers_.empty() || activated_.back() || out_scale_ || out_offset_)
      refuse(node, "an activation not directly after a layer");
    layers_.back().activation = op == "Relu" ? Activation::relu : Activation::tanh;
    activated_.back() = true;
    return;
  }
  if (op == "Add" || op == "Sub" || op == "Mul") {
    if (n.input_size() != 2) refuse(node, "two operands expected");
    if (op == "Sub" && !data_first) refuse(node, "constant - x negates the network's data");
    const Constant& c = constant_operand(node, data_first ? 1 : 0);
    if (op == "Add" && pending) {  // MatMul + Add: the layer's bias
      layers_.back().bias = per_channel(node, c, width());
      return;
    }
    affine(node, c, op == "Mul", op == "Sub");
    return;
  }
  if (op == "Sigmoid") refuse(node, "the runtime has no sigmoid activation (it has relu, tanh, identity)");
  if (op == "Div") refuse(node, "not supported: multiply by the reciprocal instead");
  refuse(node, std::string("not supported; ") + kSupported);
}

HostNetwork ModelReader::read(Role role) {
  collect_constants();
  const std::string input = graph_input();
  const std::string& output = g_.output(0).name();
  std::multimap<std::string, int> consumers;
  for (int k = 0; k < g_.node_size(); ++k)
    if (g_.node(k).op_type() != "Constant")
      for (const std::string& in : std::set<std::string>(g_.node(k).input().begin(), g_.node(k).input().end()))
        if (!constants_.contains(in)) consumers.emplace(in, k);  // once per node, however often it reads it
  std::set<int> visited;
  std::string cur = input;
  while (cur != output) {
    const auto [first, last] = consumers.equal_range(cur);
    const auto count = std::distance(first, last);
    if (count == 0) fail("tensor " + quoted_text(cur) + " feeds no node and is not the graph output");
    if (count > 1) refuse(std::next(first)->second, "tensor " + quoted_text(cur) + " feeds more than one node: "
                                                    "only a chain is supported");
    const int node = first->second;
    if (!visited.insert(node).second) refuse(node, "the graph has a cycle");
    apply(node, cur);
    cur = g_.node(node).output(0);
  }
  for (int k = 0; k < g_.node_size(); ++k)
    if (g_.node(k).op_type() != "Constant" && !visited.contains(k))
      refuse(k, "not on the path from the graph input to its output");
  if (layers_.empty()) fail("the graph has no layer (Gemm or MatMul)");

  HostNetwork net;
  net.role = role;
  net.residual = want_.residual;
  const auto in_dim = static_cast<std::size_t>(want_.input_dim());
  const auto out_dim = static_cast<std::size_t>(layers_.back().out);
  net.input_offset = in_offset_.value_or(std::vector<float>(in_dim, 0.0f));
  net.input_scale = in_scale_.value_or(std::vector<float>(in_dim, 1.0f));
  net.output_scale = out_scale_.value_or(std::vector<float>(out_dim, 1.0f));
  net.output_offset = out_offset_.value_or(std::vector<float>(out_dim, 0.0f));
  net.layers = std::move(layers_);
  NetworkShape got;
  for (const HostLayer& l : net.layers) got.layers.push_back({l.in, l.out, l.activation});
  if (got.layers != want_.layers)
    fail("the model is " + describe(got) + ", the plant's " + imbrt::to_string(role) + " is " + describe(want_));
  return net;
}

}  // namespace onnx_detail

HostNetwork onnx_to_network(std::span<const std::uint8_t> bytes, const std::string& file, Role role,
                            const NetworkShape& want) {
  onnx::ModelProto model;
  if (bytes.size() > static_cast<std::size_t>(INT_MAX) || !model.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
    throw std::runtime_error(file + ": not an ONNX model (its protobuf does not parse)");
  if (!model.has_graph()) throw std::runtime_error(file + ": an ONNX model without a graph");
  return onnx_detail::ModelReader(model.graph(), file, want).read(role);
}

}  // namespace imb
