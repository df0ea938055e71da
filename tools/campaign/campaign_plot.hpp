#pragma once
// blackout.dat + blackout.gp → blackout.png (gnuplot, pngcairo), staged with
// the campaign's other outputs. gnuplot runs in `dir` without a shell and
// reads only fixed relative names, so the folder's path never enters a script.
#include <filesystem>
#include <string>

#include "tools/campaign/campaign.hpp"
#include "tools/campaign/staged_files.hpp"

namespace imb::campaign {

// `s` as a single-quoted gnuplot string: quotes doubled, control characters
// (which would end the command) replaced by spaces.
std::string gnuplot_quoted(const std::string& s);

// Stages blackout.dat, blackout.gp and the rendered blackout.png in `out`
// (whose folder is `dir`); throws std::runtime_error if gnuplot fails.
void stage_blackout_plot(StagedFiles& out, const std::filesystem::path& dir, const CampaignResult& r);

// Throws std::runtime_error unless gnuplot can be run.
void check_gnuplot_available();

}  // namespace imb::campaign
