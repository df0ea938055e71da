#pragma once
// Measures what quantisation costs: the same inputs through core's float model
// (float blob) and core's Fixed16 model (fixed blob), compared per output.
#include <cstdint>
#include <span>
#include <vector>

#include "tools/blob/core_inference.hpp"
#include "tools/blob/host_blob.hpp"

namespace imb {

struct OutputError {
  double worst_abs = 0.0;  // physical units
  double mean_abs = 0.0;   // physical units
  // Observed range (max - min) of the float network's own contribution over
  // the inputs (for residual networks the predicted change, output - input).
  double range = 0.0;
  double worst_pct_of_range() const { return range > 0.0 ? 100.0 * worst_abs / range : 0.0; }
};

std::vector<OutputError> measure_quantization_error(std::span<const std::uint8_t> float_blob,
                                                    std::span<const std::uint8_t> fixed_blob,
                                                    Role role, bool residual, const InputRows& rows);

}  // namespace imb
