// Every host command that runs, converts or sends a blob for a plant refuses
// a blob for another plant, or for another control period (issue 21, item 2):
// exit 1, the error names the file, the blob's plant and the expected one,
// and no output is written. Every command that reads a blob (eval, campaign,
// hil, deploy, infer, blob quantize / replace / to-c, ve fit / log) selects
// the plant by the blob's plant_id, and `--plant NAME` says which it must be
// (hil takes no --plant: the firmware's HELLO must name the blob's). The blobs are the
// example blobs of each plant (tools/blob/example_blob.hpp), one with only
// its plant_id or its control period changed (re-encoded with a valid CRC).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "tests/cli/blob_files.hpp"
#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/example_blob.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace {
namespace fs = std::filesystem;

const std::string kData = IMB_TEST_DATA_DIR;
const std::string kCartpoleBlob = kData + "/example_actor_float.imb";

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;
using imb_test::write_blob;

// The pendulum's example blob (its shapes, plant_id and period).
std::string pendulum_blob(const fs::path& dir) {
  return write_blob(dir, "pendulum.imb", imb::make_example_blob(1, "pendulum"));
}

// A pendulum CSV of network inputs, for infer.
std::string pendulum_states(const fs::path& dir) {
  const fs::path p = dir / "pendulum_states.csv";
  std::ofstream(p) << "cos_theta,sin_theta,theta_dot\n1,0,0\n0.8,0.6,-1.5\n";
  return p.string();
}

// The cart-pole's example blob with one metadata field changed, re-encoded.
template <class Change>
std::string changed_blob(const fs::path& dir, const std::string& name, Change change) {
  imb::HostBlob blob;
  EXPECT_EQ(imb::decode_blob(imb::read_file(kCartpoleBlob), blob), imbrt::Status::ok);
  change(blob);
  return write_blob(dir, name, blob);
}

// Each command's arguments with BLOB for the refused blob, OTHER for the
// cart-pole blob and DIR for a fresh folder; OUT is a file it must not write.
struct Command {
  std::string name;
  std::vector<std::string> args;
};
const std::vector<Command> kCommands = {
    {"eval", {"eval", "BLOB", "--episodes", "1"}},
    {"campaign", {"campaign", "--blob", "BLOB", "--out", "DIR/OUT", "--episodes", "1"}},
    {"hil", {"hil", "--blob", "BLOB", "--out", "DIR/OUT", "--episodes", "1"}},
    {"deploy", {"deploy", "--target", "mps2-an386", "BLOB"}},
    {"infer", {"infer", "BLOB", "--input", kData + "/example_states.csv"}},
    {"blob quantize", {"blob", "quantize", "BLOB", "DIR/OUT"}},
    {"blob replace (base)", {"blob", "replace", "BLOB", "DIR/OUT", "--from", "OTHER"}},
    {"blob replace (donor)", {"blob", "replace", "OTHER", "DIR/OUT", "--from", "BLOB"}},
    {"blob to-c", {"blob", "to-c", "BLOB", "--out", "DIR/OUT"}},
    {"ve fit", {"ve", "fit", kData + "/example_states.csv", "DIR/OUT", "--base", "BLOB"}},
    {"ve log", {"ve", "log", "BLOB", "DIR/OUT", "--rows", "10"}},
    {"ve linearise", {"ve", "linearise", "BLOB", "--out", "DIR/OUT"}},
    {"ve choose", {"ve", "choose", "BLOB", "--out", "DIR/OUT"}},
};
// The commands that take --plant NAME (the plant the blob must be for).
const std::vector<Command> kPlantCommands = {
    {"eval", {"eval", "BLOB", "--episodes", "1"}},
    {"campaign", {"campaign", "--blob", "BLOB", "--out", "DIR/OUT", "--episodes", "1"}},
    {"infer", {"infer", "BLOB", "--input", kData + "/example_states.csv"}},
    {"blob quantize", {"blob", "quantize", "BLOB", "DIR/OUT"}},
    {"blob replace", {"blob", "replace", "BLOB", "DIR/OUT", "--from", "BLOB"}},
    {"blob to-c", {"blob", "to-c", "BLOB", "--out", "DIR/OUT"}},
    {"deploy", {"deploy", "--target", "mps2-an386", "BLOB"}},
    {"ve fit", {"ve", "fit", kData + "/example_states.csv", "DIR/OUT", "--base", "BLOB"}},
    {"ve log", {"ve", "log", "BLOB", "DIR/OUT", "--rows", "10"}},
    {"ve linearise", {"ve", "linearise", "BLOB", "--out", "DIR/OUT"}},
    {"ve choose", {"ve", "choose", "BLOB", "--out", "DIR/OUT"}},
};
// Every command that reads a blob, but the donor of blob replace (checked
// against its base's plant, not by its own).
std::vector<Command> commands_reading_one_blob() {
  std::vector<Command> out;
  for (const Command& c : kCommands)
    if (c.name != "blob replace (donor)") out.push_back(c);
  return out;
}

