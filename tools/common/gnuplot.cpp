#include "tools/common/gnuplot.hpp"

#include <array>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>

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

void check_png(const std::filesystem::path& file, const std::string& name) {
  static constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  // An empty IEND chunk: length 0, type, CRC-32 of the type.
  static constexpr std::string_view kIend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(name + ": not written by gnuplot");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string_view b(bytes);
  if (b.substr(0, kSignature.size()) != kSignature || b.size() < kSignature.size() + kIend.size() ||
      b.substr(b.size() - kIend.size()) != kIend)
    throw std::runtime_error(name + ": not a complete PNG (" + std::to_string(b.size()) +
                             " bytes, no PNG signature or no IEND chunk at the end)");
}

void render_into(StagedFiles& out, const std::filesystem::path& dir, const std::string& script,
                 const std::vector<std::string>& pngs, const std::string& context) {
  for (const std::string& png : pngs) out.adopt(png);  // first: `out` owns a folder it creates
  StagedFiles scratch(dir);                             // never committed: removed however this ends
  scratch.write("render.gp", script);
  const ProgramRun plot = run_program({"gnuplot", StagedFiles::temporary_name("render.gp").string()}, dir);
  if (!plot.succeeded())
    throw std::runtime_error((plot.started ? "gnuplot failed (status " + std::to_string(plot.exit_status) + ")"
                                           : std::string("cannot run gnuplot")) +
                             context);
  for (const std::string& png : pngs) {
    try {
      check_png(dir / StagedFiles::temporary_name(png), (dir / png).string());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(e.what() + context);
    }
  }
}

}  // namespace imb::gnuplot
