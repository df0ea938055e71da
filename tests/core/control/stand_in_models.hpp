#pragma once
// Small stand-ins with the networks' interface (kIn, kOut, forward in physical
// units), so the control step can be tested without a trained blob:
// a "perfect" VE that is the plant's own Euler step in float, and a linear
// state-feedback policy (LQR gains) for actor and fallback.
#include <array>
#include <cmath>

#include "core/plants/cartpole/profile.hpp"
#include "sim/cartpole.hpp"
#include "sim/lqr.hpp"

namespace imbrt::test {

struct EulerVe {
  static constexpr int kIn = 5;
  static constexpr int kOut = 4;
  imb::plant::CartPoleParams params{};
  void forward(const std::array<float, 5>& in, std::array<float, 4>& out) const {
    const imb::plant::CartPoleState s{in[0], in[1], in[2], in[3]};
    const auto n = imb::plant::cartpole_dynamics(params, s, params.force_mag * in[4]);
    out = imbrt::cartpole::to_state(n);
  }
};

struct LinearPolicy {
  static constexpr int kIn = 4;
  static constexpr int kOut = 1;
  std::array<float, 4> k{};
  float bias = 0;
  void forward(const std::array<float, 4>& s, std::array<float, 1>& a) const {
    a[0] = bias - (k[0] * s[0] + k[1] * s[1] + k[2] * s[2] + k[3] * s[3]);
  }
  static LinearPolicy lqr() {
    const auto g = imb::plant::lqr_gains(imb::plant::CartPoleParams{});
    LinearPolicy p;
    for (int i = 0; i < 4; ++i) p.k[i] = static_cast<float>(g[i]);
    return p;
  }
};

}  // namespace imbrt::test
