#pragma once
// One blob network <-> one ONNX model (docs/onnx.md). Models are read and
// written with Debian's ONNX protobuf classes (libonnx-dev's onnx-ml.pb.h,
// libonnx_proto), never by hand.
//
// Accepted: a chain from the one graph input to the one graph output of
//   [Sub|Add by a constant] [Mul by a constant]        -> the input normalisation
//   (Gemm | MatMul [+ Add]) [Relu|Tanh], one or more   -> the layers
//   [Mul by a constant] [Add|Sub by a constant]        -> the output scale/offset
// with Identity and Flatten(axis 1) anywhere; constants are initializers or
// Constant nodes, float (or double, rounded to float). Anything else is
// refused naming the node (its name, index and op type) and why.
#include <cstdint>
#include <span>
#include <string>

#include "tools/blob/host_blob.hpp"
#include "tools/blob/plant_shapes.hpp"

namespace imb {

// The network of role `role` in the ONNX model `bytes` (the file `file`),
// which must have the shape `want` (layer sizes and activations; residual is
// the plant's: a residual VE's model predicts the change of state). Throws
// std::runtime_error "FILE: …".
HostNetwork onnx_to_network(std::span<const std::uint8_t> bytes, const std::string& file, Role role,
                            const NetworkShape& want);

// The serialised ONNX model of `net`: input "input" [N, in], output "output"
// [N, out], every float bit for bit, so onnx_to_network gives `net` back.
std::string network_to_onnx(const HostNetwork& net);

}  // namespace imb
