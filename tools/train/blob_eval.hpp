#pragma once
// The end-of-run test of an exported blob and `imb eval`: the blob's actor on
// its plant's simulation (any registered plant: tools/plants/), noise-free,
// through core's loader and the profile's compiled model.
#include <cstdint>
#include <string>
#include <vector>

namespace imb {

struct EvalOptions {
  std::string plant;        // a registered plant_id; empty: the default plant
  int episodes = 10;
  std::uint64_t seed = 0;   // seeds the plant's reset distribution
  bool fixed = false;       // require a fixed-point blob and run the profile's Actor<Fixed16>
  double friction = 0;      // friction of the plant (only a plant that has it)
  bool record_trace = false;
};
// One control step: the observation before it (the profile's channels) and
// the actuator command the plant applied, in the profile's unit.
struct TraceRow {
  int episode = 0;  // 1-based
  int step = 0;     // 0-based within the episode
  std::vector<double> state;
  double actuator = 0;
};
struct EvalResult {
  std::string plant;                     // the plant_id run
  std::vector<std::string> channels;     // trace columns: the profile's state names
  std::string actuator_column;           // e.g. force_n
  std::vector<int> lengths;              // steps run, per episode
  std::vector<double> returns;           // the plant's reward summed, per episode
  std::vector<char> survived;            // the plant's survival rule (sim/<plant>.hpp), per episode
  std::vector<TraceRow> trace;
  bool fixed_point = false;
  float action_scale = 0;
  // Control quality over every step of every episode: the plant's angle
  // (its task's angle(), e.g. wrapped to [-pi, pi]) and position (if it has one).
  double worst_abs_theta = 0;  // rad
  double rms_theta = 0;        // rad
  double worst_abs_x = 0;      // m; 0 without a position
  bool has_position = false;
  int max_steps = 0;           // the plant's episode limit
  int balanced() const;        // episodes that survived
  double mean_return() const;
};
// Runs the blob's actor without exploration noise. Throws std::runtime_error
// whose message starts with the Status name when the blob is refused,
// plants::UnknownPlant (std::invalid_argument) for an unknown plant and
// cli::UsageError for options the plant does not take.
EvalResult evaluate_blob(const std::vector<std::uint8_t>& blob, const EvalOptions& options);
// The options alone (evaluate_blob checks them first too): cli::UsageError
// for --episodes < 1 or a friction the plant does not have; UnknownPlant.
void check_eval_options(const EvalOptions& options);

}  // namespace imb
