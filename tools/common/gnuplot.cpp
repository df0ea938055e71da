#include "tools/common/gnuplot.hpp"

#include <stdexcept>

#include "tools/common/run_program.hpp"

namespace imb::gnuplot {

std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') {
      q += "''";
    } else {
      q += u < 0x20 || u == 0x7f ? ' ' : c;
    }
  }
  return q + "'";
}

bool available() { return run_program({"gnuplot", "--version"}, {}, true).succeeded(); }

void render(const std::string& script, const std::filesystem::path& dir, const std::string& context) {
  const ProgramRun plot = run_program({"gnuplot", script}, dir);
  if (plot.succeeded()) return;
  throw std::runtime_error((plot.started ? "gnuplot failed (status " + std::to_string(plot.exit_status) + ")"
                                         : std::string("cannot run gnuplot")) +
                           context);
}

}  // namespace imb::gnuplot
