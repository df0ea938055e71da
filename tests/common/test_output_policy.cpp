// The output policy's checks (tools/common/atomic_file.hpp): no output
// replaces an input, standard output errors are reported, a renderer's PNG is
// taken only when complete.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tools/common/atomic_file.hpp"
#include "tools/common/gnuplot.hpp"
#include "tests/support/test_files.hpp"

using imb_test::slurp;
using imb_test::fresh_dir;

namespace {

namespace fs = std::filesystem;

template <typename Action>
std::string error_of(Action&& action) {
  try {
    action();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OutputPolicy, AnInputIsNeverReplacedUnderAnyOfItsNames) {
  const fs::path dir = fresh_dir("PolicyInput");
  std::ofstream(dir / "in.imb") << "blob";
  fs::create_hard_link(dir / "in.imb", dir / "hard.imb");
  fs::create_symlink("in.imb", dir / "soft.imb");
  imb::note_input(dir / "soft.imb");  // read through the link: the file it names is the input
  const std::string same = error_of([&] { imb::write_file_atomically(dir / "in.imb", "c source"); });
  EXPECT_EQ(same, "cannot write " + (dir / "in.imb").string() + ": it is the same file as the input " +
                      (dir / "soft.imb").string() + " of this command (refusing to replace it)");
  const std::string hard = error_of([&] { imb::write_file_atomically(dir / "hard.imb", "c source"); });
  EXPECT_NE(hard.find("same file as the input"), std::string::npos) << hard;
  EXPECT_EQ(slurp(dir / "in.imb"), "blob");
  imb::write_file_atomically(dir / "other.imb", "fine");  // any other target is written
  EXPECT_EQ(slurp(dir / "other.imb"), "fine");
}

TEST(OutputPolicy, AnInputNamedAsGivenIsCalledTheInput) {
  const fs::path dir = fresh_dir("PolicyInputSameName");
  std::ofstream(dir / "x.imb") << "blob";
  imb::note_input(dir / "x.imb");
  EXPECT_EQ(error_of([&] { imb::check_output_target(dir / "x.imb"); }),
            "cannot write " + (dir / "x.imb").string() + ": it is an input of this command (refusing to replace it)");
}

// Runs `body` in a child whose standard output is `file`; returns
// close_standard_output's message ("" for none).
template <typename Body>
std::string standard_output_error(const char* file, Body body) {
  int report[2];
  EXPECT_EQ(pipe(report), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    close(report[0]);
    if (std::freopen(file, "w", stdout) == nullptr) _exit(3);
    body();
    const std::string error = imb::close_standard_output().value_or("");
    (void)!write(report[1], error.data(), error.size());
    _exit(0);
  }
  close(report[1]);
  std::string error;
  char buf[256];
  for (ssize_t n; (n = read(report[0], buf, sizeof buf)) > 0;) error.append(buf, static_cast<std::size_t>(n));
  close(report[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  return error;
}

TEST(OutputPolicy, StandardOutputErrorsAreReported) {
  const std::string big(100000, 'x');  // more than stdio's buffer: fails on the way, not only at the end
  EXPECT_EQ(standard_output_error("/dev/full", [] { std::printf("short\n"); }),
            "cannot write standard output: No space left on device");
  EXPECT_EQ(standard_output_error("/dev/full", [&] { std::cout << big << '\n'; }),
            "cannot write standard output: No space left on device");
  EXPECT_EQ(standard_output_error("/dev/full", [&] { std::fwrite(big.data(), 1, big.size(), stdout); }),
            "cannot write standard output: No space left on device");
  const fs::path ok = fresh_dir("PolicyStdout") / "out.txt";
  EXPECT_EQ(standard_output_error(ok.c_str(), [&] { std::cout << "a"; std::printf("b\n"); }), "");
  EXPECT_EQ(slurp(ok), "ab\n");
}

const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
const std::string kIend("\0\0\0\0IEND\xae\x42\x60\x82", 12);

TEST(Gnuplot, OnlyACompletePngPasses) {
  const fs::path dir = fresh_dir("GnuplotPng");
  const std::string ihdr("\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0\x90\x77\x53\xde", 25);
  std::ofstream(dir / "ok.png", std::ios::binary) << kSignature << ihdr << kIend;
  EXPECT_NO_THROW(imb::gnuplot::check_png(dir / "ok.png", "ok.png"));
  std::ofstream(dir / "empty.png", std::ios::binary);
  std::ofstream(dir / "truncated.png", std::ios::binary) << kSignature << ihdr;
  std::ofstream(dir / "text.png", std::ios::binary) << "half" << kIend;
  for (const char* bad : {"empty.png", "truncated.png", "text.png"}) {
    const std::string what = error_of([&] { imb::gnuplot::check_png(dir / bad, bad); });
    EXPECT_EQ(what.rfind(std::string(bad) + ": not a complete PNG (", 0), 0u) << what;
  }
  EXPECT_EQ(error_of([&] { imb::gnuplot::check_png(dir / "missing.png", "missing.png"); }),
            "missing.png: not written by gnuplot");
}

// gnuplot itself reads quoted() strings back unchanged: nothing in them runs
// (backquotes, system(), @macros) and nothing ends the line.
TEST(Gnuplot, QuotedStringsReachGnuplotAsPlainText) {
  if (!imb::gnuplot::available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = fresh_dir("GnuplotQuoted");
  const std::string hostile = "it's `touch PWNED1` \"`touch PWNED2`\"\nsystem('touch PWNED3')\n@x \\ #";
  std::ofstream(dir / "q.gp") << "x = 'y'\nset print " << imb::gnuplot::quoted("printed.txt") << "\nprint "
                              << imb::gnuplot::quoted(hostile) << "\n";
  ASSERT_EQ(std::system(("cd '" + dir.string() + "' && gnuplot q.gp").c_str()), 0);
  EXPECT_EQ(slurp(dir / "printed.txt"), "it's `touch PWNED1` \"`touch PWNED2`\" system('touch PWNED3') @x \\ #\n");
  for (const char* f : {"PWNED1", "PWNED2", "PWNED3"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

TEST(Gnuplot, AnIncompletePngIsNotTakenAndNothingIsLeft) {
  const fs::path dir = fresh_dir("GnuplotRenderFake");
  fs::create_directories(dir / "bin");
  // A gnuplot that "succeeds" with a truncated PNG under the name the script asks for.
  std::ofstream(dir / "bin" / "gnuplot")
      << "#!/bin/sh\nprintf '\\211PNG\\r\\n\\032\\n' > \"$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\")\"\n";
  fs::permissions(dir / "bin" / "gnuplot", fs::perms::owner_all);
  const std::string saved = std::getenv("PATH");
  setenv("PATH", ((dir / "bin").string() + ":/usr/bin:/bin").c_str(), 1);
  const std::string what = error_of([&] {
    imb::StagedFiles out(dir / "out");
    imb::gnuplot::render_into(out, dir / "out",
                              "set output " + imb::gnuplot::quoted(imb::StagedFiles::temporary_name("p.png")) + "\n",
                              {"p.png"}, " (test)");
    out.commit();
  });
  setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(what, (dir / "out" / "p.png").string() +
                      ": not a complete PNG (8 bytes, no PNG signature or no IEND chunk at the end) (test)");
  EXPECT_FALSE(fs::exists(dir / "out")) << "a failed render left its folder or files";
}

}  // namespace
