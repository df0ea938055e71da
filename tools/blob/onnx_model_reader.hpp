#pragma once
// The ONNX reader's internals (onnx_read.cpp: constants and graph checks;
// onnx_read_ops.cpp: the operator chain). Only those two files include it.
#include <bit>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "onnx/onnx_pb.h"  // ONNX_API, then onnx-ml.pb.h (ONNX_ML)
#include "tools/blob/onnx_network.hpp"
#include "tools/common/quoted_text.hpp"

namespace imb::onnx_detail {

static_assert(std::endian::native == std::endian::little, "raw_data is little-endian");

// A constant's values, flattened; dims as the model gives them.
struct Constant {
  std::vector<std::int64_t> dims;
  std::vector<float> values;
};

// More elements than any blob layer can have (core/blob/format.hpp's
// kMaxDim²) are refused before anything is allocated.
constexpr std::int64_t kMaxElements = std::int64_t{imbrt::kMaxDim} * imbrt::kMaxDim;

class ModelReader {
 public:
  ModelReader(const onnx::GraphProto& g, std::string file, const NetworkShape& want)
      : g_(g), file_(std::move(file)), want_(want) {}
  HostNetwork read(Role role);

 private:
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(file_ + ": " + why); }
  [[noreturn]] void refuse(int node, const std::string& why) const {
    const onnx::NodeProto& n = g_.node(node);
    fail("node " + quoted_text(n.name()) + " (#" + std::to_string(node) + ", " + escaped(n.op_type()) + "): " + why);
  }
  Constant tensor_values(const onnx::TensorProto& t, const std::string& what) const;
  void collect_constants();
  std::string graph_input() const;
  void check_value_shape(const onnx::ValueInfoProto& v, int want_last, const char* what) const;
  const Constant& constant_operand(int node, int index) const;
  std::vector<float> per_channel(int node, const Constant& c, int channels) const;
  void apply(int node, const std::string& data_in);
  void add_layer(int node, const Constant& w, bool transposed, float alpha, const Constant* bias, float beta);
  void affine(int node, const Constant& c, bool multiply, bool negate);
  int width() const { return layers_.empty() ? want_.input_dim() : layers_.back().out; }

  const onnx::GraphProto& g_;
  std::string file_;
  const NetworkShape& want_;
  std::map<std::string, Constant> constants_;
  std::vector<HostLayer> layers_;
  std::vector<bool> activated_;
  bool bias_pending_ = false;  // the last layer is a MatMul whose Add may follow
  std::optional<std::vector<float>> in_offset_, in_scale_, out_scale_, out_offset_;
};

}  // namespace imb::onnx_detail
