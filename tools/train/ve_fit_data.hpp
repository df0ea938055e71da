#pragma once
// The data side of `imb ve fit` (ve_fit.hpp): the log read into transitions,
// its three splits, the normalisation measured on the training rows, and the
// k-step rollout error any predictor makes on a split.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tools/blob/plant_shapes.hpp"
#include "tools/train/ve_fit.hpp"
#include "tools/train/virtual_env.hpp"

namespace imb::train {

using LoggedState = std::vector<float>;

// Which rows a step serves: fitting, choosing when to stop and which member
// (validation), or the bound and the reported errors (calibration). A block
// of rows always shares one split, so k-step windows fit inside it.
enum class Split { train, validation, calibration };

struct LoggedStep {
  LoggedState s, next;
  float action = 0;
  bool continues = false;  // s is the previous row's next state
  Split split = Split::train;
};

// The log's rows (refusing a row whose action is outside [-1, 1], naming its
// line), each assigned to a split by its block's hash (held_out_step).
std::vector<LoggedStep> read_transition_log(const std::string& path, const std::string& text,
                                            const PlantShapes& plant, const VeFitOptions& opt);

// Offset = mean, scale = 1 / standard deviation of each state channel over
// the training rows; ve.delta_scale the same for the change of state.
void measure_normalisation(const std::vector<LoggedStep>& steps, const PlantShapes& plant, ObsNormaliser& norm,
                           VeParams& ve);

// One predictor step: the next states of a batch of (state, action) rows.
using PredictRows = std::function<std::vector<LoggedState>(const std::vector<std::vector<float>>& rows)>;

// Per channel, the RMS error of `predict` run `horizon` steps from each start
// of a window of `horizon` contiguous rows of `split`, with the logged
// actions, against the logged state at the window's end. `windows` gets their count.
std::vector<double> k_step_rms(const PredictRows& predict, const std::vector<LoggedStep>& steps, Split split,
                               int horizon, std::size_t& windows);

// The same error summed over channels in units of each channel's typical
// change (delta_scale): what validation compares between checkpoints and members.
double k_step_score(const PredictRows& predict, const std::vector<LoggedStep>& steps, Split split, int horizon,
                    const std::vector<float>& delta_scale);
// The same from k_step_rms's result, when the caller has it already.
double k_step_score(const std::vector<double>& k_rms, const std::vector<float>& delta_scale);

double rms(const std::vector<double>& e);

}  // namespace imb::train
