// Every numeric flag of every `imb` subcommand goes through the one numeric
// parser (docs/cli.md, "Numbers"): a value that is not a number of the
// flag's type and range — nan, inf, -1 for a count, 2^64, 1e23 for an
// integer, empty, "+-1", "1,,2" — is a usage error (exit 2) whose line names
// the flag, before any work starts. The same for `--set KEY=VALUE` (exit 2,
// naming the key) and for a config file (exit 1, naming file and key).
#include "tests/common/quiet_system_headers.hpp"
#include "tests/cli/imb_process.hpp"


namespace {
namespace fs = std::filesystem;

const std::string kBlob = std::string(IMB_TEST_DATA_DIR) + "/trained_cartpole.imb";

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;

std::vector<std::string> words(const std::string& text, const fs::path& dir) {
  std::istringstream in(text);
  std::vector<std::string> w;
  for (std::string s; in >> s;) {
    for (std::size_t at; (at = s.find("DIR")) != std::string::npos;) s.replace(at, 3, dir.string());
    for (std::size_t at; (at = s.find("BLOB")) != std::string::npos;) s.replace(at, 4, kBlob);
    w.push_back(s);
  }
  return w;
}

// One numeric flag: the command and the other arguments it needs (chosen so
// that, were the value accepted, the command would end quickly), and the name
// the error must quote.
struct NumericFlag {
  std::string command;  // "blob quantize"
  std::string flag;     // "--seed"
  std::string rest;     // other arguments (DIR: a scratch folder, BLOB: a trained blob)
  bool real;           // a floating-point flag: 1e23 and 2^64 are numbers there
};

// The name the error quotes: the long one.
std::string label_of(const std::string& flag) { return flag == "-j" ? "--jobs" : flag; }

const std::vector<NumericFlag>& numeric_flags() {
  static const std::vector<NumericFlag> flags{
      {"blob quantize", "--samples", "BLOB DIR/q.imb", false},
      {"blob quantize", "--seed", "BLOB DIR/q.imb", false},
      {"blob quantize", "--headroom-bits", "BLOB DIR/q.imb", false},
      {"blob upgrade", "--format-version", "BLOB DIR/u.imb", false},
      {"blob example", "--seed", "DIR/e.imb", false},
      {"train", "--seed", "--episodes 1 --quiet --set eval.episodes=0 --out DIR/run", false},
      {"train", "--episodes", "--quiet --set eval.episodes=0 --out DIR/run", false},
      {"train", "--max-minutes", "--episodes 1 --quiet --set eval.episodes=0 --out DIR/run", true},
      {"train", "--threads", "--episodes 1 --quiet --set eval.episodes=0 --out DIR/run", false},
      {"eval", "--episodes", "BLOB", false},
      {"eval", "--seed", "--episodes 1 BLOB", false},
      {"eval", "--friction", "--episodes 1 BLOB", true},
      {"sweep", "--seeds", "--status DIR/none", false},
      {"sweep", "--episodes", "--status DIR/none", false},
      {"sweep", "--jobs", "--status DIR/none", false},
      {"sweep", "-j", "--status DIR/none", false},
      {"sweep", "--cpus-per-task", "--status DIR/none", false},
      {"sweep", "--poll", "--status DIR/none", true},
      {"campaign", "--episodes", "--blob BLOB --scenario DIR/none.toml --out DIR/c", false},
      {"campaign", "--steps", "--blob BLOB --scenario DIR/none.toml --out DIR/c", false},
      {"campaign", "--seed", "--blob BLOB --scenario DIR/none.toml --out DIR/c", false},
      {"campaign", "--sweep-lengths", "--blob BLOB --scenario DIR/none.toml --out DIR/c", false},
      {"campaign", "--sweep-episodes", "--blob BLOB --scenario DIR/none.toml --out DIR/c", false},
      {"hil", "--episodes", "--blob BLOB --firmware DIR/none.elf --out DIR/h", false},
      {"hil", "--steps", "--blob BLOB --firmware DIR/none.elf --out DIR/h", false},
      {"hil", "--jobs", "--blob BLOB --firmware DIR/none.elf --out DIR/h", false},
      {"hil", "--seed", "--blob BLOB --firmware DIR/none.elf --out DIR/h", false},
      {"deploy", "--steps", "--target mps2-an386 --firmware DIR/none.elf BLOB", false},
      {"deploy", "--at", "--target mps2-an386 --firmware DIR/none.elf BLOB", false},
      {"blob import", "--bridge-horizon", "DIR/i.imb --actor DIR/none.onnx", false},
      {"ve fit", "--members", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--steps", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--batch", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--block-rows", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--horizon", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--seed", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--heldout", "DIR/none.csv DIR/v.imb --base BLOB", true},
      {"ve fit", "--lr-min", "DIR/none.csv DIR/v.imb --base BLOB", true},
      {"ve fit", "--check-every", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve fit", "--select-horizon", "DIR/none.csv DIR/v.imb --base BLOB", false},
      {"ve log", "--rows", "DIR/none.imb DIR/l.csv", false},
      {"ve log", "--action-noise", "DIR/none.imb DIR/l.csv", true},
      {"ve log", "--noise-steps", "DIR/none.imb DIR/l.csv", true},
      {"ve log", "--sensor-noise", "DIR/none.imb DIR/l.csv", true},
      {"ve log", "--drop", "DIR/none.imb DIR/l.csv", true},
      {"ve log", "--episode-steps", "DIR/none.imb DIR/l.csv", false},
      {"ve log", "--seed", "DIR/none.imb DIR/l.csv", false},
      {"ve choose", "--horizon", "DIR/none.imb --out DIR/c.imb", false},
      {"ve choose", "--rows", "DIR/none.imb --out DIR/c.imb", false},
      {"ve choose", "--seed", "DIR/none.imb --out DIR/c.imb", false},
  };
  return flags;
}

// Not a number of any flag: every one of them must be refused.
const std::vector<std::string> kNeverANumber{"nan", "inf", "-inf", "-1", "", "+-1", "++1", "1,,2", "1x", " 1"};
// Numbers, but no integer flag may take them (no wrap, no saturation).
const std::vector<std::string> kNotAnInteger{"18446744073709551616", "1e23", "1.5", "-0.5", "0x10"};
// Beyond every real flag's range: a double overflows.
const std::vector<std::string> kNotAReal{"1e309", "-1e309"};

TEST(CliNumbers, EveryNumericFlagRefusesBadValuesNamingTheFlag) {
  const fs::path dir = fresh_dir("numbers");
  for (const NumericFlag& f : numeric_flags()) {
    std::vector<std::string> bad = kNeverANumber;
    const auto& more = f.real ? kNotAReal : kNotAnInteger;
    bad.insert(bad.end(), more.begin(), more.end());
    for (const std::string& value : bad) {
      // --flag=VALUE, -jVALUE: a value such as "-inf" is not taken for a flag;
      // an empty value is its own argument ("--flag=" would be no value at all)
      std::vector<std::string> args = words(f.command, dir);
      if (value.empty()) {
        args.push_back(f.flag);
        args.push_back(value);
      } else if (f.flag.rfind("--", 0) == 0) {
        args.push_back(f.flag + "=" + value);
      } else {
        args.push_back(f.flag + value);
      }
      for (const std::string& w : words(f.rest, dir)) args.push_back(w);
      const CliRun r = imb(args, dir);
      const std::string where = "imb " + f.command + " " + f.flag + " '" + value + "': ";
      EXPECT_EQ(r.exit_code, 2) << where << r.err;
      const std::string label = label_of(f.flag);
      EXPECT_NE(r.err.find("for " + label + ": expected"), std::string::npos) << where << r.err;
      EXPECT_EQ(r.err.rfind("imb " + f.command + ": error: ", 0), 0u) << where << r.err;
    }
  }
}

TEST(CliNumbers, EveryNumericFlagHasARow) {
  // The flags of `imb CMD --help` typed INT, UINT or FLOAT: each needs a row above.
  const fs::path dir = fresh_dir("numbers_listed");
  const std::vector<std::string> commands{"blob quantize", "blob upgrade", "blob example", "blob to-c", "blob replace",
                                          "blob inspect", "blob import", "blob export-onnx", "ve fit", "ve log", "ve choose", "infer", "train", "eval", "sweep", "report", "campaign",
                                          "hil", "deploy"};
  std::set<std::string> covered;
  for (const NumericFlag& f : numeric_flags()) covered.insert(f.command + " " + label_of(f.flag));
  const std::regex typed(R"(^\s+(?:-\w,\s*)?(--[\w-]+)(?:,\s*-\w)?\s+(INT|UINT|FLOAT))");
  for (const std::string& c : commands) {
    std::vector<std::string> args = words(c, dir);
    args.push_back("--help");
    const CliRun r = imb(args, dir);
    ASSERT_EQ(r.exit_code, 0) << c;
    std::istringstream help(r.out);
    for (std::string line; std::getline(help, line);) {
      std::smatch m;
      if (std::regex_search(line, m, typed)) {
        EXPECT_TRUE(covered.count(c + " " + m[1].str())) << "imb " << c << " " << m[1] << " has no row: " << line;
      }
    }
  }
}

TEST(CliNumbers, ValidNumbersAreStillAccepted) {
  const fs::path dir = fresh_dir("numbers_valid");
  for (const std::string& args : {
           std::string("eval --episodes 1 --seed +5 --friction 0.1 BLOB"),
           std::string("eval --episodes 1 --seed 18446744073709551615 --friction 1e-3 BLOB"),
           std::string("blob example --seed 18446744073709551615 DIR/e.imb"),
       }) {
    const CliRun r = imb(words(args, dir), dir);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  }
}

// A bad value of a config key: exit 2 naming the key with --set, exit 1
// naming the file and the key in a --config file — before any training.
struct KeyCase {
  std::string set;         // KEY=VALUE for --set
  std::string toml;        // the same value in a config file
  std::string key;         // what the error names
};

TEST(CliNumbers, ConfigKeysRefuseOverflowAndNonFiniteValues) {
  const std::vector<KeyCase> cases{
      {"td3.target_noise=1e39", "[td3]\ntarget_noise = 1e39\n", "td3.target_noise"},
      {"ddpg.updates_per_step=1e300", "[ddpg]\nupdates_per_step = 1e300\n", "ddpg.updates_per_step"},
      {"ddpg.updates_per_step=1e9", "[ddpg]\nupdates_per_step = 1e9\n", "ddpg.updates_per_step"},
      {"obs.scale=[1e39,3,0.2,3.5]", "[obs]\nscale = [1e39, 3, 0.2, 3.5]\n", "obs.scale"},
      {"obs.scale=1,,2,3,4", "[obs]\nscale = [1, 2, 3]\n", "obs.scale"},
      {"export.lqr_q=[-1,-1,-10,-1]", "[export]\nlqr_q = [-1.0, -1.0, -10.0, -1.0]\n", "export.lqr_q"},
      {"export.lqr_q=[0,0,0,0]", "[export]\nlqr_q = [0.0, 0.0, 0.0, 0.0]\n", "export.lqr_q"},
      {"run.seed=4294967306", "[run]\nseed = 4294967306\n", "run.seed"},
      {"ddpg.batch=+-1", "[ddpg]\nbatch = -1\n", "batch"},
      {"ddpg.actor_hidden=32", "[ddpg]\nactor_hidden = [32]\n", "ddpg.actor_hidden"},
      {"ddpg.actor_hidden=[64,,64]", "[ddpg]\nactor_hidden = [64, 64, 64]\n", "ddpg.actor_hidden"},
  };
  const fs::path dir = fresh_dir("numbers_keys");
  const std::string quick = "--episodes 1 --quiet --set eval.episodes=0 --out " + (dir / "run").string();
  for (const KeyCase& c : cases) {
    const CliRun set = imb(words("train --set " + c.set + " " + quick, dir), dir);
    EXPECT_EQ(set.exit_code, 2) << c.set << ": " << set.err;
    EXPECT_NE(set.err.find(c.key), std::string::npos) << c.set << ": " << set.err;
    const fs::path file = dir / "bad.toml";
    std::ofstream(file) << c.toml;
    const CliRun cfg = imb(words("train --config " + file.string() + " " + quick, dir), dir);
    EXPECT_EQ(cfg.exit_code, 1) << c.toml << ": " << cfg.err;
    EXPECT_NE(cfg.err.find(c.key), std::string::npos) << c.toml << ": " << cfg.err;
    EXPECT_NE(cfg.err.find(file.string()), std::string::npos) << c.toml << ": " << cfg.err;
    EXPECT_FALSE(fs::exists(dir / "run" / "final.imb")) << c.set << ": a run was trained";
    fs::remove_all(dir / "run");
  }
}

// The command line alone is wrong: exit 2, before any file is read or run
// started; the message says what is wrong.
TEST(CliNumbers, CommandLineMistakesAreUsageErrors) {
  const fs::path dir = fresh_dir("numbers_usage");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"sweep --episodes 0 --out DIR/s", "--episodes"},
      {"sweep --variants ../x --out DIR/s", "--variants"},
      {"blob to-c BLOB --out DIR/x.h", "--out must not end in .h"},
      {"blob to-c DIR/missing.imb --out DIR/x.h", "--out must not end in .h"},
      {"frobnicate", "unknown subcommand 'frobnicate'; the subcommands are blob, "},
      {"blob frobnicate", "unknown subcommand 'frobnicate'; the subcommands are inspect, "},
  };
  for (const auto& [args, want] : cases) {
    const CliRun r = imb(words(args, dir), dir);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << args << ": " << r.err;
  }
}

// A user's bytes never reach the terminal raw: ESC and friends come out as \xNN.
TEST(CliNumbers, ErrorLinesEscapeControlBytes) {
  const fs::path dir = fresh_dir("numbers_escape");
  std::ofstream(dir / "in.csv") << "0,0,0,0\n\x1b[2J\x1b]0;pwned\x07,0,0,0\n";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"infer", kBlob, "--input", (dir / "in.csv").string()}, "bad value '\\x1B[2J\\x1B]0;pwned\\x07' for column 1"},
      {{"train", "--set", "ddpg.batch=\x1b[2J"}, "bad value '\\x1B[2J' for ddpg.batch"},
      {{"eval", kBlob, "--seed", "1\r\n2"}, "bad value '1\\x0D\\x0A2' for --seed"},
      {{"\x1b[31mred"}, "unknown subcommand '\\x1B[31mred'"},
  };
  for (const auto& [args, want] : cases) {
    const CliRun r = imb(args, dir);
    EXPECT_NE(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  }
}

}  // namespace
