// The input policy (docs/cli.md, "Input policy") through the real `imb`:
// every command refuses a directory, a FIFO (promptly, never blocking), a
// file larger than its kind may be (before reading it) and a TOML file
// nested too deeply (no crash), with exit 1 and an error naming the file.
#include "tests/common/quiet_system_headers.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/blob/format.hpp"
#include "tests/cli/imb_process.hpp"


namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kBlob = std::string(IMB_TEST_DATA_DIR) + "/trained_cartpole.imb";

using imb_test::CliRun;
using imb_test::slurp;

fs::path fresh_dir(const std::string& name) { return imb_test::fresh_dir("input_policy/" + name); }

// In `dir`, killed after `timeout_s` (a command that blocks on an input fails the test, not CI).
CliRun imb(const std::vector<std::string>& args, const fs::path& dir, double timeout_s = 20) {
  return imb_test::imb(args, dir, {.in_dir = true, .timeout_s = timeout_s});
}

std::vector<std::string> words(const std::string& command) {
  std::istringstream in(command);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

// `args` with every INPUT replaced by `input` and BLOB by the trained blob.
std::vector<std::string> with_input(const std::string& args, const std::string& input) {
  std::vector<std::string> out;
  for (std::string w : words(args)) out.push_back(w == "INPUT" ? input : w == "BLOB" ? kBlob : w);
  return out;
}

// The commands that read a TOML input or a blob, with INPUT the file under test.
const std::vector<std::string> kTomlReaders = {
    "train --config INPUT --out run",
    "sweep --config INPUT --out sweep",
    "campaign --blob BLOB --runtime INPUT --out c",
    "campaign --blob BLOB --scenario INPUT --out c",
};
const std::vector<std::string> kBlobReaders = {"eval INPUT", "blob inspect INPUT", "blob to-c INPUT",
                                               "campaign --blob INPUT --out c"};

// "imb <command>: error: …" for the first two words of `args` that are not flags.
std::string error_prefix(const std::string& args) {
  const std::vector<std::string> w = words(args);
  const std::string command = w[0] == "blob" ? w[0] + " " + w[1] : w[0];
  return "imb " + command + ": error: ";
}

// `args` with INPUT = `input` fails (exit 1) with "imb CMD: error: INPUT<after_name>".
void expect_refused(const std::string& args, const std::string& input, const fs::path& dir,
                    const std::string& after_name, double timeout_s = 20) {
  const CliRun r = imb(with_input(args, input), dir, timeout_s);
  EXPECT_FALSE(r.timed_out) << args << ": still running after " << timeout_s << " s";
  EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
  EXPECT_EQ(r.err.rfind(error_prefix(args) + input + after_name, 0), 0u) << args << ": " << r.err;
}

TEST(InputPolicy, DeeplyNestedTomlIsRefusedNamingFileAndLineWithoutACrash) {
  const fs::path dir = fresh_dir("deep");
  std::string dotted;
  for (int i = 0; i < 20000; ++i) dotted += i ? ".a" : "a";
  std::string inline_tables;  // the depth toml++ itself allows (256 values), but more than 32
  for (int i = 0; i < 40; ++i) inline_tables += "{a = ";
  const std::map<std::string, std::string> forms = {
      {"header.toml", "# the header of issue 24\n[" + dotted + "]\nx = 1\n"},
      {"dotted.toml", "\n\n" + dotted + " = 1\n"},
      {"arrays.toml", "x = " + std::string(20000, '[') + std::string(20000, ']') + "\n"},
      {"inline.toml", "x = " + inline_tables + "1" + std::string(40, '}') + "\n"},
  };
  const std::map<std::string, int> line = {{"header.toml", 2}, {"dotted.toml", 3}, {"arrays.toml", 1},
                                           {"inline.toml", 1}};
  for (const auto& [name, text] : forms) {
    std::ofstream(dir / name) << text;
    for (const std::string& args : kTomlReaders)
      expect_refused(args, name, dir, " line " + std::to_string(line.at(name)) + ": nesting deeper than 32 levels");
  }
}

TEST(InputPolicy, DirectoryIsRefusedAsEveryInput) {
  const fs::path dir = fresh_dir("directory");
  fs::create_directories(dir / "a-directory");
  for (const auto* readers : {&kTomlReaders, &kBlobReaders})
    for (const std::string& args : *readers)
      expect_refused(args, "a-directory", dir, ": not a regular file (a directory)");
}

// A run folder for `report` whose summary.json is not a regular file.
fs::path run_folder_with_odd_summary(const fs::path& dir) {
  const fs::path run = dir / "run";
  fs::create_directories(run);
  std::ofstream(run / "episodes.csv") << "episode,kind,real_index,steps,reward,avg40_real,sr,pt_mode,ve_loss,"
                                          "real_steps_total,wall_s\n1,real,1,10,10,10,0,off,,10,0.1\n";
  return run;
}

TEST(InputPolicy, RunFolderFilesThatAreNotRegularFilesAreRefused) {
  const fs::path dir = fresh_dir("run_folder");
  const fs::path run = run_folder_with_odd_summary(dir);
  fs::create_directories(run / "summary.json");
  const CliRun r = imb({"report", "run"}, dir, 10);
  EXPECT_NE(r.err.find("run/summary.json: not a regular file (a directory)"), std::string::npos) << r.err;
  fs::remove_all(run / "summary.json");
  ASSERT_EQ(mkfifo((run / "summary.json").c_str(), 0600), 0);
  const CliRun fifo = imb({"report", "run"}, dir, 10);
  EXPECT_FALSE(fifo.timed_out);
  EXPECT_EQ(fifo.exit_code, 1) << fifo.err;
  EXPECT_NE(fifo.err.find("run/summary.json: not a regular file (a FIFO)"), std::string::npos) << fifo.err;
}

TEST(InputPolicy, FifoIsRefusedPromptlyInsteadOfBlocking) {
  const fs::path dir = fresh_dir("fifo");
  ASSERT_EQ(mkfifo((dir / "f").c_str(), 0600), 0);
  for (const std::string& args : kTomlReaders) expect_refused(args, "f", dir, ": not a regular file (a FIFO)", 10);
  for (const std::string& args : kBlobReaders) expect_refused(args, "f", dir, ": not a regular file (a FIFO)", 10);
}

TEST(InputPolicy, OversizeSparseFileIsRefusedFromItsSizeWithoutReadingIt) {
  const fs::path dir = fresh_dir("oversize");
  for (const auto& [name, size] : {std::pair<std::string, std::uintmax_t>{"big.imb", std::uintmax_t{1} << 30},
                                   {"big.toml", std::uintmax_t{2} << 20}}) {
    std::ofstream(dir / name).close();
    fs::resize_file(dir / name, size);  // sparse: costs no disk
  }
  for (const std::string& args : kBlobReaders) {
    const CliRun r = imb(with_input(args, "big.imb"), dir);
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_LT(r.seconds, 1.0) << args << ": reading 1 GiB takes seconds, refusing from fstat takes none";
    const std::string limit = "(" + std::to_string(imbrt::blob::kMaxBlobBytes) + " bytes)";
    EXPECT_NE(r.err.find("big.imb: 1073741824 bytes, larger than a blob may be " + limit), std::string::npos)
        << args << ": " << r.err;
  }
  for (const std::string& args : kTomlReaders)
    expect_refused(args, "big.toml", dir, ": 2097152 bytes, larger than a TOML file may be (1 MiB)");
}

TEST(InputPolicy, FileNamedWithALetterOfTheMessageIsStillNamed) {
  const fs::path dir = fresh_dir("named_a");
  std::ofstream(dir / "a") << "IMBR";  // truncated: the message "truncated: blob refused" contains an 'a'
  for (const std::string command : {"eval", "blob inspect", "blob to-c"}) {
    const CliRun r = imb(with_input(std::string(command) + " INPUT", "a"), dir);
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_EQ(r.err.rfind("imb " + std::string(command) + ": error: a: ", 0), 0u) << command << ": " << r.err;
  }
}

}  // namespace
