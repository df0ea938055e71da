#include "tools/experiments/report_head_to_head.hpp"

#include <algorithm>
#include <map>
#include <optional>

namespace imb {
namespace {

bool is_baseline(const std::string& variant, const std::vector<std::string>& baselines) {
  return std::find(baselines.begin(), baselines.end(), variant) != baselines.end();
}

bool fewer_steps(const ReachPoint& variant, const ReachPoint& baseline) {
  if (!variant.real_steps) return false;
  return !baseline.real_steps || *variant.real_steps < *baseline.real_steps;
}

HeadToHead compare(const std::string& variant, const std::string& baseline,
                   const std::map<std::pair<std::string, int>, const RunFolder*>& by_key, const std::vector<int>& levels) {
  HeadToHead h{variant, baseline, {}, std::vector<int>(levels.size(), 0), 0};
  for (const auto& [key, run] : by_key) {
    if (key.first != variant) continue;
    const auto other = by_key.find({baseline, key.second});
    if (other == by_key.end()) continue;
    h.seeds.push_back(key.second);
    bool every = true;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      const bool fewer = fewer_steps(first_reach(run->episodes, levels[i]),
                                     first_reach(other->second->episodes, levels[i]));
      h.fewer[i] += fewer ? 1 : 0;
      every = every && fewer;
    }
    h.fewer_at_every_level += every ? 1 : 0;
  }
  return h;
}

}  // namespace

std::vector<HeadToHead> head_to_head(const std::vector<RunFolder>& runs, const std::vector<std::string>& baselines,
                                     const std::vector<int>& levels) {
  std::map<std::pair<std::string, int>, const RunFolder*> by_key;
  std::vector<std::string> variants;
  for (const RunFolder& r : runs) {
    by_key[{r.summary.variant, r.summary.seed}] = &r;
    if (std::find(variants.begin(), variants.end(), r.summary.variant) == variants.end())
      variants.push_back(r.summary.variant);
  }
  std::vector<HeadToHead> rows;
  for (const std::string& v : variants) {
    if (is_baseline(v, baselines)) continue;
    for (const std::string& b : baselines) {
      HeadToHead h = compare(v, b, by_key, levels);
      if (!h.seeds.empty()) rows.push_back(std::move(h));
    }
  }
  return rows;
}

void write_head_to_head_markdown(std::ostream& out, const std::vector<HeadToHead>& rows,
                                 const std::vector<int>& levels) {
  if (rows.empty()) return;
  out << "Against the baselines, seed by seed: seeds on which the variant needed fewer real environment "
         "steps than the baseline's run on the same seed to reach each level (a baseline that never "
         "reached it counts as more, a variant that never reached it as not fewer), of the seeds both "
         "ran.\n\n| variant | baseline |";
  for (int level : levels) out << " ≥" << level << " |";
  out << " every level |\n|---|---|";
  for (std::size_t i = 0; i < levels.size(); ++i) out << "---|";
  out << "---|\n";
  for (const HeadToHead& h : rows) {
    const std::string of = "/" + std::to_string(h.seeds.size());
    out << "| " << h.variant << " | " << h.baseline << " |";
    for (int n : h.fewer) out << ' ' << n << of << " |";
    out << ' ' << h.fewer_at_every_level << of << " |\n";
  }
  out << '\n';
}

void write_head_to_head_csv(std::ostream& out, const std::vector<HeadToHead>& rows, const std::vector<int>& levels) {
  out << "variant,baseline,seeds";
  for (int level : levels) out << ",fewer_real_steps_to_" << level;
  out << ",fewer_at_every_level\n";
  for (const HeadToHead& h : rows) {
    out << h.variant << ',' << h.baseline << ',' << h.seeds.size();
    for (int n : h.fewer) out << ',' << n;
    out << ',' << h.fewer_at_every_level << '\n';
  }
}

}  // namespace imb
