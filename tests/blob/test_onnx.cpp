// The ONNX reader and writer (tools/blob/onnx_network.hpp): every network of
// a blob survives export and import bit for bit; each supported form (Gemm
// both ways with alpha/beta, MatMul + Add, Identity/Flatten, input and output
// affine steps, Constant nodes) reads as the blob network it means; anything
// else is refused naming the node, its op type and why.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "onnx/onnx_pb.h"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/example_blob.hpp"
#include "tools/blob/host_forward.hpp"
#include "tools/blob/onnx_network.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/common/sha256.hpp"

namespace {

using imb::Activation;
using imb::HostNetwork;
using imb::NetworkShape;
using imb::Role;

// A small network shape for hand-built models: 3 -> 2 relu -> 1 tanh.
const NetworkShape kSmall{{{3, 2, Activation::relu}, {2, 1, Activation::tanh}}, false};

// Builds ONNX graphs node by node with the protobuf classes.
class ModelBuilder {
 public:
  explicit ModelBuilder(int in = 3, int out = 1) {
    model_.set_ir_version(7);
    model_.add_opset_import()->set_version(13);
    value(*graph().add_input(), "x", in);
    value(*graph().add_output(), "y", out);
  }
  onnx::GraphProto& graph() { return *model_.mutable_graph(); }
  void constant(const std::string& name, std::vector<float> v, std::vector<std::int64_t> dims) {
    onnx::TensorProto& t = *graph().add_initializer();
    t.set_name(name);
    t.set_data_type(onnx::TensorProto::FLOAT);
    for (auto d : dims) t.add_dims(d);
    for (float f : v) t.add_float_data(f);
  }
  onnx::NodeProto& node(const std::string& op, std::vector<std::string> in, const std::string& out) {
    onnx::NodeProto& n = *graph().add_node();
    n.set_op_type(op);
    n.set_name("n_" + out);
    for (auto& s : in) n.add_input(s);
    n.add_output(out);
    return n;
  }
  static void attr(onnx::NodeProto& n, const char* name, std::int64_t i) {
    auto& a = *n.add_attribute();
    a.set_name(name);
    a.set_type(onnx::AttributeProto::INT);
    a.set_i(i);
  }
  static void attr_f(onnx::NodeProto& n, const char* name, float f) {
    auto& a = *n.add_attribute();
    a.set_name(name);
    a.set_type(onnx::AttributeProto::FLOAT);
    a.set_f(f);
  }
  std::vector<std::uint8_t> bytes() const {
    std::string s;
    model_.SerializeToString(&s);
    return {s.begin(), s.end()};
  }

