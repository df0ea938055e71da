#include "tools/train/ve_fit_data.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tools/blob/csv_input.hpp"
#include "tools/train/ve_ensemble.hpp"

namespace imb::train {

namespace {

// Held-out blocks are split again, by another stretch of the same hash, into
// validation and calibration halves: the bound never sees the rows that chose the model.
constexpr std::int64_t kSecondHash = std::int64_t{1} << 40;

Split split_of_block(std::int64_t block, double heldout_share) {
  if (!held_out_step(block, heldout_share)) return Split::train;
  return held_out_step(block + kSecondHash, 0.5) ? Split::calibration : Split::validation;
}

std::vector<std::size_t> window_starts(const std::vector<LoggedStep>& steps, Split split, int horizon) {
  std::vector<std::size_t> starts;
  for (std::size_t j = 0; j + static_cast<std::size_t>(horizon) <= steps.size(); ++j) {
    bool ok = true;
    for (int i = 0; i < horizon && ok; ++i)
      ok = steps[j + i].split == split && (i == 0 || steps[j + i].continues);
    if (ok) starts.push_back(j);
  }
  return starts;
}

// Each window's error at its end, per channel.
std::vector<std::vector<double>> window_errors(const PredictRows& predict, const std::vector<LoggedStep>& steps,
                                               const std::vector<std::size_t>& starts, int horizon) {
  std::vector<std::vector<float>> state(starts.size());
  for (std::size_t w = 0; w < starts.size(); ++w) state[w] = steps[starts[w]].s;
  for (int i = 0; i < horizon && !starts.empty(); ++i) {
    std::vector<std::vector<float>> rows = state;
    for (std::size_t w = 0; w < starts.size(); ++w) rows[w].push_back(steps[starts[w] + i].action);
    state = predict(rows);
  }
  std::vector<std::vector<double>> e(starts.size());
  for (std::size_t w = 0; w < starts.size(); ++w)
    for (std::size_t k = 0; k < state[w].size(); ++k)
      e[w].push_back(static_cast<double>(state[w][k]) - steps[starts[w] + horizon - 1].next[k]);
  return e;
}

}  // namespace

std::vector<LoggedStep> read_transition_log(const std::string& path, const std::string& text,
                                            const PlantShapes& plant, const VeFitOptions& opt) {
  std::vector<std::string> columns = plant.state_names;
  columns.push_back("action");
  for (const std::string& n : plant.state_names) columns.push_back("next_" + n);
  const int width = static_cast<int>(columns.size());
  std::istringstream in(text);
  const CsvTable t = read_csv(in, path, columns, width);
  if (t.columns != width)
    throw std::runtime_error(path + ": " + std::to_string(t.columns) + " columns, a transition has " + std::to_string(width));
  const std::size_t dim = plant.state_names.size();
  std::vector<LoggedStep> steps;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::vector<float>& v = t.rows[r];
    LoggedStep s;
    s.s.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(dim));
    s.next.assign(v.begin() + static_cast<std::ptrdiff_t>(dim + 1), v.begin() + static_cast<std::ptrdiff_t>(2 * dim + 1));
    s.action = v[dim];
    if (!(s.action >= -1.0f && s.action <= 1.0f))
      throw std::runtime_error(path + " line " + std::to_string(t.row_lines[r]) + ": action " + std::to_string(s.action) +
                               " outside [-1, 1] (the normalised action the actuator applied)");
    s.continues = !steps.empty() && steps.back().next == s.s;
    s.split = split_of_block(static_cast<std::int64_t>(r) / opt.block_rows, opt.heldout_share);
    steps.push_back(s);
  }
  return steps;
}

void measure_normalisation(const std::vector<LoggedStep>& steps, const PlantShapes& plant, ObsNormaliser& norm,
                           VeParams& ve) {
  const std::size_t dim = plant.state_names.size();
  std::vector<double> sum(dim), sq(dim), dsum(dim), dsq(dim);
  ve.delta_scale.assign(dim, 1.0f);
  double n = 0;
  for (const LoggedStep& s : steps) {
    if (s.split != Split::train) continue;
    n += 1;
    for (std::size_t k = 0; k < dim; ++k) {
      const double d = static_cast<double>(s.next[k]) - s.s[k];
      sum[k] += s.s[k];
      sq[k] += static_cast<double>(s.s[k]) * s.s[k];
      dsum[k] += d;
      dsq[k] += d * d;
    }
  }
  for (std::size_t k = 0; k < dim; ++k) {
    const double mean = sum[k] / n, sd = std::sqrt(std::max(0.0, sq[k] / n - mean * mean));
    const double dmean = dsum[k] / n, dsd = std::sqrt(std::max(0.0, dsq[k] / n - dmean * dmean));
    if (!(sd > 0) || !(dsd > 0))
      throw std::runtime_error("the log's " + plant.state_names[k] +
                               " never changes: nothing to fit its dynamics from");
    norm.offset[k] = static_cast<float>(mean);
    norm.scale[k] = static_cast<float>(1.0 / sd);
    ve.delta_scale[k] = static_cast<float>(1.0 / dsd);
  }
}

double rms(const std::vector<double>& e) {
  double s = 0;
  for (double x : e) s += x * x;
  return e.empty() ? 0 : std::sqrt(s / static_cast<double>(e.size()));
}

std::vector<double> k_step_rms(const PredictRows& predict, const std::vector<LoggedStep>& steps, Split split,
                               int horizon, std::size_t& windows) {
  const std::vector<std::size_t> starts = window_starts(steps, split, horizon);
  windows = starts.size();
  const std::size_t dim = steps.empty() ? 0 : steps.front().s.size();
  const std::vector<std::vector<double>> e = window_errors(predict, steps, starts, horizon);
  std::vector<double> out(dim);
  for (std::size_t k = 0; k < dim; ++k) {
    std::vector<double> channel;
    for (const auto& w : e) channel.push_back(w[k]);
    out[k] = rms(channel);
  }
  return out;
}

double k_step_score(const PredictRows& predict, const std::vector<LoggedStep>& steps, Split split, int horizon,
                    const std::vector<float>& delta_scale) {
  std::size_t windows = 0;
  return k_step_score(k_step_rms(predict, steps, split, horizon, windows), delta_scale);
}

double k_step_score(const std::vector<double>& e, const std::vector<float>& delta_scale) {
  double score = 0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double v = e[k] * delta_scale[k];
    score += std::isfinite(v) ? v * v : 1e30;
  }
  return score;
}

}  // namespace imb::train
