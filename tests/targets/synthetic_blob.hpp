#pragma once
// A blob built by hand, with the product's shapes, for tests that need a
// complete actor + VE + fallback before (or besides) a trained one:
//   actor    = tanh(−K s) with K the plant's LQR gains, written as a ReLU MLP
//              (relu(u) − relu(−u) = u carries a linear value through ReLUs)
//   VE       = the plant linearised at upright, s' = s + (A − I) s + B a
//   fallback = −K s
// It is "ideal" near upright and wrong far from it, like a learned model.
#include <cmath>
#include <vector>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/host_blob.hpp"
#include "sim/lqr.hpp"

namespace imbrt::test {

inline imb::HostLayer dense(int in, int out, imbrt::Activation act) {
  imb::HostLayer l;
  l.in = in;
  l.out = out;
  l.activation = act;
  l.weight.assign(static_cast<std::size_t>(in) * out, 0.0f);
  l.bias.assign(out, 0.0f);
  return l;
}

inline void unit_normalisation(imb::HostNetwork& n, int in, int out) {
  n.input_offset.assign(in, 0.0f);
  n.input_scale.assign(in, 1.0f);
  n.output_scale.assign(out, 1.0f);
  n.output_offset.assign(out, 0.0f);
}

inline imb::HostBlob synthetic_cartpole_blob(int bridge_horizon_steps = 50) {
  const imb::plant::CartPoleParams p;
  const auto k = imb::plant::lqr_gains(p);
  const imb::plant::LinearModel m = imb::plant::linearise_upright(p);
  using A = imbrt::Activation;

  imb::HostBlob blob;
  blob.plant_id = "cartpole";
  blob.control_period_us = 20000;
  blob.bridge_horizon_steps = static_cast<std::uint16_t>(bridge_horizon_steps);
  blob.provenance = "synthetic: LQR actor as ReLU MLP, linearised VE (tests/targets/synthetic_blob.hpp)";

  imb::HostNetwork actor;
  actor.role = imbrt::Role::actor;
  unit_normalisation(actor, 4, 1);
  auto a1 = dense(4, 64, A::relu), a2 = dense(64, 64, A::relu), a3 = dense(64, 1, A::tanh);
  for (int i = 0; i < 4; ++i) {
    a1.weight[0 * 4 + i] = static_cast<float>(-k[i]);
    a1.weight[1 * 4 + i] = static_cast<float>(k[i]);
  }
  a2.weight[0 * 64 + 0] = 1;
  a2.weight[0 * 64 + 1] = -1;
  a2.weight[1 * 64 + 0] = -1;
  a2.weight[1 * 64 + 1] = 1;
  a3.weight[0] = 1;
  a3.weight[1] = -1;
  actor.layers = {a1, a2, a3};

  imb::HostNetwork ve;
  ve.role = imbrt::Role::ve;
  ve.residual = true;
  unit_normalisation(ve, 5, 4);
  auto v1 = dense(5, 64, A::relu), v2 = dense(64, 64, A::relu), v3 = dense(64, 4, A::identity);
  for (int i = 0; i < 5; ++i) {
    v1.weight[(2 * i) * 5 + i] = 1;
    v1.weight[(2 * i + 1) * 5 + i] = -1;
  }
  for (int j = 0; j < 10; ++j) v2.weight[j * 64 + j] = 1;
  for (int r = 0; r < 4; ++r) {
    for (int i = 0; i < 5; ++i) {
      const double coeff = i < 4 ? m.a(r, i) - (r == i ? 1.0 : 0.0) : m.b[r];
      v3.weight[r * 64 + 2 * i] = static_cast<float>(coeff);
      v3.weight[r * 64 + 2 * i + 1] = static_cast<float>(-coeff);
    }
  }
  ve.layers = {v1, v2, v3};

  imb::HostNetwork fallback;
  fallback.role = imbrt::Role::fallback;
  unit_normalisation(fallback, 4, 1);
  auto f1 = dense(4, 1, A::identity);
  for (int i = 0; i < 4; ++i) f1.weight[i] = static_cast<float>(-k[i]);
  fallback.layers = {f1};

  blob.networks = {actor, ve, fallback};
  return blob;
}

}  // namespace imbrt::test
