#pragma once
// The compiled network shapes the cart-pole product ships
// (docs/architecture.md, "core/ contracts"). S is float or Fixed16.
#include "core/nn/dense.hpp"
#include "core/nn/mlp.hpp"

namespace imbrt {

// 4 (x, x_dot, theta, theta_dot) -> 64 ReLU -> 64 ReLU -> 1 tanh: action in
// [-1, 1]; force = action_scale · action.
template <class S>
using CartpoleActor = MlpT<S, DenseT<S, 4, 64, Activation::relu>, DenseT<S, 64, 64, Activation::relu>,
                           DenseT<S, 64, 1, Activation::tanh>>;

// 5 (x, x_dot, theta, theta_dot, a) -> 64 ReLU -> 64 ReLU -> 4 identity,
// residual: predicts s' = s + delta.
template <class S>
using CartpoleVe = ResidualMlpT<S, DenseT<S, 5, 64, Activation::relu>, DenseT<S, 64, 64, Activation::relu>,
                                DenseT<S, 64, 4, Activation::identity>>;

// 4 -> 1 identity: linear state feedback (LQR gains), output in action units.
template <class S>
using CartpoleFallback = MlpT<S, DenseT<S, 4, 1, Activation::identity>>;

}  // namespace imbrt
