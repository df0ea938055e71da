#pragma once
// blackout.dat + blackout.gp → blackout.png (gnuplot, pngcairo).
#include <filesystem>

#include "tools/campaign/campaign.hpp"

namespace imb::campaign {
void write_blackout_plot(const std::filesystem::path& dir, const CampaignResult& r);
}
