// Every `imb` subcommand holds to docs/cli.md: exit 2 for a bad flag, a bad
// value or a missing argument, exit 1 for a missing or refused input file
// (and the error line names the file), help texts capitalised one way.
// The list of subcommands comes from `imb --help`, so a new command without
// an entry here fails the test.
#include "tests/common/quiet_system_headers.hpp"
#include "tests/cli/imb_process.hpp"


namespace {
namespace fs = std::filesystem;

const std::string kFloatBlob = std::string(IMB_TEST_DATA_DIR) + "/example_actor_float.imb";

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;

std::vector<std::string> words(const std::string& command) {
  std::istringstream in(command);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The names under "Subcommands:" in a CLI11 help text.
std::set<std::string> listed_subcommands(const std::string& help) {
  std::set<std::string> names;
  std::istringstream in(help);
  bool in_section = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_section = true;
    } else if (in_section && line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] != ' ') {
      names.insert(line.substr(2, line.find(' ', 2) - 2));
    } else if (in_section && !line.empty() && line[0] != ' ') {
      in_section = false;
    }
  }
  return names;
}

// One subcommand's cases. Arguments are relative to a scratch folder DIR and
// use the tokens BLOB (a valid blob) and MISSING (DIR/missing-<n>, absent).
struct CommandCase {
  std::string command;      // "blob inspect"
  std::string valid_args;   // the required arguments, valid (BLOB, DIR/…)
  std::string bad_value;    // a flag value the command refuses
  std::string missing_file; // an input (or output folder) that does not exist: MISSING
};

const std::vector<CommandCase>& command_cases() {
  static const std::vector<CommandCase> cases{
      {"blob inspect", "BLOB", "--json=maybe BLOB", "MISSING"},
      {"blob quantize", "BLOB DIR/q.imb", "--samples many BLOB DIR/q.imb", "MISSING DIR/q.imb"},
      {"blob to-c", "BLOB", "--name 9x BLOB", "MISSING"},
      {"blob upgrade", "BLOB DIR/u.imb", "--format-version 3 BLOB DIR/u.imb", "MISSING DIR/u.imb"},
      {"blob replace", "BLOB DIR/r.imb --from BLOB", "BLOB DIR/r.imb --network critic --from BLOB", "BLOB DIR/r.imb --from MISSING"},
      {"blob example", "DIR/e.imb", "--seed minus-one DIR/e.imb", "MISSING/e.imb"},
      {"blob sign", "BLOB DIR/s.imb --security-version 1 --key DIR/k.key", "--security-version -1 BLOB DIR/s.imb",
       "MISSING DIR/s.imb --security-version 1 --key MISSING"},
      {"blob verify", "BLOB --key DIR/k.key.pub", "--min-version some BLOB", "MISSING --key MISSING"},
      {"key new", "DIR/k.key", "DIR/k.key --public", "MISSING/k.key"},
      {"blob import", "DIR/i.imb --actor BLOB", "--bridge-horizon -1 DIR/i.imb --actor BLOB", "DIR/i.imb --actor MISSING"},
      {"blob export-onnx", "BLOB DIR/e.onnx", "--network critic BLOB DIR/e.onnx", "MISSING DIR/e.onnx"},
      {"ve fit", "BLOB DIR/v.imb --base BLOB", "--members 0 BLOB DIR/v.imb --base BLOB", "MISSING DIR/v.imb --base BLOB"},
      {"ve log", "BLOB DIR/l.csv --rows 10", "--rows 0 BLOB DIR/l.csv", "MISSING DIR/l.csv"},
      {"ve linearise", "BLOB --out DIR/z.imb", "--plant no-such-plant BLOB --out DIR/z.imb", "MISSING --out DIR/z.imb"},
      {"ve choose", "BLOB --out DIR/c.imb", "--rows 0 BLOB --out DIR/c.imb", "MISSING --out DIR/c.imb"},
      {"infer", "BLOB", "--network critic BLOB", "MISSING"},
      {"train", "--out DIR/run", "--episodes some --out DIR/run", "--config MISSING --out DIR/run"},
      {"eval", "BLOB", "--episodes some BLOB", "MISSING"},
      {"sweep", "--out DIR/sweep", "--episodes some --out DIR/sweep", "--config MISSING --out DIR/sweep"},
      {"report", "DIR", "DIR --title", "MISSING"},
      {"campaign", "--blob BLOB --out DIR/c", "--episodes some --blob BLOB --out DIR/c", "--blob MISSING --out DIR/c"},
      {"hil", "--blob BLOB --out DIR/h", "--episodes some --blob BLOB --out DIR/h", "--blob MISSING --out DIR/h"},
      {"deploy", "--target mps2-an386 BLOB", "--target mps2-an999 BLOB", "--target mps2-an386 MISSING"},
  };
  return cases;
}

std::vector<std::string> expand(const std::string& args, const fs::path& dir, const std::string& missing) {
  std::vector<std::string> out;
  for (std::string w : words(args)) {
    for (const auto& [token, value] : std::map<std::string, std::string>{
             {"MISSING", missing}, {"BLOB", kFloatBlob}, {"DIR", dir.string()}}) {
      for (std::size_t at; (at = w.find(token)) != std::string::npos;) w.replace(at, token.size(), value);
    }
    out.push_back(w);
  }
  return out;
}

std::string prefix_of(const std::string& command) { return "imb " + command + ": error: "; }

// The first "imb <command>: error: …" line of stderr (progress lines may come first), or "".
std::string error_line(const std::string& err, const std::string& command) {
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix_of(command), 0) == 0) return line;
  return "";
}

