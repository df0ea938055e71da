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
#include "tools/experiments/report_plant.hpp"

namespace imb {

// A variant's colour in every plot (fixed for the trainer's variants), and
// a name made safe for a data file name (variant names come from summary.json).
std::string report_variant_colour(const std::string& variant, std::size_t index);
std::string report_file_safe(const std::string& name);

// Stages the data files and the script in `files`.
void stage_learning_curves(StagedFiles& files, const ReportOptions& o, const ReportPlant& plant,
                           const std::vector<VariantStats>& stats);

// Renders the three PNGs from the data in `dir` (staged there by
// stage_learning_curves and committed): all of them appear, complete, or none
// changes. Throws std::runtime_error ending in `context` if gnuplot fails.
// With checkpoint tests (report_checkpoints.hpp), test_returns.png too.
void render_learning_curves(const std::filesystem::path& dir, const ReportOptions& o, const ReportPlant& plant,
                            const std::vector<VariantStats>& stats, const std::vector<RunFolder>& runs,
                            const std::string& context);

}  // namespace imb
