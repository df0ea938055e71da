#pragma once
// Seed by seed against a baseline: which runs needed fewer real environment
// steps than the baseline's run on the same seed to reach each level of the
// last-40 average (issue 9's goal: fewer than `ddpg` and `ddpg-matched`, at
// every level, on every seed). Medians can hide a seed where a variant loses;
// this table cannot.
#include <array>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "tools/experiments/run_folder.hpp"

namespace imb {

// The baselines every other variant is compared with, when the runs hold them.
inline const std::vector<std::string> kHeadToHeadBaselines{"ddpg", "ddpg-matched"};

struct HeadToHead {
  std::string variant, baseline;
  std::vector<int> seeds;  // seeds both have a run for
  // Per level: seeds where the variant reached the level with fewer real
  // steps (a baseline that never reached it counts as more; a variant that
  // never reached it, as not fewer).
  std::vector<int> fewer;
  int fewer_at_every_level = 0;  // seeds where it was fewer at all levels
};

// One entry per (variant, baseline) pair with a common seed, variants in the
// order they first appear in `runs`; baselines are not compared with each other.
// `levels`: of the last-40 average (the plant's: ReportPlant::levels).
std::vector<HeadToHead> head_to_head(const std::vector<RunFolder>& runs,
                                     const std::vector<std::string>& baselines = kHeadToHeadBaselines,
                                     const std::vector<int>& levels = {kReachLevels.begin(), kReachLevels.end()});

// The markdown section (nothing when `rows` is empty) and head_to_head.csv's
// text, for the levels the rows were made with.
void write_head_to_head_markdown(std::ostream& out, const std::vector<HeadToHead>& rows,
                                 const std::vector<int>& levels);
void write_head_to_head_csv(std::ostream& out, const std::vector<HeadToHead>& rows, const std::vector<int>& levels);

}  // namespace imb
