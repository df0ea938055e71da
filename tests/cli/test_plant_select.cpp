// Selecting the plant (`--plant NAME`, tools/plants/): an unknown name is a
// usage error naming the known plants (exit 2); a blob of one plant is
// refused by a command run for the other, both ways (exit 1, naming the
// file and both plants); keys and flags another plant does not have are
// refused; a pendulum blob trains and evaluates end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/cli/imb_process.hpp"

namespace {
namespace fs = std::filesystem;

const std::string kData = IMB_TEST_DATA_DIR;
const std::string kCartpoleBlob = kData + "/example_actor_float.imb";
const std::string kKnown = "(known plants: cartpole, pendulum)";

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;

void expect_usage_error(const CliRun& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

TEST(PlantSelect, AnUnknownPlantIsAUsageErrorNamingTheKnownOnes) {
  const fs::path dir = fresh_dir("unknown_plant");
  expect_usage_error(imb({"eval", kCartpoleBlob, "--plant", "acrobot"}, dir),
                     "imb eval: error: --plant: unknown plant 'acrobot' " + kKnown);
  expect_usage_error(imb({"train", "--plant", "acrobot", "--out", (dir / "run").string()}, dir),
                     "imb train: error: --plant: unknown plant 'acrobot' " + kKnown);
  expect_usage_error(imb({"train", "--set", "plant.id=acrobot", "--out", (dir / "run").string()}, dir),
                     "--set plant.id: unknown plant 'acrobot' " + kKnown);
  expect_usage_error(imb({"sweep", "--plant", "acrobot", "--out", (dir / "sweep").string()}, dir),
                     "imb sweep: error: --plant: unknown plant 'acrobot' " + kKnown);
  EXPECT_FALSE(fs::exists(dir / "run"));
}

// Every command that takes --plant: an unknown name is the command line's
// mistake, one convention (tools/common/cli_error.hpp): exit 2, one error
// line naming the option and the known plants, found before any file is read
// (BLOB does not exist) and with nothing written.
TEST(PlantSelect, EveryPlantTakingCommandRefusesAnUnknownPlantAlike) {
  const fs::path dir = fresh_dir("nosuch_plant");
  const std::string blob = (dir / "missing.imb").string();
  const std::string states = kData + "/example_states.csv";
  const std::vector<std::vector<std::string>> commands = {
      {"eval", blob},
      {"train", "--out", "OUT"},
      {"sweep", "--out", "OUT"},
      {"campaign", "--blob", blob, "--out", "OUT"},
      {"infer", blob, "--input", states},
      {"blob", "quantize", blob, "OUT"},
      {"blob", "to-c", blob, "--out", "OUT"},
      {"blob", "replace", blob, "OUT", "--from", blob},
      {"blob", "example", "OUT"},
      {"blob", "import", "OUT", "--actor", kData + "/pytorch_actor.onnx"},
      {"deploy", "--target", "mps2-an386", blob},
      {"deploy", "--target", "mps2-an386", "--rollback"},
      {"ve", "fit", states, "OUT", "--base", blob},
      {"ve", "log", blob, "OUT"},
  };
  for (std::size_t i = 0; i < commands.size(); ++i) {
    std::vector<std::string> args = commands[i];
    const fs::path run = dir / std::to_string(i);
    fs::create_directories(run);
    for (std::string& a : args)
      if (a == "OUT") a = (run / "out").string();
    args.insert(args.end(), {"--plant", "nosuch"});
    const std::string name = args[0] == "blob" || args[0] == "ve" ? args[0] + " " + args[1] : args[0];
    const fs::path capture = dir / ("capture-" + std::to_string(i));  // stdout.txt, stderr.txt
    fs::create_directories(capture);
    const CliRun r = imb(args, capture);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_EQ(r.err, "imb " + name + ": error: --plant: unknown plant 'nosuch' " + kKnown + "\n") << name;
    EXPECT_TRUE(fs::is_empty(run)) << name << " wrote something";
  }
}

// An existing sweep folder's runs are of its plant (sweep.json): --plant
// must name it (exit 1 naming the file and both plants), and without --plant
// the sweep goes on with it instead of the default plant.
TEST(PlantSelect, AnExistingSweepFolderKeepsItsPlant) {
  const fs::path dir = fresh_dir("sweep_plant");
  const fs::path out = dir / "sweep";
  fs::create_directories(out);
  std::ofstream(out / "sweep.json") << "{\"format\": 1, \"imb\": \"" << IMB_EXECUTABLE
                                    << "\", \"episodes\": 1, \"config\": \"\", "
                                       "\"sets\": [\"plant.id=pendulum\", \"eval.episodes=2\"], \"runs\": [], "
                                       "\"slurm_jobs\": []}\n";
  const std::vector<std::string> sweep = {"sweep",     "--out",   out.string(), "--episodes", "1",  "--variants",
                                          "ddpg",      "--seeds", "1",          "--set",      "eval.episodes=2",
                                          "--no-report", "-j",    "1"};
  std::vector<std::string> other = sweep;
  other.insert(other.end(), {"--plant", "cartpole"});
  const CliRun refused = imb(other, dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  EXPECT_NE(refused.err.find((out / "sweep.json").string() + ": sweep is for plant 'pendulum', this command runs "
                                                             "'cartpole'"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(out / "ddpg-s1"));
  const CliRun resumed = imb(sweep, dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(imb_test::slurp(out / "ddpg-s1" / "config.toml").find("[plant]\nid = \"pendulum\""), std::string::npos);
}

TEST(PlantSelect, KeysAndFlagsOfAnotherPlantAreRefused) {
  const fs::path dir = fresh_dir("other_keys");
  const std::string out = (dir / "run").string();
  expect_usage_error(imb({"train", "--plant", "pendulum", "--set", "reward.theta_weight=1", "--out", out}, dir),
                     "reward.theta_weight, reward.x_weight: plant 'pendulum' takes no reward shaping");
  expect_usage_error(imb({"train", "--plant", "pendulum", "--set", "plant.friction=0.1", "--out", out}, dir),
                     "plant.friction: plant 'pendulum' has no friction parameter");
  expect_usage_error(imb({"train", "--plant", "pendulum", "--set", "obs.scale=[1, 1, 1, 1]", "--out", out}, dir),
                     "for obs.scale: expected a list of 3 numbers (one per channel of plant 'pendulum')");
  expect_usage_error(imb({"train", "--plant", "pendulum", "--set", "export.lqr_q=[1, 1, 10, 1]", "--out", out}, dir),
                     "for export.lqr_q: expected a list of 2 numbers (one per LQR coordinate of plant 'pendulum')");
  expect_usage_error(imb({"eval", kCartpoleBlob, "--plant", "pendulum", "--friction", "0.1"}, dir),
                     "--friction: plant 'pendulum' has no friction parameter");
  EXPECT_FALSE(fs::exists(out));
}

// One tiny pendulum run (one episode, no updates yet): its blob is the
// pendulum's, evaluates on the pendulum and is refused on the cart-pole;
// the cart-pole's blob is refused on the pendulum.
TEST(PlantSelect, PendulumBlobsTrainEvaluateAndAreRefusedByTheOtherPlant) {
  const fs::path dir = fresh_dir("pendulum_blob");
  const std::string run = (dir / "run").string();
  const CliRun t = imb({"train", "--plant", "pendulum", "--variant", "ddpg", "--episodes", "1", "--quiet", "--set",
                        "eval.episodes=2", "--out", run},
                       dir);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("on the plant (pendulum)"), std::string::npos) << t.err;
  const std::string blob = run + "/final.imb";

  const CliRun e = imb({"eval", blob, "--plant", "pendulum", "--episodes", "2"}, dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("2/2 reached the 200-step limit"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("plant pendulum: "), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("episodes survived"), std::string::npos) << e.out;

  const CliRun on_cartpole = imb({"eval", blob, "--plant", "cartpole", "--episodes", "1"}, dir);
  EXPECT_EQ(on_cartpole.exit_code, 1) << on_cartpole.err;
  EXPECT_NE(on_cartpole.err.find(blob + ": blob is for plant 'pendulum', this command runs 'cartpole'"),
            std::string::npos)
      << on_cartpole.err;

  const CliRun on_pendulum = imb({"eval", kCartpoleBlob, "--plant", "pendulum", "--episodes", "1"}, dir);
  EXPECT_EQ(on_pendulum.exit_code, 1) << on_pendulum.err;
  EXPECT_NE(on_pendulum.err.find(kCartpoleBlob + ": blob is for plant 'cartpole', this command runs 'pendulum'"),
            std::string::npos)
      << on_pendulum.err;
}

}  // namespace