TEST(CliConvention, EveryListedSubcommandHasCases) {
  const fs::path dir = fresh_dir("listed");
  std::set<std::string> listed;
  for (const std::string& top : listed_subcommands(imb({"--help"}, dir).out)) {
    const std::set<std::string> nested = listed_subcommands(imb({top, "--help"}, dir).out);
    if (nested.empty()) listed.insert(top);
    for (const std::string& sub : nested) listed.insert(top + " " + sub);
  }
  std::set<std::string> covered;
  for (const CommandCase& c : command_cases()) covered.insert(c.command);
  EXPECT_FALSE(listed.empty());
  EXPECT_EQ(listed, covered) << "every subcommand `imb --help` lists needs a row in command_cases()";
}

TEST(CliConvention, NoSubcommandOrAnUnknownOneIsAUsageError) {
  const fs::path dir = fresh_dir("no_subcommand");
  const CliRun none = imb({}, dir);
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_EQ(none.err.rfind("imb: error: ", 0), 0u) << none.err;
  const CliRun unknown = imb({"frobnicate"}, dir);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
  const CliRun help = imb({"--help"}, dir);
  EXPECT_EQ(help.exit_code, 0) << help.err;
}

TEST(CliConvention, BadFlagIsAUsageErrorNamingTheFlag) {
  for (const CommandCase& c : command_cases()) {
    const fs::path dir = fresh_dir("bad_flag");
    const CliRun r = imb(concat(words(c.command), expand("--no-such-flag " + c.valid_args, dir, "")), dir);
    EXPECT_EQ(r.exit_code, 2) << c.command << ": " << r.err;
    EXPECT_EQ(r.err.rfind(prefix_of(c.command), 0), 0u) << c.command << ": " << r.err;
    EXPECT_NE(r.err.find("--no-such-flag"), std::string::npos) << c.command << ": " << r.err;
  }
}

TEST(CliConvention, BadValueIsAUsageError) {
  for (const CommandCase& c : command_cases()) {
    const fs::path dir = fresh_dir("bad_value");
    const CliRun r = imb(concat(words(c.command), expand(c.bad_value, dir, "")), dir);
    EXPECT_EQ(r.exit_code, 2) << c.command << ": " << r.err;
    EXPECT_EQ(r.err.rfind(prefix_of(c.command), 0), 0u) << c.command << ": " << r.err;
  }
}

TEST(CliConvention, MissingRequiredArgumentIsAUsageError) {
  for (const CommandCase& c : command_cases()) {
    if (c.command == "train" || c.command == "sweep") continue;  // nothing is required: defaults run
    if (c.command == "key new") continue;  // nothing is required: the default key (never run here: it is the user's)
    const fs::path dir = fresh_dir("missing_argument");
    const CliRun r = imb(words(c.command), dir);
    EXPECT_EQ(r.exit_code, 2) << c.command << ": " << r.err;
    EXPECT_EQ(r.err.rfind(prefix_of(c.command), 0), 0u) << c.command << ": " << r.err;
  }
}

TEST(CliConvention, MissingFileFailsTheWorkAndIsNamed) {
  int n = 0;
  for (const CommandCase& c : command_cases()) {
    const fs::path dir = fresh_dir("missing_file");
    const std::string missing = (dir / ("missing-" + std::to_string(++n))).string();
    const CliRun r = imb(concat(words(c.command), expand(c.missing_file, dir, missing)), dir);
    EXPECT_EQ(r.exit_code, 1) << c.command << ": " << r.err;
    EXPECT_NE(error_line(r.err, c.command).find(missing), std::string::npos)
        << c.command << " does not name " << missing << ": " << r.err;
  }
}

TEST(CliConvention, RefusedBlobIsAFailureNamingTheFile) {
  const fs::path dir = fresh_dir("refused_blob");
  std::string bytes = slurp(kFloatBlob);
  bytes[0] = 'X';  // bad_magic
  const fs::path bad = dir / "bad-magic.imb";
  std::ofstream(bad, std::ios::binary) << bytes;
  const std::string states = std::string(IMB_TEST_DATA_DIR) + "/example_states.csv";
  for (const std::string command : {"eval", "infer", "blob inspect", "blob to-c"}) {
    std::vector<std::string> args = concat(words(command), {bad.string()});
    if (command == "infer") args = concat(args, {"--input", states});  // rows to run, so the blob is what fails
    const CliRun r = imb(args, dir);
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_EQ(r.err.rfind(prefix_of(command) + bad.string(), 0), 0u) << command << ": " << r.err;
    EXPECT_NE(r.err.find("bad_magic"), std::string::npos) << command << ": " << r.err;
  }
}

// CLI11 help: "  NAME [TYPE]   Description", descriptions aligned in a column.
TEST(CliConvention, HelpTextsAreCapitalisedAndShowNoFlagInternals) {
  std::vector<std::string> commands{""};
  for (const CommandCase& c : command_cases()) commands.push_back(c.command);
  commands.push_back("blob");
  const std::regex entry("^  (\\S.*?)\\s{2,}(\\S.*)$");
  for (const std::string& command : commands) {
    const fs::path dir = fresh_dir("help");
    const CliRun r = imb(concat(words(command), {"--help"}), dir);
    ASSERT_EQ(r.exit_code, 0) << command << ": " << r.err;
    std::istringstream in(r.out);
    int entries = 0;
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (!std::regex_match(line, m, entry)) continue;
      ++entries;
      const char first = m[2].str()[0];
      EXPECT_FALSE(std::islower(static_cast<unsigned char>(first))) << "imb " << command << " --help: " << line;
      EXPECT_EQ(m[1].str().find("{false}"), std::string::npos) << "imb " << command << " --help: " << line;
    }
    EXPECT_GT(entries, 0) << command;
  }
}

}  // namespace
