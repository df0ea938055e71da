#pragma once
// `imb report`'s learning curves (Fig. 8 style): curve_*.dat per variant and
// axis (and per seed against episodes) and learning_curves.gp, all with names
// relative to the output folder, so `gnuplot learning_curves.gp` run there
// re-renders learning_curves.png, real_steps.png and learning_curves_by_variant.png.
#include <filesystem>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "tools/experiments/report_commands.hpp"

namespace imb {

// Stages the data files and the script in `files`, whose folder is `dir`.
void stage_learning_curves(StagedFiles& files, const std::filesystem::path& dir, const ReportOptions& o,
                           const std::vector<VariantStats>& stats);

}  // namespace imb
