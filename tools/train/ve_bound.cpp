#include "tools/train/ve_bound.hpp"

#include <cmath>
#include <stdexcept>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/train/ve_ensemble.hpp"

namespace imb::train {

std::vector<float> measure_ve_bound(const std::vector<std::uint8_t>& blob, const ReplayBuffer& heldout,
                                    double quantile) {
  HostBlob host;
  if (decode_blob(blob, host) != imbrt::Status::ok || host.find(Role::ve) == nullptr || heldout.size() == 0)
    return {};
  InputRows rows(heldout.size());
  for (std::size_t i = 0; i < heldout.size(); ++i) {
    rows[i].assign(heldout.obs(i), heldout.obs(i) + heldout.dim());
    rows[i].push_back(heldout.action(i));  // the runtime's VE input: the applied action in [-1, 1]
  }
  const InputRows predicted = run_core_network(blob, Role::ve, rows);
  std::vector<float> bound(static_cast<std::size_t>(heldout.dim()));
  std::vector<double> error(heldout.size());
  for (int k = 0; k < heldout.dim(); ++k) {
    for (std::size_t i = 0; i < heldout.size(); ++i) {
      error[i] = std::fabs(static_cast<double>(predicted[i][k]) - heldout.next_obs(i)[k]);
      if (!std::isfinite(error[i])) throw std::runtime_error("the exported VE predicts a non-finite state");
    }
    // Rounded up to the next float so the stored bound is never below the measured quantile.
    const double q = quantile_at_least(error, quantile);
    float f = static_cast<float>(q);
    if (static_cast<double>(f) < q) f = std::nextafter(f, INFINITY);
    bound[static_cast<std::size_t>(k)] = f;
  }
  return bound;
}

}  // namespace imb::train
