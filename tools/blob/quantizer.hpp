#pragma once
// Float → fixed16 quantisation of a HostBlob (docs/blob-tools.md, "quantize").
// Q-formats are per tensor and powers of two:
//  - network input: from max |normalised input| over the calibration inputs;
//  - layer weights: from max |w|, lowered until the load-time overflow rule
//    |bias_q| + Σ|w_q|·32767 < 2^31 holds for every row (docs/blob-format.md);
//  - layer outputs: from the largest pre-activation magnitude observed when the
//    float network runs over the calibration inputs (ReLU: positive side only),
//    because core saturates the int16 value in the output Q *before* the
//    activation. tanh layers are the exception: core feeds tanh a fixed Q12
//    pre-activation (core/nn/dense_fixed16.hpp), so their output Q only has to
//    hold tanh's output, max |tanh(pre)| <= 1.
// `headroom_bits` (default 1) lowers every calibrated format (network input and
// non-tanh layer outputs) by that many bits, so values up to 2^headroom times
// the largest calibration value still fit: calibration sets rarely contain the
// runtime's extremes, and saturation costs more than one bit of resolution.
#include <cstdint>
#include <vector>

#include "tools/blob/csv_input.hpp"
#include "tools/blob/host_blob.hpp"

namespace imb {

using InputRows = std::vector<std::vector<float>>;

// Calibration inputs for one network. With a CSV, each row's first
// input_dim values are used; columns the CSV lacks are drawn uniformly from the
// network's normalisation range. Without one, `samples` rows are drawn with
// physical_i = offset_i + u / scale_i, u uniform in [-1, 1]. Deterministic in seed.
InputRows calibration_inputs(const HostNetwork& net, const CsvTable* csv, int samples,
                             std::uint64_t seed);

// Largest frac_bits in 0..15 such that max_abs · 2^frac ≤ 32767 (15 for 0).
int frac_bits_for(float max_abs);

// Quantises a float32 blob; `calibration[i]` are the inputs of networks[i].
// Throws std::invalid_argument on a fixed16 input or a size mismatch.
// The result keeps dequantised floats in weight/bias for reporting.
HostBlob quantize_blob(const HostBlob& float_blob, const std::vector<InputRows>& calibration,
                       int headroom_bits = 1);

}  // namespace imb
