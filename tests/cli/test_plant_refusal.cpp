// Every host command that runs, converts or sends a blob for a plant refuses
// a blob for another plant, or for another control period (issue 21, item 2):
// exit 1, the error names the file, the blob's plant and the command's, and
// no output is written. The refused blobs are the example blob with only its
// plant_id or its control period changed (re-encoded with a valid CRC).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"


namespace {
namespace fs = std::filesystem;

const std::string kData = IMB_TEST_DATA_DIR;
const std::string kCartpoleBlob = kData + "/example_actor_float.imb";

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;


// The example blob with one metadata field changed, re-encoded.
template <class Change>
std::string changed_blob(const fs::path& dir, const std::string& name, Change change) {
  imb::HostBlob blob;
  EXPECT_EQ(imb::decode_blob(imb::read_file(kCartpoleBlob), blob), imbrt::Status::ok);
  change(blob);
  const std::string path = (dir / name).string();
  imb::write_file(path, imb::encode_blob(blob));
  return path;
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
};

std::vector<std::string> bind(std::vector<std::string> args, const std::string& blob, const fs::path& dir) {
  for (std::string& a : args) {
    if (a == "BLOB") a = blob;
    else if (a == "OTHER") a = kCartpoleBlob;
    else if (a == "DIR/OUT") a = (dir / "OUT").string();
  }
  return args;
}

// hil and deploy select the plant by the blob's plant_id (tests/hil/
// hil_plant_test.sh): this blob, "pendulum" at the cart-pole's period, is
// refused for its period there, not for another plant.
bool selects_plant_by_blob(const Command& c) { return c.name == "hil" || c.name == "deploy"; }

void expect_every_command_refuses(const std::string& blob, const std::string& why, const fs::path& dir,
                                  bool another_plant = false) {
  for (const Command& c : kCommands) {
    if (another_plant && selects_plant_by_blob(c)) continue;
    const fs::path run_dir = dir / ("run-" + std::to_string(&c - kCommands.data()));
    fs::create_directories(run_dir);
    const CliRun r = imb(bind(c.args, blob, run_dir), run_dir);
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(blob + ": " + why), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << c.name << ": one error line, got " << r.err;
    // campaign and hil make their --out folder before they read the blob; nothing goes in it.
    const fs::path out = run_dir / "OUT";
    EXPECT_TRUE(!fs::exists(out) || (fs::is_directory(out) && fs::is_empty(out))) << c.name << " wrote its output";
  }
}

TEST(PlantRefusal, EveryCommandRefusesABlobForAnotherPlant) {
  const fs::path dir = fresh_dir("another_plant");
  const std::string blob = changed_blob(dir, "pendulum.imb", [](imb::HostBlob& b) { b.plant_id = "pendulum"; });
  expect_every_command_refuses(blob, "blob is for plant 'pendulum', this command runs 'cartpole'", dir, true);
}

TEST(PlantRefusal, EveryCommandRefusesABlobForAnotherControlPeriod) {
  const fs::path dir = fresh_dir("another_period");
  const std::string blob = changed_blob(dir, "fast.imb", [](imb::HostBlob& b) { b.control_period_us = 10000; });
  expect_every_command_refuses(blob, "blob's control period is 10000 us, plant 'cartpole' runs at 20000 us", dir);
}

// The check refuses only what is another plant: the cart-pole's own blob
// passes, and inspect still reads any plant's blob.
TEST(PlantRefusal, TheCommandsOwnPlantPassesAndInspectReadsAnyPlant) {
  const fs::path dir = fresh_dir("own_plant");
  EXPECT_EQ(imb({"infer", kCartpoleBlob, "--input", kData + "/example_states.csv"}, dir).exit_code, 0);
  EXPECT_EQ(imb({"blob", "to-c", kCartpoleBlob, "--out", (dir / "c.c").string()}, dir).exit_code, 0);
  const std::string blob = changed_blob(dir, "pendulum.imb", [](imb::HostBlob& b) { b.plant_id = "pendulum"; });
  EXPECT_EQ(imb({"blob", "inspect", blob}, dir).exit_code, 0);
}

}  // namespace