std::vector<Command> with_plant(std::vector<Command> commands, const std::string& plant) {
  for (Command& c : commands) {
    c.args.push_back("--plant");
    c.args.push_back(plant);
  }
  return commands;
}

std::vector<std::string> bind(std::vector<std::string> args, const std::string& blob, const fs::path& dir) {
  for (std::string& a : args) {
    if (a == "BLOB") a = blob;
    else if (a == "OTHER") a = kCartpoleBlob;
    else if (a == "DIR/OUT") a = (dir / "OUT").string();
  }
  return args;
}

void expect_every_command_refuses(const std::string& blob, const std::string& why, const fs::path& dir,
                                  const std::vector<Command>& commands = kCommands) {
  for (const Command& c : commands) {
    const fs::path run_dir = dir / ("run-" + std::to_string(&c - commands.data()));
    fs::create_directories(run_dir);
    const CliRun r = imb(bind(c.args, blob, run_dir), run_dir);
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(blob + ": " + why), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << c.name << ": one error line, got " << r.err;
    // hil makes its --out folder before it reads the blob; nothing goes in it.
    const fs::path out = run_dir / "OUT";
    EXPECT_TRUE(!fs::exists(out) || (fs::is_directory(out) && fs::is_empty(out))) << c.name << " wrote its output";
  }
}

// A pendulum blob where a cart-pole one is expected: --plant cartpole, or a
// donor for a cart-pole base. hil (and deploy without --plant) select the
// plant by the blob's plant_id and refuse another plant's firmware
// (tests/hil/hil_plant_test.sh).
TEST(PlantRefusal, EveryCommandRefusesAPendulumBlobWhereACartpoleOneIsExpected) {
  const fs::path dir = fresh_dir("pendulum_for_cartpole");
  const std::string blob = pendulum_blob(dir);
  const std::string why = "blob is for plant 'pendulum', this command runs 'cartpole'";
  expect_every_command_refuses(blob, why, dir / "explicit", with_plant(kPlantCommands, "cartpole"));
  expect_every_command_refuses(blob, why, dir / "default", {kCommands[7]});  // a donor for a cart-pole base
}

// Without --plant, no command falls back to the default plant: a pendulum
// blob runs on the pendulum (issue 21: `imb eval` ran the cart-pole).
TEST(PlantRefusal, WithoutPlantTheBlobsPlantIdSelectsThePlant) {
  const fs::path dir = fresh_dir("blob_selects");
  const std::string blob = kData + "/trained_pendulum.imb";
  const CliRun eval = imb({"eval", blob, "--episodes", "2"}, dir);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("plant pendulum: "), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("2/2 reached the 200-step limit"), std::string::npos) << eval.out;
  // --friction is the cart-pole's: the blob's plant (the pendulum) refuses it.
  const CliRun friction = imb({"eval", blob, "--episodes", "1", "--friction", "0.1"}, dir);
  EXPECT_EQ(friction.exit_code, 2) << friction.err;
  EXPECT_NE(friction.err.find("--friction: plant 'pendulum' has no friction parameter"), std::string::npos)
      << friction.err;
  const CliRun log = imb({"ve", "log", blob, (dir / "log.csv").string(), "--rows", "5", "--plant", "pendulum"}, dir);
  ASSERT_EQ(log.exit_code, 0) << log.err;
  EXPECT_EQ(slurp(dir / "log.csv").rfind("cos_theta,sin_theta,theta_dot,action,", 0), 0u) << slurp(dir / "log.csv");
}

// And the other way: a cart-pole blob where a pendulum one is expected.
TEST(PlantRefusal, EveryCommandRefusesACartpoleBlobWhereAPendulumOneIsExpected) {
  const fs::path dir = fresh_dir("cartpole_for_pendulum");
  const std::string why = "blob is for plant 'cartpole', this command runs 'pendulum'";
  expect_every_command_refuses(kCartpoleBlob, why, dir / "explicit", with_plant(kPlantCommands, "pendulum"));
  // A cart-pole donor for a pendulum base.
  const std::string base = pendulum_blob(dir);
  const CliRun r = imb({"blob", "replace", base, (dir / "OUT").string(), "--from", kCartpoleBlob}, dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(kCartpoleBlob + ": " + why), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "OUT"));
}

