#pragma once
// per_seed.csv: one row per run, the figures the report aggregates, so a
// document that quotes a seed (docs/trainer.md's per-seed table) can be
// checked against committed data (tests/docs/test_trainer_doc_figures.cpp).
#include <ostream>
#include <vector>

#include "tools/experiments/report_plant.hpp"
#include "tools/experiments/run_folder.hpp"

namespace imb {

// Rows in the order of `runs`; a level a run never reached, and figures an
// older run folder lacks (the end-of-run test, cpu_s), are empty cells. The
// levels are the plant's, the windows (real episodes mid_first..last and
// late_first..last) the report's (VariantStats).
void write_per_seed_csv(std::ostream& out, const std::vector<RunFolder>& runs, const ReportPlant& plant,
                        int mid_first, int late_first, int last);

}  // namespace imb
