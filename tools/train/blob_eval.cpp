// The noise-free plant test of a blob's actor (`imb eval` and the end of
// every `imb train` run), for any plant of the trainer's table: the test
// itself is trainer_plant_of.hpp's, through core's reader, loader and
// compiled model (the firmware's code path).
#include <algorithm>
#include <numeric>

#include "tools/common/cli_error.hpp"
#include "tools/plants/plant_dispatch.hpp"
#include "tools/train/blob_eval.hpp"
#include "tools/train/trainer_plants.hpp"

namespace imb {

int EvalResult::balanced() const { return static_cast<int>(std::count(survived.begin(), survived.end(), 1)); }

double EvalResult::mean_return() const {
  if (returns.empty()) return 0.0;
  return std::accumulate(returns.begin(), returns.end(), 0.0) / static_cast<double>(returns.size());
}

void check_eval_options(const EvalOptions& o) {
  if (o.episodes < 1) throw cli::UsageError("--episodes must be >= 1");
  const train::TrainerPlant& p = train::trainer_plant(o.plant.empty() ? plants::default_plant_id() : o.plant);
  if (!p.has_friction && o.friction != 0)
    throw cli::UsageError("--friction: plant '" + p.id + "' has no friction parameter");
}

EvalResult evaluate_blob(const std::vector<std::uint8_t>& blob, const EvalOptions& o) {
  check_eval_options(o);
  return train::trainer_plant(o.plant.empty() ? plants::default_plant_id() : o.plant).evaluate(blob, o);
}

}  // namespace imb