TEST(PlantRefusal, EveryCommandRefusesABlobForAnotherControlPeriod) {
  const fs::path dir = fresh_dir("another_period");
  const std::string blob = changed_blob(dir, "fast.imb", [](imb::HostBlob& b) { b.control_period_us = 10000; });
  expect_every_command_refuses(blob, "blob's control period is 10000 us, plant 'cartpole' runs at 20000 us", dir);
  const std::string pendulum = write_blob(dir, "slow.imb", [] {
    imb::HostBlob b = imb::make_example_blob(1, "pendulum");
    b.control_period_us = 20000;
    return b;
  }());
  expect_every_command_refuses(pendulum, "blob's control period is 20000 us, plant 'pendulum' runs at 50000 us",
                               dir / "pendulum", with_plant(kPlantCommands, "pendulum"));
}

// A plant_id no plant is registered for: refused naming the file and the known plants.
TEST(PlantRefusal, ABlobForAnUnregisteredPlantIsRefused) {
  const fs::path dir = fresh_dir("unregistered");
  const std::string blob = changed_blob(dir, "boat.imb", [](imb::HostBlob& b) { b.plant_id = "boat"; });
  expect_every_command_refuses(blob, "blob is for plant 'boat', which is not registered (known plants: cartpole, pendulum)",
                               dir, commands_reading_one_blob());
  // --plant with an unknown name is the command line's mistake: exit 2, before the blob is read.
  const CliRun r = imb({"infer", (dir / "missing.imb").string(), "--plant", "boat"}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--plant: unknown plant 'boat' (known plants: cartpole, pendulum)"), std::string::npos) << r.err;
}

// An unknown plant id is a usage error by its type, reported once where it is
// found (tools/plants/plant_dispatch.hpp): no command catches and converts it.
static_assert(std::is_base_of_v<imb::cli::UsageError, imb::plants::UnknownPlant>);

TEST(PlantRefusal, AnUnknownPlantNamesWhatNamedIt) {
  try {
    imb::plants::known_plant("boat", "--plant");
    FAIL() << "an unknown plant passed";
  } catch (const imb::cli::UsageError& e) {
    EXPECT_STREQ(e.what(), "--plant: unknown plant 'boat' (known plants: cartpole, pendulum)");
  }
  EXPECT_EQ(imb::plants::known_plant("pendulum", "--plant"), "pendulum");
}

// The check refuses only what is another plant: each plant's own blob passes
// the commands that select the plant by the blob, and inspect reads any plant's.
TEST(PlantRefusal, EachPlantsOwnBlobPassesAndInspectReadsAnyPlant) {
  const fs::path dir = fresh_dir("own_plant");
  EXPECT_EQ(imb({"infer", kCartpoleBlob, "--input", kData + "/example_states.csv"}, dir).exit_code, 0);
  EXPECT_EQ(imb({"blob", "to-c", kCartpoleBlob, "--out", (dir / "c.c").string()}, dir).exit_code, 0);
  const std::string blob = pendulum_blob(dir);
  const CliRun infer = imb({"infer", blob, "--input", pendulum_states(dir), "--plant", "pendulum"}, dir);
  EXPECT_EQ(infer.exit_code, 0) << infer.err;
  EXPECT_EQ(infer.out.rfind("action\n", 0), 0u) << infer.out;
  const CliRun ve = imb({"infer", blob, "--network", "ve", "--input", pendulum_states(dir)}, dir);
  EXPECT_EQ(ve.exit_code, 1) << "the VE takes the action too: " << ve.err;
  const CliRun quantize = imb({"blob", "quantize", blob, (dir / "q.imb").string()}, dir);
  EXPECT_EQ(quantize.exit_code, 0) << quantize.err;
  const CliRun fixed = imb({"eval", (dir / "q.imb").string(), "--plant", "pendulum", "--fixed", "--episodes", "1"}, dir);
  EXPECT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_EQ(imb({"blob", "replace", blob, (dir / "r.imb").string(), "--from", (dir / "q.imb").string()}, dir).exit_code,
            1) << "another number type";
  EXPECT_EQ(imb({"blob", "replace", blob, (dir / "r.imb").string(), "--from", blob}, dir).exit_code, 0);
  EXPECT_EQ(imb({"blob", "to-c", blob, "--out", (dir / "p.c").string()}, dir).exit_code, 0);
  const CliRun campaign = imb({"campaign", "--blob", blob, "--episodes", "1", "--steps", "320", "--sweep-lengths", "5",
                               "--strategy", "ve-bridging", "--out", (dir / "campaign").string()},
                              dir);
  EXPECT_EQ(campaign.exit_code, 0) << campaign.err;
  EXPECT_NE(slurp(dir / "campaign" / "campaign.md").find("- plant: `pendulum`"), std::string::npos);
  EXPECT_NE(slurp(dir / "campaign" / "campaign.csv").find("\nblackout_020,ve-bridging,"), std::string::npos)
      << "the pendulum's default set (core/plants/pendulum/scenarios)";
  EXPECT_EQ(imb({"blob", "inspect", changed_blob(dir, "boat.imb", [](imb::HostBlob& b) { b.plant_id = "boat"; })}, dir)
                .exit_code,
            0);
}

}  // namespace
