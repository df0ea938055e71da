#pragma once
// blackout.dat + blackout.gp → blackout.png (gnuplot, pngcairo), staged with
// the campaign's other outputs. gnuplot runs in `dir` without a shell and
// reads only fixed relative names, so the folder's path never enters a script.
#include <filesystem>
#include <string>

#include "tools/campaign/campaign.hpp"
#include "tools/common/atomic_file.hpp"

namespace imb::campaign {

// Stages blackout.dat, blackout.gp and the rendered blackout.png in `out`
// (whose folder is `dir`); throws std::runtime_error if gnuplot fails.
void stage_blackout_plot(StagedFiles& out, const std::filesystem::path& dir, const CampaignResult& r);
}  // namespace imb::campaign
