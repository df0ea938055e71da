// Range and consistency checks of the campaign options, and the --seed parser.
#include <algorithm>
#include <charconv>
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

std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t v = 0;
  const bool digits_only =
      !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (!digits_only || ec != std::errc{} || end != text.data() + text.size())
    throw std::invalid_argument("'" + text + "' is not a decimal integer in [0, 18446744073709551615]");
  return v;
}

}  // namespace imb::campaign
