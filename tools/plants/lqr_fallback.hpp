#pragma once
// A registered plant's LQR fallback a = w · s on its observation: the gains of
// the diagonal weights q, r on the plant task's linearisation (sim/lqr.hpp),
// mapped to the observation by its task. The one computation, for the trainer's
// export (tools/train/train_plant.cpp) and the importer's default fallback
// (tools/blob/plant_check.cpp). Throws std::invalid_argument naming the keys
// export.lqr_q / export.lqr_r when there is no stabilising LQR.
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/lqr.hpp"

namespace imb::plants {

template <class P>
std::vector<double> lqr_fallback_weights(const typename P::Sim::Params& params, const std::vector<double>& q_diag,
                                         double r) {
  using Task = typename P::Task;
  constexpr int n = Task::kLqrDim;
  const auto refused = [](const std::string& why) {
    return std::invalid_argument("export.lqr_q and export.lqr_r: " + why + "; choose other weights");
  };
  if (q_diag.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("export.lqr_q needs " + std::to_string(n) + " entries for plant '" + P::kId +
                                "' (its LQR coordinates, sim/" + P::kId + ".hpp), not " +
                                std::to_string(q_diag.size()));
  for (double q : q_diag)
    if (!(q >= 0)) throw std::invalid_argument("export.lqr_q entries must be >= 0 (a positive semidefinite diagonal)");
  if (!(r > 0)) throw std::invalid_argument("export.lqr_r must be > 0");
  const plant::LinearModelN<n> model =
      plant::linearise<n>([&](const std::array<double, n>& x, double a) { return Task::lqr_step(params, x, a); });
  std::array<double, n> q{};
  for (int i = 0; i < n; ++i) q[static_cast<std::size_t>(i)] = q_diag[static_cast<std::size_t>(i)];
  std::array<double, n> k{};
  try {
    k = plant::lqr_gains<n>(model, q, r);
  } catch (const std::runtime_error& e) {
    throw refused(std::string("no LQR for these weights (") + e.what() + ")");
  }
  if (!plant::lqr_stabilises<n>(model, k)) throw refused("their LQR does not stabilise the plant at its operating point");
  const auto w = Task::fallback_weights(k);
  return std::vector<double>(w.begin(), w.end());
}

// With the task's default weights and parameters.
template <class P>
std::vector<double> default_lqr_fallback_weights() {
  using Task = typename P::Task;
  return lqr_fallback_weights<P>(Task::make_params(typename P::Sim::Params{}.max_steps, 0.0),
                                 std::vector<double>(Task::kDefaultLqrQ.begin(), Task::kDefaultLqrQ.end()),
                                 Task::kDefaultLqrR);
}

}  // namespace imb::plants
