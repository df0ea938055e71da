#pragma once
// Exploration noise added to the actor's action during training episodes.
// Gaussian: independent N(0, sigma^2) per step. Ornstein-Uhlenbeck:
//   x <- x + theta (mu - x) dt + sigma sqrt(dt) N(0,1), reset at episode start
// (temporally correlated, Lillicrap et al.). Both draw from the caller's rng.
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "sim/det_math.hpp"
#include "tools/common/quoted_text.hpp"

namespace imb::train {

enum class NoiseKind { none, gaussian, ou };

inline NoiseKind parse_noise_kind(const std::string& s) {
  if (s == "none") return NoiseKind::none;
  if (s == "gaussian") return NoiseKind::gaussian;
  if (s == "ou") return NoiseKind::ou;
  throw std::invalid_argument("noise.kind must be none, gaussian or ou, got " + quoted_text(s));
}

struct NoiseParams {
  NoiseKind kind = NoiseKind::gaussian;
  double sigma = 0.1;
  double ou_theta = 0.15;
  double ou_dt = 1.0;
};

class ExplorationNoise {
 public:
  explicit ExplorationNoise(NoiseParams p) : p_(p) {}
  void reset() { x_ = 0.0; }
  double sample(std::mt19937_64& rng) {
    switch (p_.kind) {
      case NoiseKind::none: return 0.0;
      case NoiseKind::gaussian: return p_.sigma * normal_(rng);
      case NoiseKind::ou:
        x_ += p_.ou_theta * (0.0 - x_) * p_.ou_dt + p_.sigma * std::sqrt(p_.ou_dt) * normal_(rng);
        return x_;
    }
    return 0.0;
  }

 private:
  NoiseParams p_;
  double x_ = 0.0;
  det::StandardNormal normal_;
};

}  // namespace imb::train
