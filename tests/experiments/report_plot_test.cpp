// `imb report`'s plots under the output policy: no user string reaches
// learning_curves.gp raw (the folder is named nowhere in it), and PNGs appear
// complete or not at all.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/experiments/synthetic_run.hpp"
#include "tools/experiments/report_commands.hpp"
#include "tests/support/test_files.hpp"

using imb_test::slurp;

namespace imb {
namespace {
namespace fs = std::filesystem;

const char* const kPngs[] = {"learning_curves.png", "real_steps.png", "learning_curves_by_variant.png"};

// The path as gnuplot would run it if it reached a script line by line.
const std::string kHostileLeaf = "x\nsystem('touch PWNED')\n#`touch PWNED2`";

TEST(ReportPlots, AHostileOutputFolderRunsNothing) {
  const fs::path root = test::fresh_dir("hostile_out");
  test::write_and_read_runs(root / "runs", {{"imb", 1, test::ramp(30, 50), 0}, {"ddpg", 2, test::ramp(5, 50), 0}});
  for (const bool default_out : {false, true}) {
    ReportOptions o;
    o.title = "title\nsystem('touch PWNED')";
    if (default_out) {  // the default --out: the first folder, here the hostile one
      fs::rename(root / "runs", root / kHostileLeaf);
      o.dirs = {root / kHostileLeaf};
    } else {
      o.dirs = {root / "runs"};
      o.out = root / kHostileLeaf;
    }
    write_report(o);
    const fs::path out = root / kHostileLeaf;
    for (const fs::path& d : {root, out, fs::current_path()})
      for (const char* f : {"PWNED", "PWNED2"}) EXPECT_FALSE(fs::exists(d / f)) << "gnuplot ran a command, in " << d;
    const std::string gp = slurp(out / "learning_curves.gp");
    std::istringstream lines(gp);
    for (std::string line; std::getline(lines, line);)
      EXPECT_TRUE(line.rfind("system(", 0) != 0 && line.rfind("#`", 0) != 0)
          << "a raw newline let the path or title into the script: " << line;
    EXPECT_EQ(gp.find(root.string()), std::string::npos) << "the script names a folder";
    for (const char* png : kPngs) EXPECT_GT(fs::file_size(out / png), 1000u) << png;
    fs::remove_all(out);
  }
}

// Restores PATH when the test ends, however it ends.
struct PathOverride {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  explicit PathOverride(const std::string& path) { setenv("PATH", path.c_str(), 1); }
  ~PathOverride() { setenv("PATH", saved.c_str(), 1); }
};

TEST(ReportPlots, TruncatedPngsFailTheReportAndAreNotLeft) {
  const fs::path root = test::fresh_dir("truncated_png");
  test::write_and_read_runs(root / "runs", {{"imb", 1, test::ramp(30, 50), 0}});
  fs::create_directories(root / "bin");
  // A gnuplot that exits 0 after writing only a PNG signature to every output the script names.
  std::ofstream(root / "bin" / "gnuplot")
      << "#!/bin/sh\nsed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\" | while read -r f; do\n"
         "  printf '\\211PNG\\r\\n\\032\\n' > \"$f\"\ndone\n";
  fs::permissions(root / "bin" / "gnuplot", fs::perms::owner_all);
  ReportOptions o;
  o.dirs = {root / "runs"};
  o.out = root / "out";
  {
    PathOverride path((root / "bin").string() + ":/usr/bin:/bin");
    try {
      write_report(o);
      ADD_FAILURE() << "a report with truncated PNGs succeeded";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("learning_curves.png: not a complete PNG (8 bytes"), std::string::npos)
          << e.what();
    }
  }
  for (const char* png : kPngs) EXPECT_FALSE(fs::exists(o.out / png)) << png;
  for (const auto& e : fs::directory_iterator(o.out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left " << e.path();
  EXPECT_TRUE(fs::exists(o.out / "learning_curves.gp")) << "the data and script stay, to re-render by hand";
}

}  // namespace
}  // namespace imb
