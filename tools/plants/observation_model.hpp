#pragma once
// A registered plant's linearisation in the runtime's observation
// coordinates, the VE's: s' = A s + B a + c (a the action in [-1, 1]). The
// predictor the LQR fallback already assumes (tools/plants/lqr_fallback.hpp),
// written where a VE works, so the two can be compared and one can replace the
// other (`imb ve linearise`, docs/failsafe.md "The linearised plant as the VE").
//
// From the task's own facts, for any plant:
//   x' = Ax x + Bx a    sim/lqr.hpp's Jacobian of Task::lqr_step at the
//                       operating point (LQR coordinates, deviation from it)
//   x  = H (s − s0)     the map the fallback uses (Task::fallback_weights is
//                       a = −K x written on s, so H's row i = −fallback_weights(e_i))
//   s  = s0 + G x + R (s − s0)   G = H⁺ (pseudo-inverse), s0 the profile's
//                       kEquilibrium, R = I − G H the part of s the fallback does
//                       not weigh (e.g. the cosine of an angle): predicted
//                       unchanged (its derivative at s0 is 0, so holding it is as
//                       first-order exact as holding s0, and closer off s0)
// so A = G Ax H + R, B = G Bx, c = s0 − A s0. A plant without a linear fallback
// (kHasLinearFallback false) is refused: it has no linearisation to offer.
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/lqr.hpp"

namespace imb::plants {

// Row-major, physical units: a is dim × dim, b and c dim.
struct ObservationModel {
  int dim = 0;
  std::vector<double> a, b, c;
  std::vector<double> operating_point;  // s0
  double at(int i, int j) const { return a[static_cast<std::size_t>(i * dim + j)]; }
  // A s + B u + c.
  std::vector<double> next(const std::vector<double>& s, double u) const {
    std::vector<double> out(static_cast<std::size_t>(dim));
    for (int i = 0; i < dim; ++i) {
      double v = b[static_cast<std::size_t>(i)] * u + c[static_cast<std::size_t>(i)];
      for (int j = 0; j < dim; ++j) v += at(i, j) * s[static_cast<std::size_t>(j)];
      out[static_cast<std::size_t>(i)] = v;
    }
    return out;
  }
};

// The refusal of a plant with nothing to linearise: a file or an option
// named it, so the caller reports it as refused input (exit 1).
struct NoLinearModel : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// P: a registered plant (tools/plants/plant_entry.hpp); params: its simulation.
template <class P>
ObservationModel observation_model(const typename P::Sim::Params& params) {
  if constexpr (!P::Profile::kHasLinearFallback) {
    throw NoLinearModel(std::string("plant '") + P::kId +
                        "' has no linear fallback (kHasLinearFallback is false in its profile): no linearisation "
                        "to write as a VE");
  } else {
    using Task = typename P::Task;
    constexpr int n = Task::kLqrDim;
    constexpr int dim = P::kDim;
    const plant::LinearModelN<n> lin =
        plant::linearise<n>([&](const std::array<double, n>& x, double u) { return Task::lqr_step(params, x, u); });
    Eigen::Matrix<double, n, dim> h;
    for (int i = 0; i < n; ++i) {
      std::array<double, n> unit{};
      unit[static_cast<std::size_t>(i)] = 1.0;
      const auto w = Task::fallback_weights(unit);
      for (int j = 0; j < dim; ++j) h(i, j) = -w[static_cast<std::size_t>(j)];
    }
    const Eigen::Matrix<double, dim, n> g = h.completeOrthogonalDecomposition().pseudoInverse();
    if (!(h * g).isIdentity(1e-9))
      throw NoLinearModel(std::string("plant '") + P::kId +
                          "': its fallback's map from observation to LQR coordinates has no inverse");
    Eigen::Matrix<double, dim, 1> s0;
    for (int j = 0; j < dim; ++j) s0[j] = static_cast<double>(P::Profile::kEquilibrium[static_cast<std::size_t>(j)]);
    if ((h * s0).cwiseAbs().maxCoeff() > 1e-9)
      throw NoLinearModel(std::string("plant '") + P::kId +
                          "': its equilibrium (kEquilibrium) is not the LQR's operating point");
    // Entries of G H within round-off of 0 or 1 are exact: an identity map stays one.
    const Eigen::Matrix<double, dim, dim> gh = (g * h).unaryExpr([](double v) {
      return std::fabs(v) < 1e-12 ? 0.0 : std::fabs(v - 1.0) < 1e-12 ? 1.0 : v;
    });
    const Eigen::Matrix<double, dim, dim> a = g * lin.a * h + (Eigen::Matrix<double, dim, dim>::Identity() - gh);
    const Eigen::Matrix<double, dim, 1> b = g * lin.b;
    const Eigen::Matrix<double, dim, 1> c = s0 - a * s0;
    ObservationModel m;
    m.dim = dim;
    for (int i = 0; i < dim; ++i) {
      for (int j = 0; j < dim; ++j) m.a.push_back(a(i, j));
      m.b.push_back(b[i]);
      m.c.push_back(c[i]);
      m.operating_point.push_back(s0[i]);
    }
    for (double v : m.a)
      if (!std::isfinite(v)) throw NoLinearModel(std::string("plant '") + P::kId + "': a non-finite linearisation");
    return m;
  }
}

// With the simulation's default parameters (the campaign's and the fallback's).
template <class P>
ObservationModel default_observation_model() {
  return observation_model<P>(P::Task::make_params(typename P::Sim::Params{}.max_steps, 0.0));
}

}  // namespace imb::plants
