// imb blob export-onnx BLOB OUT [--network actor|ve|fallback]: one network of
// a blob as an ONNX model, to inspect or evaluate with standard tools.
// A fixed16 blob's network is written as its dequantised float weights.
// `imb blob import` of the model gives the float network back bit for bit.
#include <cstdio>
#include <stdexcept>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/onnx_network.hpp"
#include "tools/common/atomic_file.hpp"

namespace imb {

int run_export_onnx(const ExportOnnxOptions& opt) {
  const Role role = network_role(opt.network, "--network");
  const HostBlob blob = decode_named_blob(read_file(opt.blob), opt.blob);
  const HostNetwork* net = blob.find(role);
  if (net == nullptr) throw std::runtime_error(opt.blob + ": has no " + std::string(imbrt::to_string(role)) + " network");
  write_file_atomically(opt.out, network_to_onnx(*net));
  std::printf("wrote %s: the %s network of %s (%s, %d -> %d%s)\n", opt.out.c_str(), imbrt::to_string(role),
              opt.blob.c_str(), blob.number_type == NumberType::fixed16 ? "fixed16 dequantised to float" : "float32",
              net->input_dim(), net->output_dim(), net->residual ? ", residual: outputs the change of state" : "");
  return 0;
}

}  // namespace imb
