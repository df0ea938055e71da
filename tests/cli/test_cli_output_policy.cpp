// The output policy (docs/cli.md, "Output policy") as a user meets it: the
// built imb refuses targets that are not regular files and outputs that are
// its own inputs, reports a lost standard output, takes no incomplete PNG,
// and leaves no output folder behind for a refused input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/imb_process.hpp"

namespace {
namespace fs = std::filesystem;

const std::string kBlob = std::string(IMB_TEST_DATA_DIR) + "/trained_cartpole.imb";
const std::string kScenarios = IMBRT_SCENARIO_DIR;

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::slurp;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Starts the built imb without a shell in `dir`; stdout goes to `stdout_file`
// (default dir/stdout.txt), stderr to dir/stderr.txt; `path` replaces PATH.
pid_t start_imb(const std::vector<std::string>& args, const fs::path& dir, const std::string& stdout_file = "",
                const std::string& path = "") {
  const fs::path out = stdout_file.empty() ? dir / "stdout.txt" : fs::path(stdout_file), err = dir / "stderr.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  std::vector<std::string> all{IMB_EXECUTABLE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e)
    if (path.empty() || std::string(*e).rfind("PATH=", 0) != 0) env_text.emplace_back(*e);
  if (!path.empty()) env_text.push_back("PATH=" + path);
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, IMB_EXECUTABLE, &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

CliRun imb(const std::vector<std::string>& args, const fs::path& dir, const std::string& stdout_file = "",
           const std::string& path = "") {
  CliRun r;
  const pid_t pid = start_imb(args, dir, stdout_file, path);
  if (pid < 0) return r;
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = stdout_file.empty() ? slurp(dir / "stdout.txt") : "";
  r.err = slurp(dir / "stderr.txt");
  return r;
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

TEST(OutputPolicyCli, ADeviceNodeOrFifoIsNotReplaced) {
  const fs::path dir = fresh_dir("device");
  const bool node = ::mknod((dir / "n").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;  // as root: /dev/null's numbers
  ASSERT_EQ(::mkfifo((dir / "f").c_str(), 0666), 0);
  for (const char* target : {"n", "f"}) {
    if (std::string(target) == "n" && !node) continue;
    const CliRun r = imb({"blob", "example", (dir / target).string()}, dir);
    EXPECT_EQ(r.exit_code, 1) << target << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "imb blob example: error: cannot write " + (dir / target).string() + ": is a " +
                                    (std::string(target) == "n" ? "device node" : "FIFO")))
        << r.err;
    EXPECT_FALSE(fs::is_regular_file(dir / target)) << target << " was replaced by a regular file";
  }
}

TEST(OutputPolicyCli, ASymbolicLinkIsNeitherReplacedNorWrittenThrough) {
  const fs::path dir = fresh_dir("symlink");
  std::ofstream(dir / "real.imb") << "keep";
  fs::create_symlink("real.imb", dir / "link.imb");
  const CliRun r = imb({"blob", "example", (dir / "link.imb").string()}, dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "cannot write " + (dir / "link.imb").string() + ": is a symbolic link")) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.imb"));
  EXPECT_EQ(slurp(dir / "real.imb"), "keep");
}

TEST(OutputPolicyCli, AnOutputThatIsTheInputIsRefused) {
  const fs::path dir = fresh_dir("same");
  const std::string original = slurp(kBlob);
  const std::string x = (dir / "x.imb").string();
  const std::vector<std::vector<std::string>> commands{
      {"blob", "to-c", x, "--out", x},
      {"blob", "to-c", x, "--out", (dir / "hard.imb").string()},
      {"eval", x, "--episodes", "1", "--trace", x},
      {"blob", "upgrade", x, x},
  };
  for (const auto& c : commands) {
    fs::remove(dir / "x.imb");
    fs::remove(dir / "hard.imb");
    fs::copy_file(kBlob, dir / "x.imb");
    fs::create_hard_link(dir / "x.imb", dir / "hard.imb");
    const CliRun r = imb(c, dir);
    EXPECT_EQ(r.exit_code, 1) << c[1] << " " << c.back() << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "error: cannot write " + c.back() + ": it is ")) << r.err;
    EXPECT_TRUE(contains(r.err, "(refusing to replace it)")) << r.err;
    EXPECT_TRUE(slurp(dir / "x.imb") == original) << "the input was overwritten by " << c[1];
  }
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"hard.imb", "stderr.txt", "stdout.txt", "x.imb"}));
}

TEST(OutputPolicyCli, ALostStandardOutputIsAFailure) {
  const fs::path dir = fresh_dir("devfull");
  std::ofstream(dir / "in.csv") << "x,x_dot,theta,theta_dot\n0,0,0.05,0\n";
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands{
      {"blob to-c", {"blob", "to-c", kBlob}},
      {"blob inspect", {"blob", "inspect", "--json", kBlob}},
      {"infer", {"infer", kBlob, "--input", (dir / "in.csv").string()}},
      {"eval", {"eval", kBlob, "--episodes", "1"}},
  };
  for (const auto& [name, args] : commands) {
    const CliRun r = imb(args, dir, "/dev/full");
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "imb " + name + ": error: cannot write standard output: No space left on device"))
        << name << ": " << r.err;
    EXPECT_EQ(imb(args, dir).exit_code, 0) << name << " fails anyway";
  }
}

