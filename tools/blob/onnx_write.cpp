// network_to_onnx: one blob network -> an ONNX model (tools/blob/onnx_network.hpp),
// in the form onnx_to_network reads back: Sub/Mul input normalisation, Gemm
// (transB=1, the blob's out x in weights as they are) + activation per layer,
// Mul/Add output scale/offset. A step that is the identity bit for bit
// (offset +0, scale 1) is left out.
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "onnx/onnx_pb.h"  // ONNX_API, then onnx-ml.pb.h (ONNX_ML)
#include "tools/blob/onnx_network.hpp"
#include "tools/common/provenance.hpp"

namespace imb {
namespace {

static_assert(std::endian::native == std::endian::little, "raw_data is little-endian");

bool all_bits(const std::vector<float>& v, float value) {
  for (float x : v)
    if (std::bit_cast<std::uint32_t>(x) != std::bit_cast<std::uint32_t>(value)) return false;
  return true;
}

class GraphWriter {
 public:
  explicit GraphWriter(onnx::GraphProto& g) : g_(g) {}

  void constant(const std::string& name, const std::vector<float>& values, std::vector<std::int64_t> dims) {
    onnx::TensorProto& t = *g_.add_initializer();
    t.set_name(name);
    t.set_data_type(onnx::TensorProto::FLOAT);
    for (std::int64_t d : dims) t.add_dims(d);
    t.set_raw_data(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
  }

  // A node reading the current tensor (and `operands`), producing `out`.
  onnx::NodeProto& node(const std::string& op, const std::string& out, const std::vector<std::string>& operands = {}) {
    onnx::NodeProto& n = *g_.add_node();
    n.set_op_type(op);
    n.set_name(out);
    n.add_input(current_);
    for (const std::string& o : operands) n.add_input(o);
    n.add_output(out);
    current_ = out;
    return n;
  }

  void start(const std::string& input) { current_ = input; }
  // The last node's output becomes the graph's output name.
  void finish(const std::string& output) { g_.mutable_node(g_.node_size() - 1)->set_output(0, output); }

 private:
  onnx::GraphProto& g_;
  std::string current_;
};

void add_value(google::protobuf::RepeatedPtrField<onnx::ValueInfoProto>& values, const std::string& name, int dim) {
  onnx::ValueInfoProto& v = *values.Add();
  v.set_name(name);
  onnx::TypeProto::Tensor& t = *v.mutable_type()->mutable_tensor_type();
  t.set_elem_type(onnx::TensorProto::FLOAT);
  t.mutable_shape()->add_dim()->set_dim_param("N");
  t.mutable_shape()->add_dim()->set_dim_value(dim);
}

void add_attribute(onnx::NodeProto& n, const char* name, std::int64_t value) {
  onnx::AttributeProto& a = *n.add_attribute();
  a.set_name(name);
  a.set_type(onnx::AttributeProto::INT);
  a.set_i(value);
}

}  // namespace

std::string network_to_onnx(const HostNetwork& net) {
  onnx::ModelProto model;
  model.set_ir_version(7);
  model.set_producer_name("imbrt");
  model.set_producer_version(build_commit());
  onnx::OperatorSetIdProto& opset = *model.add_opset_import();
  opset.set_domain("");
  opset.set_version(13);
  const std::string role = imbrt::to_string(net.role);
  onnx::StringStringEntryProto& role_entry = *model.add_metadata_props();
  role_entry.set_key("imbrt.role");
  role_entry.set_value(role);
  onnx::GraphProto& g = *model.mutable_graph();
  g.set_name(role);
  if (net.residual)
    g.set_doc_string("residual: the output is the change of the first " + std::to_string(net.output_dim()) +
                     " inputs (imbrt adds them back)");
  add_value(*g.mutable_input(), "input", net.input_dim());
  add_value(*g.mutable_output(), "output", net.output_dim());

  GraphWriter w(g);
  w.start("input");
  const auto in = static_cast<std::int64_t>(net.input_dim());
  if (!all_bits(net.input_offset, 0.0f)) {
    w.constant("input_offset", net.input_offset, {in});
    w.node("Sub", "input_centred", {"input_offset"});
  }
  if (!all_bits(net.input_scale, 1.0f)) {
    w.constant("input_scale", net.input_scale, {in});
    w.node("Mul", "input_normalised", {"input_scale"});
  }
  for (std::size_t k = 0; k < net.layers.size(); ++k) {
    const HostLayer& l = net.layers[k];
    const std::string p = "layer" + std::to_string(k);
    w.constant(p + ".weight", l.weight, {l.out, l.in});
    w.constant(p + ".bias", l.bias, {l.out});
    add_attribute(w.node("Gemm", p + ".linear", {p + ".weight", p + ".bias"}), "transB", 1);
    if (l.activation == Activation::relu) w.node("Relu", p + ".relu");
    if (l.activation == Activation::tanh) w.node("Tanh", p + ".tanh");
  }
  const auto out = static_cast<std::int64_t>(net.output_dim());
  if (!all_bits(net.output_scale, 1.0f)) {
    w.constant("output_scale", net.output_scale, {out});
    w.node("Mul", "output_scaled", {"output_scale"});
  }
  if (!all_bits(net.output_offset, 0.0f)) {
    w.constant("output_offset", net.output_offset, {out});
    w.node("Add", "output_offset_added", {"output_offset"});
  }
  w.finish("output");
  std::string bytes;
  if (!model.SerializeToString(&bytes)) throw std::runtime_error("ONNX model of the " + role + " does not serialise");
  return bytes;
}

}  // namespace imb
