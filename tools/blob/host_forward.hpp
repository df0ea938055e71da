#pragma once
// Reference float forward pass over a HostNetwork (float weights), exposing
// every layer's pre-activation values. The quantizer uses it to observe
// activation ranges on calibration inputs; inference for users goes through
// core, not through this.
#include <span>
#include <vector>

#include "tools/blob/host_blob.hpp"

namespace imb {

struct ForwardTrace {
  std::vector<float> normalised_input;
  std::vector<std::vector<float>> pre_activation;  // per layer, before the activation
  std::vector<float> physical_output;
};

ForwardTrace host_forward(const HostNetwork& net, std::span<const float> physical_in);

float apply_activation(Activation act, float v);

}  // namespace imb
