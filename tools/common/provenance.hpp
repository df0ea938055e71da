#pragma once
// Where a result came from, for every file that records it (summary.json,
// report.md, campaign.md, a blob's provenance text).
#include <string>

namespace imb {

// The short commit id of the checkout this binary was built from, recorded
// at build time (cmake/write_build_commit.cmake); "unknown" outside git.
const char* build_commit();

// The CPU's model name from /proc/cpuinfo; "unknown" where there is none.
std::string cpu_model();

}  // namespace imb
