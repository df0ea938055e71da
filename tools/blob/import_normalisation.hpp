#pragma once
// `imb blob import --normalisation N.toml`: the normalisation of imported
// networks when it lives outside the model (a PyTorch user's obs mean and
// std, the actuator's range), docs/onnx.md "Normalisation from a TOML":
//
//   [actor]                      # a table per network role: actor, ve, fallback
//   input_offset = [0, 0, 0, 0]  # subtracted from each input (e.g. the mean)
//   input_scale  = [1, 1, 5, 1]  # then multiplied (e.g. 1 / std)
//   output_scale = [1]           # the network's output times this
//   output_offset = [0]          # plus this: the physical output
//
// Every key is optional; an array has one finite, non-zero (scales) or
// finite (offsets) number per channel of the network. A network whose model
// already carries that step is refused (one source for each fact), as is an
// unknown role or key, naming the file, the line and the key.
#include <string>
#include <vector>

#include "tools/blob/host_blob.hpp"

namespace imb {

// Applies `path`'s tables to the networks they name; throws
// std::runtime_error "PATH line N: KEY: what" (cli::FileError when the
// input policy refuses the file).
void apply_normalisation_toml(const std::string& path, std::vector<HostNetwork>& networks);

}  // namespace imb
