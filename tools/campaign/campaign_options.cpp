// Range and consistency checks of the campaign options.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "tools/campaign/campaign.hpp"

namespace imb::campaign {
namespace {

void require_in(const char* flag, long long v, long long lo, long long hi) {
  if (v < lo || v > hi)
    throw std::runtime_error(std::string(flag) + " " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                             ", " + std::to_string(hi) + "]");
}

}  // namespace

void validate_options(const CampaignOptions& opt) {
  require_in("--episodes", opt.episodes, 1, kMaxEpisodes);
  require_in("--steps", opt.steps, 1, kMaxSteps);
  if (opt.sweep_episodes != 0) require_in("--sweep-episodes", opt.sweep_episodes, 1, kMaxEpisodes);
  if (opt.strategies.empty()) throw std::runtime_error("no strategies selected");
  // Each is a row key of campaign.csv / sweep.csv: one given twice would be two rows of one key.
  for (auto s = opt.strategies.begin(); s != opt.strategies.end(); ++s)
    if (std::find(opt.strategies.begin(), s, *s) != s)
      throw std::runtime_error(std::string("--strategy ") + imbrt::to_string(*s) + " is given twice");
  for (auto l = opt.sweep_lengths.begin(); l != opt.sweep_lengths.end(); ++l)
    if (std::find(opt.sweep_lengths.begin(), l, *l) != l)
      throw std::runtime_error("--sweep-lengths: " + std::to_string(*l) + " is given twice");
  if (opt.sweep_lengths.empty()) throw std::runtime_error("--sweep-lengths needs at least one length");
  for (int length : opt.sweep_lengths) require_in("--sweep-lengths", length, 1, kMaxSweepLength);
  const int longest = *std::max_element(opt.sweep_lengths.begin(), opt.sweep_lengths.end());
  const long long needed = static_cast<long long>(kSweepBlackoutFirst) + longest + kSweepRecoverySteps;
  if (opt.steps < needed)
    throw std::runtime_error("--steps " + std::to_string(opt.steps) +
                             " is too short for the blackout sweep: its longest blackout (" + std::to_string(longest) +
                             " steps from step " + std::to_string(kSweepBlackoutFirst) + ", then " +
                             std::to_string(kSweepRecoverySteps) + " steps to recover) needs --steps " +
                             std::to_string(needed) + " or more; raise --steps or shorten --sweep-lengths");
}

}  // namespace imb::campaign