 private:
  static void value(onnx::ValueInfoProto& v, const std::string& name, int dim) {
    v.set_name(name);
    auto& t = *v.mutable_type()->mutable_tensor_type();
    t.set_elem_type(onnx::TensorProto::FLOAT);
    t.mutable_shape()->add_dim()->set_dim_param("N");
    t.mutable_shape()->add_dim()->set_dim_value(dim);
  }
  onnx::ModelProto model_;
};

// 3 -> 2 weights (out x in) and biases, 2 -> 1.
const std::vector<float> kW1{0.5f, -1.25f, 2.0f, 0.75f, 0.125f, -3.0f}, kB1{0.1f, -0.2f};
const std::vector<float> kW2{1.5f, -0.5f}, kB2{0.05f};

std::vector<float> transposed(const std::vector<float>& w, int out, int in) {
  std::vector<float> t(w.size());
  for (int o = 0; o < out; ++o)
    for (int i = 0; i < in; ++i) t[static_cast<std::size_t>(i * out + o)] = w[static_cast<std::size_t>(o * in + i)];
  return t;
}

// The hidden layer in the form the test picks, then Relu, Gemm(transB=1), Tanh -> "y".
ModelBuilder small_model(const std::string& first_layer_form) {
  ModelBuilder m;
  m.constant("w2", kW2, {1, 2});
  m.constant("b2", kB2, {1});
  if (first_layer_form == "gemm_transB") {
    m.constant("w1", kW1, {2, 3});
    m.constant("b1", kB1, {2});
    ModelBuilder::attr(m.node("Gemm", {"x", "w1", "b1"}, "h"), "transB", 1);
  } else if (first_layer_form == "gemm") {
    m.constant("w1", transposed(kW1, 2, 3), {3, 2});
    m.constant("b1", kB1, {2});
    m.node("Gemm", {"x", "w1", "b1"}, "h");
  } else {  // MatMul + Add, bias first, behind Identity and Flatten
    m.constant("w1", transposed(kW1, 2, 3), {3, 2});
    m.constant("b1", kB1, {2});
    m.node("Identity", {"x"}, "x1");
    m.node("Flatten", {"x1"}, "x2");
    m.node("MatMul", {"x2", "w1"}, "hm");
    m.node("Add", {"b1", "hm"}, "h");
  }
  m.node("Relu", {"h"}, "r");
  ModelBuilder::attr(m.node("Gemm", {"r", "w2", "b2"}, "z"), "transB", 1);
  m.node("Tanh", {"z"}, "y");
  return m;
}

HostNetwork read(const ModelBuilder& m, const NetworkShape& shape = kSmall) {
  return imb::onnx_to_network(m.bytes(), "model.onnx", Role::actor, shape);
}

std::string refusal(const ModelBuilder& m, const NetworkShape& shape = kSmall) {
  try {
    read(m, shape);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(OnnxImport, EveryLayerFormReadsAsTheSameWeights) {
  for (const char* form : {"gemm_transB", "gemm", "matmul_add"}) {
    SCOPED_TRACE(form);
    const HostNetwork n = read(small_model(form));
    ASSERT_EQ(n.layers.size(), 2u);
    EXPECT_EQ(n.layers[0].weight, kW1);
    EXPECT_EQ(n.layers[0].bias, kB1);
    EXPECT_EQ(n.layers[0].activation, Activation::relu);
    EXPECT_EQ(n.layers[1].weight, kW2);
    EXPECT_EQ(n.layers[1].activation, Activation::tanh);
    EXPECT_EQ(n.input_scale, std::vector<float>(3, 1.0f));
    EXPECT_EQ(n.output_offset, std::vector<float>(1, 0.0f));
  }
}

TEST(OnnxImport, GemmAlphaAndBetaScaleWeightsAndBias) {
  ModelBuilder m;
  m.constant("w1", kW1, {2, 3});
  m.constant("b1", kB1, {2});
  m.constant("w2", kW2, {1, 2});
  auto& g = m.node("Gemm", {"x", "w1", "b1"}, "h");
  ModelBuilder::attr(g, "transB", 1);
  ModelBuilder::attr_f(g, "alpha", 2.0f);
  ModelBuilder::attr_f(g, "beta", 0.5f);
  m.node("Relu", {"h"}, "r");
  ModelBuilder::attr(m.node("Gemm", {"r", "w2"}, "z"), "transB", 1);  // no C: bias 0
  m.node("Tanh", {"z"}, "y");
  const HostNetwork n = read(m);
  EXPECT_EQ(n.layers[0].weight[1], -2.5f);
  EXPECT_EQ(n.layers[0].bias[1], -0.1f);
  EXPECT_EQ(n.layers[1].bias, std::vector<float>{0.0f});
}

TEST(OnnxImport, InputAndFinalAffineStepsFoldIntoTheNormalisation) {
  ModelBuilder m = small_model("gemm_transB");
  // Rename "y" (the Tanh's output) and append (x - 1) * 0.5 in front, * 10 + 3 behind.
  onnx::GraphProto& g = m.graph();
  g.mutable_node(g.node_size() - 1)->set_output(0, "t");
  g.mutable_node(0)->set_input(0, "xs");
  m.constant("off", {1.0f, 2.0f, 3.0f}, {3});
  m.constant("sc", {0.5f}, {});
  m.constant("k", {10.0f}, {1});
  m.constant("c", {3.0f}, {1});
  m.node("Sub", {"x", "off"}, "xc");
  m.node("Mul", {"sc", "xc"}, "xs");
  m.node("Mul", {"t", "k"}, "ts");
  m.node("Add", {"ts", "c"}, "y");
  const HostNetwork n = read(m);
  EXPECT_EQ(n.input_offset, (std::vector<float>{1.0f, 2.0f, 3.0f}));
  EXPECT_EQ(n.input_scale, std::vector<float>(3, 0.5f));
  EXPECT_EQ(n.output_scale, std::vector<float>{10.0f});
  EXPECT_EQ(n.output_offset, std::vector<float>{3.0f});
}

TEST(OnnxImport, ConstantNodesAreConstants) {
  ModelBuilder m = small_model("gemm_transB");
  onnx::GraphProto& g = m.graph();
  g.mutable_node(g.node_size() - 1)->set_output(0, "t");
  auto& k = m.node("Constant", {}, "k");
  auto& a = *k.add_attribute();
  a.set_name("value_float");
  a.set_type(onnx::AttributeProto::FLOAT);
  a.set_f(10.0f);
  m.node("Mul", {"t", "k"}, "y");
  EXPECT_EQ(read(m).output_scale, std::vector<float>{10.0f});
}

// Each refusal names the node (name and op type) and the reason.
void expect_refused(const ModelBuilder& m, const std::vector<std::string>& parts) {
  const std::string what = refusal(m);
  for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
}

TEST(OnnxImport, RefusesUnsupportedNodesNamingThem) {
  {
    ModelBuilder m = small_model("gemm_transB");
    m.graph().mutable_node(1)->set_op_type("Sigmoid");  // the Relu
    expect_refused(m, {"model.onnx", "'n_r'", "Sigmoid", "no sigmoid"});
  }
  {
    ModelBuilder m = small_model("gemm_transB");
    m.graph().mutable_node(1)->set_op_type("LeakyRelu");
    expect_refused(m, {"'n_r'", "LeakyRelu", "not supported"});
  }
  {
    ModelBuilder m = small_model("gemm_transB");
    ModelBuilder::attr(*m.graph().mutable_node(0), "transA", 1);
    expect_refused(m, {"'n_h'", "Gemm", "transA"});
  }
  {
    ModelBuilder m = small_model("gemm_transB");
    m.graph().mutable_node(0)->set_input(1, "x");  // weight from the data, not a constant
    expect_refused(m, {"Gemm", "not a constant"});
  }
  {
    ModelBuilder m = small_model("gemm_transB");
    m.node("Relu", {"x"}, "side");  // a second consumer of the input
    expect_refused(m, {"'n_side'", "more than one node"});
  }
  {
    ModelBuilder m = small_model("gemm_transB");
    m.graph().mutable_node(0)->set_domain("com.example");
    expect_refused(m, {"'n_h'", "domain"});
  }
}

TEST(OnnxImport, RefusesWhatTheBlobCannotRepresent) {
  {  // a scale between layers
    ModelBuilder m = small_model("gemm_transB");
    onnx::GraphProto& g = m.graph();
    g.mutable_node(1)->set_output(0, "r0");  // Relu -> Mul -> Gemm
    m.constant("k", {2.0f}, {1});
    m.node("Mul", {"r0", "k"}, "r");
    expect_refused(m, {"'n_z'", "Gemm", "after the output scale"});
  }
  {  // an activation without a layer before it
    ModelBuilder m = small_model("gemm_transB");
    onnx::GraphProto& g = m.graph();
    g.mutable_node(g.node_size() - 1)->set_output(0, "t");
    m.node("Tanh", {"t"}, "y");
    expect_refused(m, {"Tanh", "not directly after a layer"});
  }
}

TEST(OnnxImport, RefusesAnotherShapeThanThePlants) {
  const NetworkShape wider{{{3, 4, Activation::relu}, {4, 1, Activation::tanh}}, false};
  const std::string what = refusal(small_model("gemm_transB"), wider);
  EXPECT_NE(what.find("the model is 3->2 relu->1 tanh, the plant's actor is 3->4 relu->1 tanh"), std::string::npos)
      << what;
}

TEST(OnnxImport, RefusesAnotherActivationThanThePlants) {
  const NetworkShape relu_out{{{3, 2, Activation::relu}, {2, 1, Activation::identity}}, false};
  const std::string what = refusal(small_model("gemm_transB"), relu_out);
  EXPECT_NE(what.find("the model is 3->2 relu->1 tanh, the plant's actor is 3->2 relu->1 identity"), std::string::npos)
      << what;
}

TEST(OnnxImport, RefusesBytesThatAreNoModel) {
  const std::vector<std::uint8_t> junk{0xff, 0xff, 0xff, 0x01, 0x02};
  EXPECT_THROW(imb::onnx_to_network(junk, "junk.onnx", Role::actor, kSmall), std::runtime_error);
  ModelBuilder m(5, 1);
  EXPECT_NE(refusal(m).find("graph input 'x' has 5 features, the plant's network 3"), std::string::npos) << refusal(m);
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expect_same_network(const HostNetwork& a, const HostNetwork& b) {
  EXPECT_EQ(a.role, b.role);
  EXPECT_EQ(a.residual, b.residual);
  EXPECT_TRUE(same_bits(a.input_offset, b.input_offset));
  EXPECT_TRUE(same_bits(a.input_scale, b.input_scale));
  EXPECT_TRUE(same_bits(a.output_scale, b.output_scale));
  EXPECT_TRUE(same_bits(a.output_offset, b.output_offset));
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (std::size_t k = 0; k < a.layers.size(); ++k) {
    EXPECT_EQ(a.layers[k].activation, b.layers[k].activation);
    EXPECT_TRUE(same_bits(a.layers[k].weight, b.layers[k].weight)) << "layer " << k;
    EXPECT_TRUE(same_bits(a.layers[k].bias, b.layers[k].bias)) << "layer " << k;
  }
}

TEST(OnnxRoundTrip, EveryNetworkOfABlobComesBackBitForBit) {
  imb::HostBlob blob = imb::make_example_blob(7);
  blob.networks[0].input_offset[1] = -0.0f;  // a negative zero is not "no offset"
  blob.networks[0].output_offset[0] = 0.25f;
  for (const HostNetwork& net : blob.networks) {
    SCOPED_TRACE(imbrt::to_string(net.role));
    NetworkShape shape;
    for (const auto& l : net.layers) shape.layers.push_back({l.in, l.out, l.activation});
    shape.residual = net.residual;
    const std::string onnx = imb::network_to_onnx(net);
    const std::vector<std::uint8_t> bytes(onnx.begin(), onnx.end());
    expect_same_network(imb::onnx_to_network(bytes, "exported.onnx", net.role, shape), net);
  }
}

TEST(Sha256, KnownAnswers) {
  auto hex = [](const std::string& s) {
    return imb::sha256_hex(std::vector<std::uint8_t>(s.begin(), s.end()));
  };
  EXPECT_EQ(hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

}  // namespace
