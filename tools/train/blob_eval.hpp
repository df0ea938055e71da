#pragma once
// The end-of-run test of an exported blob and `imb eval`: the blob's actor on
// the cart-pole plant, noise-free, through core's loader and compiled model.
#include <cstdint>
#include <vector>

namespace imb {

struct EvalOptions {
  int episodes = 10;
  std::uint64_t seed = 0;   // seeds the plant's reset distribution
  bool fixed = false;       // require a fixed-point blob and run CartpoleActor<Fixed16>
  double friction = 0;      // cart friction b of the plant
  bool record_trace = false;
};
// One control step: the state before it and the force the plant applied.
struct TraceRow {
  int episode = 0;  // 1-based
  int step = 0;     // 0-based within the episode
  double x = 0, x_dot = 0, theta = 0, theta_dot = 0;
  double force_n = 0;
};
struct EvalResult {
  std::vector<int> lengths;  // steps survived, per episode
  std::vector<TraceRow> trace;
  bool fixed_point = false;
  float action_scale = 0;
  // Control quality over every step of every episode.
  double worst_abs_theta = 0;  // rad
  double rms_theta = 0;        // rad
  double worst_abs_x = 0;      // m
  int max_steps = 0;           // the plant's episode limit
  int balanced() const;        // episodes that reached max_steps
};
// Runs the blob's actor without exploration noise. Throws std::runtime_error
// whose message starts with the Status name when the blob is refused.
EvalResult evaluate_blob(const std::vector<std::uint8_t>& blob, const EvalOptions& options);

}  // namespace imb
