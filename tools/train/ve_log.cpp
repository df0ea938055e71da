// run_ve_log: the plant simulated under a blob's controller plus exploration
// noise, written as the transition log `imb ve fit` reads.
#include "tools/train/ve_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/host_forward.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_plant.hpp"

namespace imb::train {

TransitionLog simulate_transition_log(const HostBlob& blob, const VeLogOptions& opt) {
  const HostNetwork* policy = blob.find(opt.policy == "actor" ? Role::actor : Role::fallback);
  if (policy == nullptr) throw std::runtime_error("no " + opt.policy + " network");
  const std::unique_ptr<TrainPlant> plant = make_train_plant(TrainConfig(blob.plant_id));
  const int dim = plant->dim();

  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> action_noise(0.0, opt.action_noise), sensor(0.0, opt.sensor_noise);
  std::uniform_real_distribution<double> drop(0.0, 1.0);
  const auto measure = [&](const Obs& s) {
    std::vector<double> seen(static_cast<std::size_t>(dim));
    for (int k = 0; k < dim; ++k) seen[static_cast<std::size_t>(k)] = s[static_cast<std::size_t>(k)] + sensor(rng);
    return seen;
  };

  TransitionLog log;
  Obs state = plant->reset(rng);
  std::vector<double> seen = measure(state);
  int since_reset = 0;
  bool continues = false;  // the next logged row follows the last one
  double explore = 0;      // the action noise's state (its last value)
  std::vector<float> in(static_cast<std::size_t>(dim));
  while (static_cast<int>(log.rows.size()) < opt.rows) {
    // The controller acts on what it measured, as on the real system.
    for (int k = 0; k < dim; ++k) in[static_cast<std::size_t>(k)] = static_cast<float>(seen[static_cast<std::size_t>(k)]);
    explore = opt.noise_steps > 0 ? explore * (1.0 - 1.0 / opt.noise_steps) +
                                        std::sqrt(2.0 / opt.noise_steps) * action_noise(rng)
                                  : action_noise(rng);
    const double a = std::clamp(static_cast<double>(host_forward(*policy, in).physical_output[0]) + explore, -1.0, 1.0);
    Obs next{};
    const plant::StepResult r = plant->step(a, next);
    std::vector<double> seen_next = measure(next);
    if (drop(rng) >= opt.drop_share) {
      log.rows.push_back({seen, seen_next, a, continues});
      continues = true;
    } else {
      ++log.dropped;
      continues = false;
    }
    seen = std::move(seen_next);
    if (r.terminated || r.truncated || ++since_reset >= opt.episode_steps) {  // an operator's restart
      state = plant->reset(rng);
      seen = measure(state);
      since_reset = 0;
      continues = false;
      ++log.restarts;
    }
  }
  return log;
}

int run_ve_log(const VeLogOptions& opt) {
  if (opt.policy != "actor" && opt.policy != "fallback")
    throw cli::UsageError("--policy must be actor or fallback, not '" + opt.policy + "'");
  check_requested_plant(opt.plant);
  const HostBlob blob = decode_named_blob(read_file(opt.blob), opt.blob);
  blob_plant(blob, opt.blob, opt.plant);
  const PlantShapes shapes = plant_shapes_named(blob.plant_id);
  TransitionLog log;
  try {
    log = simulate_transition_log(blob, opt);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(opt.blob + ": " + e.what());
  }

  std::string csv;
  for (const std::string& n : shapes.state_names) csv += n + ",";
  csv += "action";
  for (const std::string& n : shapes.state_names) csv += ",next_" + n;
  csv += "\n";
  char cell[32];
  for (const LoggedTransition& t : log.rows) {
    std::string row;
    for (double v : t.s) row += (std::snprintf(cell, sizeof cell, "%.9g,", v), cell);
    row += (std::snprintf(cell, sizeof cell, "%.9g", t.action), cell);
    for (double v : t.next) row += (std::snprintf(cell, sizeof cell, ",%.9g", v), cell);
    csv += row + "\n";
  }
  write_file_atomically(opt.out, csv);
  std::printf("wrote %s: %zu transitions of %s's %s (action noise σ %g over %g steps, sensor noise σ %g), %d samples dropped, %d "
              "restarts\n",
              opt.out.c_str(), log.rows.size(), opt.blob.c_str(), opt.policy.c_str(), opt.action_noise, opt.noise_steps,
              opt.sensor_noise, log.dropped, log.restarts);
  return 0;
}

}  // namespace imb::train
