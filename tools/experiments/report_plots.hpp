#pragma once
// `imb report`'s learning curves (Fig. 8 style): curve_*.dat per variant and
// axis (and per seed against episodes) and learning_curves.gp, all with names
// relative to the output folder, so `gnuplot learning_curves.gp` run there
// re-renders learning_curves.png, real_steps.png and learning_curves_by_variant.png.
#include <filesystem>
#include <string>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "tools/experiments/report_commands.hpp"

namespace imb {

// Stages the data files and the script in `files`.
void stage_learning_curves(StagedFiles& files, const ReportOptions& o, const std::vector<VariantStats>& stats);

// Renders the three PNGs from the data in `dir` (staged there by
// stage_learning_curves and committed): all of them appear, complete, or none
// changes. Throws std::runtime_error ending in `context` if gnuplot fails.
void render_learning_curves(const std::filesystem::path& dir, const ReportOptions& o,
                            const std::vector<VariantStats>& stats, const std::string& context);

}  // namespace imb
