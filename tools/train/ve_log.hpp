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
#include <vector>

#include "tools/blob/host_blob.hpp"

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

// One logged transition, physical units, as measured (sensor noise on).
struct LoggedTransition {
  std::vector<double> s, next;
  double action = 0;
  bool continues = false;  // s is the previous logged row's next (no gap, no restart between)
};
struct TransitionLog {
  std::vector<LoggedTransition> rows;
  int dropped = 0, restarts = 0;
};

// The simulation behind `imb ve log`: opt.rows logged transitions of the
// blob's plant under its opt.policy network with opt's exploration, sensor
// noise, gaps and restarts (opt.blob, opt.out, opt.plant unused: the caller
// has checked the blob). Throws std::runtime_error when the blob has no such
// network. Same blob, options and seed: the same rows.
TransitionLog simulate_transition_log(const HostBlob& blob, const VeLogOptions& opt);

int run_ve_log(const VeLogOptions& opt);

}  // namespace imb::train
