#include "tools/blob/quantize_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imb {

std::vector<OutputError> measure_quantization_error(std::span<const std::uint8_t> float_blob,
                                                    std::span<const std::uint8_t> fixed_blob,
                                                    Role role, bool residual, const InputRows& rows) {
  const InputRows ref = run_core_network(float_blob, role, rows);
  const InputRows got = run_core_network(fixed_blob, role, rows);
  if (ref.empty()) return {};
  const std::size_t outs = ref.front().size();
  std::vector<OutputError> err(outs);
  std::vector<double> lo(outs, std::numeric_limits<double>::infinity()), hi(outs, -lo[0]);
  for (std::size_t r = 0; r < ref.size(); ++r)
    for (std::size_t j = 0; j < outs; ++j) {
      const double e = std::fabs(static_cast<double>(got[r][j]) - ref[r][j]);
      err[j].worst_abs = std::max(err[j].worst_abs, e);
      err[j].mean_abs += e;
      const double own = ref[r][j] - (residual ? rows[r][j] : 0.0f);
      lo[j] = std::min(lo[j], own);
      hi[j] = std::max(hi[j], own);
    }
  for (std::size_t j = 0; j < outs; ++j) {
    err[j].mean_abs /= static_cast<double>(ref.size());
    err[j].range = hi[j] - lo[j];
  }
  return err;
}

}  // namespace imb
