// onnx_to_network: an ONNX MLP -> one blob network (tools/blob/onnx_network.hpp).
#include <bit>
#include <climits>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/onnx_model_reader.hpp"

namespace imb::onnx_detail {

Constant ModelReader::tensor_values(const onnx::TensorProto& t, const std::string& what) const {
  Constant c;
  std::int64_t n = 1;
  for (std::int64_t d : t.dims()) {
    if (d < 0 || d > kMaxElements || (n *= d) > kMaxElements)
      fail(what + ": dimensions too large for a blob network");
    c.dims.push_back(d);
  }
  if (t.data_location() == onnx::TensorProto::EXTERNAL) fail(what + ": data in an external file is not supported");
  const std::string& raw = t.raw_data();
  const auto count = static_cast<std::size_t>(n);
  if (t.data_type() == onnx::TensorProto::FLOAT) {
    if (!raw.empty()) {
      if (raw.size() != count * sizeof(float)) fail(what + ": raw data is not " + std::to_string(n) + " floats");
      c.values.resize(count);
      std::memcpy(c.values.data(), raw.data(), raw.size());
    } else {
      c.values.assign(t.float_data().begin(), t.float_data().end());
    }
  } else if (t.data_type() == onnx::TensorProto::DOUBLE) {
    std::vector<double> d(t.double_data().begin(), t.double_data().end());
    if (!raw.empty()) {
      if (raw.size() != count * sizeof(double)) fail(what + ": raw data is not " + std::to_string(n) + " doubles");
      d.resize(count);
      std::memcpy(d.data(), raw.data(), raw.size());
    }
    for (double v : d) c.values.push_back(static_cast<float>(v));
  } else {
    fail(what + ": element type " + std::to_string(t.data_type()) + " is not float or double");
  }
  if (c.values.size() != count) fail(what + ": holds " + std::to_string(c.values.size()) + " values, its dimensions " +
                                     std::to_string(n));
  return c;
}

void ModelReader::collect_constants() {
  for (const onnx::TensorProto& t : g_.initializer())
    constants_[t.name()] = tensor_values(t, "initializer " + quoted_text(t.name()));
  for (int k = 0; k < g_.node_size(); ++k) {
    const onnx::NodeProto& n = g_.node(k);
    if (n.op_type() != "Constant") continue;
    if (n.output_size() != 1) refuse(k, "a Constant has one output");
    Constant c;
    for (const onnx::AttributeProto& a : n.attribute()) {
      if (a.name() == "value") c = tensor_values(a.t(), "Constant " + quoted_text(n.name()));
      else if (a.name() == "value_float") c.values = {a.f()};
      else if (a.name() == "value_floats") c = {{a.floats_size()}, {a.floats().begin(), a.floats().end()}};
      else refuse(k, "attribute " + quoted_text(a.name()) + " is not a float constant");
    }
    constants_[n.output(0)] = std::move(c);
  }
}

std::string ModelReader::graph_input() const {
  std::vector<const onnx::ValueInfoProto*> data;
  for (const onnx::ValueInfoProto& v : g_.input())
    if (!constants_.contains(v.name())) data.push_back(&v);  // IR < 4 lists initializers as inputs too
  if (data.size() != 1) fail("the graph has " + std::to_string(data.size()) + " data inputs, an MLP has one");
  check_value_shape(*data.front(), want_.input_dim(), "input");
  if (g_.output_size() != 1) fail("the graph has " + std::to_string(g_.output_size()) + " outputs, an MLP has one");
  check_value_shape(g_.output(0), want_.output_dim(), "output");
  return data.front()->name();
}

// A float tensor of rank 1 or 2 whose last dimension, when fixed, is `want_last`.
void ModelReader::check_value_shape(const onnx::ValueInfoProto& v, int want_last, const char* what) const {
  const std::string name = std::string("graph ") + what + " " + quoted_text(v.name());
  if (!v.type().has_tensor_type()) fail(name + " is not a tensor");
  const onnx::TypeProto::Tensor& t = v.type().tensor_type();
  if (t.elem_type() != onnx::TensorProto::FLOAT) fail(name + " is not float (element type " +
                                                      std::to_string(t.elem_type()) + ")");
  if (!t.has_shape()) return;
  const int rank = t.shape().dim_size();
  if (rank < 1 || rank > 2) fail(name + " has rank " + std::to_string(rank) + ", not [N, features] or [features]");
  const onnx::TensorShapeProto::Dimension& last = t.shape().dim(rank - 1);
  if (last.has_dim_value() && last.dim_value() != want_last)
    fail(name + " has " + std::to_string(last.dim_value()) + " features, the plant's network " + std::to_string(want_last));
}

const Constant& ModelReader::constant_operand(int node, int index) const {
  const onnx::NodeProto& n = g_.node(node);
  if (index >= n.input_size()) refuse(node, "operand " + std::to_string(index) + " missing");
  const auto it = constants_.find(n.input(index));
  if (it == constants_.end())
    refuse(node, "operand " + quoted_text(n.input(index)) + " is not a constant (initializer or Constant)");
  return it->second;
}

// A constant applied per channel: `channels` values or one broadcast value.
std::vector<float> ModelReader::per_channel(int node, const Constant& c, int channels) const {
  if (c.values.size() == 1) return std::vector<float>(static_cast<std::size_t>(channels), c.values[0]);
  if (c.values.size() != static_cast<std::size_t>(channels) || (c.dims.size() == 2 && c.dims[0] != 1) ||
      c.dims.size() > 2)
    refuse(node, "constant of " + std::to_string(c.values.size()) + " values does not apply per channel to " +
                     std::to_string(channels) + " channels");
  return c.values;
}

}  // namespace imb::onnx_detail
