#pragma once
// imb ve log BLOB OUT.csv: a transition log of the simulated plant, as a
// data logger on the real system would record it while a blob's controller
// explores (docs/onnx.md, "A VE from a log"): the blob's actor (or its
// fallback) plus Gaussian action noise, every logged state with sensor noise,
// a share of the samples dropped (gaps), and a restart when the plant fails or
// after --episode-steps. The rows are what `imb ve fit` reads. Log the actor
// you will deploy: a VE only knows the (state, action) pairs it was shown.
#include <cstdint>
#include <string>

namespace imb::train {

struct VeLogOptions {
  std::string blob, out;
  std::string policy = "actor";  // actor | fallback: the blob's network that acts
  std::string plant;             // the plant the blob must be for ("": the blob's plant_id)
  int rows = 20000;
  double action_noise = 0.2;   // σ of the noise added to the action (then clipped to [-1, 1])
  // Time constant of the action noise in steps (Ornstein-Uhlenbeck, as DDPG
  // explores): slow pushes make the plant wander over its states (the cart
  // along its track) where white noise only jitters it; 0 = white noise.
  double noise_steps = 25;
  double sensor_noise = 1e-4;  // σ of the Gaussian on every logged state channel, physical units
  double drop_share = 0.02;    // samples that never reach the log
  int episode_steps = 400;     // an operator's restart after this many steps
  std::uint64_t seed = 1;
};

int run_ve_log(const VeLogOptions& opt);

}  // namespace imb::train
