#include "tools/common/provenance.hpp"

#include <fstream>

#include "imb_build_commit.hpp"

namespace imb {

const char* build_commit() { return IMB_BUILD_COMMIT; }

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    const std::size_t start = colon == std::string::npos ? std::string::npos : line.find_first_not_of(' ', colon + 1);
    return start == std::string::npos ? line : line.substr(start);
  }
  return "unknown";
}

}  // namespace imb