TEST(OutputPolicyCli, TheNextWriterRemovesTheTemporariesOfAKilledRun) {
  const fs::path dir = fresh_dir("stale");
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = ".campaign.md.tmp-" + std::to_string(dead);  // as SIGKILL leaves it
  std::ofstream(dir / stale) << "half";
  ASSERT_EQ(imb({"blob", "example", (dir / "e.imb").string()}, dir).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / stale));
}

TEST(OutputPolicyCli, ARefusedInputLeavesNoOutputFolder) {
  const fs::path dir = fresh_dir("refused");
  std::ofstream(dir / "bad.imb") << "not a blob";
  std::ofstream(dir / "bad.toml") << "[fault\n";
  const std::vector<std::vector<std::string>> commands{
      {"campaign", "--blob", (dir / "bad.imb").string(), "--episodes", "1", "--out", (dir / "out" / "a").string()},
      {"campaign", "--blob", kBlob, "--scenario", (dir / "bad.toml").string(), "--episodes", "1", "--out",
       (dir / "out" / "a").string()},
  };
  for (const auto& c : commands) {
    const CliRun r = imb(c, dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "refused input, yet " << (dir / "out") << " was created: " << r.err;
  }
}

TEST(OutputPolicyCli, AnEmptyPngFromGnuplotFailsTheCampaignAndIsNotLeft) {
  const fs::path dir = fresh_dir("emptypng");
  fs::create_directories(dir / "bin");
  // A gnuplot that answers --version and "renders" a 0-byte PNG, exit 0.
  std::ofstream(dir / "bin" / "gnuplot")
      << "#!/bin/sh\n[ \"$1\" = --version ] && { echo 'gnuplot 5.4 fake'; exit 0; }\n"
         ": > \"$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\")\"\n";
  fs::permissions(dir / "bin" / "gnuplot", fs::perms::owner_all);
  const CliRun r = imb({"campaign", "--blob", kBlob, "--scenario", kScenarios + "/blackout_100.toml", "--episodes",
                        "1", "--steps", "400", "--sweep-lengths", "25", "--out", (dir / "out").string()},
                       dir, "", (dir / "bin").string() + ":/usr/bin:/bin");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, (dir / "out" / "blackout.png").string() + ": not a complete PNG (0 bytes")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "blackout.png"));
  EXPECT_FALSE(fs::exists(dir / "out")) << "the failed campaign left its output folder";
}

// A campaign interrupted while gnuplot renders (the write phase): SIGINT and
// SIGTERM remove every temporary; for every signal, SIGKILL included, the
// renderer dies with imb instead of finishing on its own.
TEST(OutputPolicyCli, AnInterruptedWritePhaseLeavesNoTemporaryAndNoRenderer) {
  const fs::path dir = fresh_dir("interrupted");
  fs::create_directories(dir / "bin");
  // A slow gnuplot: says it started, writes half a PNG, and would finish 2 s later.
  std::ofstream(dir / "bin" / "gnuplot")
      << "#!/bin/sh\n[ \"$1\" = --version ] && { echo 'gnuplot 5.4 fake'; exit 0; }\n"
         "png=\"$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\")\"\n"
         "echo half > \"$png\"; touch ../started; sleep 2; touch ../finished\n";
  fs::permissions(dir / "bin" / "gnuplot", fs::perms::owner_all);
  for (const int sig : {SIGINT, SIGTERM, SIGKILL}) {
    fs::remove(dir / "started");
    fs::remove(dir / "finished");
    fs::remove_all(dir / "out");
    const pid_t pid = start_imb({"campaign", "--blob", kBlob, "--scenario", kScenarios + "/blackout_100.toml",
                                 "--episodes", "1", "--steps", "400", "--sweep-lengths", "25", "--out",
                                 (dir / "out").string()},
                                dir, "", (dir / "bin").string() + ":/usr/bin:/bin");
    ASSERT_GT(pid, 0);
    for (int i = 0; i < 1500 && !fs::exists(dir / "started"); ++i)  // up to 30 s on a loaded machine
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(fs::exists(dir / "started")) << slurp(dir / "stderr.txt");
    kill(pid, sig);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ", status " << status;
    if (sig != SIGKILL) {  // SIGKILL's leftovers are the next writer's (TheNextWriterRemoves…)
      const std::vector<std::string> left = fs::exists(dir / "out") ? entries(dir / "out") : std::vector<std::string>{};
      EXPECT_TRUE(left.empty()) << "signal " << sig << " left " << left.size() << " files, e.g. " << left[0];
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    EXPECT_FALSE(fs::exists(dir / "finished")) << "gnuplot ran on after imb died of signal " << sig;
  }
}

}  // namespace
