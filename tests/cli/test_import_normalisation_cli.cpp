// `imb blob import --normalisation N.toml` through the built imb: offsets and
// scales the model does not carry come from a small TOML, land in the blob
// and its provenance; a step the model already has, a wrong count, an
// unknown table or key, a non-number and a zero scale are refused naming the
// file, the line and the key, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"

namespace {
namespace fs = std::filesystem;
using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;

// The PyTorch actor scales its input (a Mul node) but subtracts no offset and has no output step.
const std::string kActor = std::string(IMB_TEST_DATA_DIR) + "/pytorch_actor.onnx";

CliRun import_with(const fs::path& dir, const std::string& toml, const std::string& out = "out.imb") {
  std::ofstream(dir / "n.toml") << toml;
  return imb({"blob", "import", (dir / out).string(), "--actor", kActor, "--plant", "cartpole", "--normalisation",
              (dir / "n.toml").string()},
             dir);
}

TEST(ImportNormalisation, OffsetsAndOutputScaleFromTheTomlLandInTheBlob) {
  const fs::path dir = fresh_dir("import_norm/ok");
  const CliRun r = import_with(dir,
                               "# the logger's zero point\n[actor]\ninput_offset = [0.25, 0, -0.01, 0]\n"
                               "output_scale = [0.5]\noutput_offset = [0.125]\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const imb::HostBlob blob = imb::decode_named_blob(imb::read_file((dir / "out.imb").string()), "out.imb");
  const imb::HostNetwork* actor = blob.find(imbrt::Role::actor);
  ASSERT_NE(actor, nullptr);
  EXPECT_EQ(actor->input_offset, (std::vector<float>{0.25f, 0.0f, -0.01f, 0.0f}));
  EXPECT_EQ(actor->output_scale, std::vector<float>{0.5f});
  EXPECT_EQ(actor->output_offset, std::vector<float>{0.125f});
  EXPECT_NE(actor->input_scale, (std::vector<float>{1, 1, 1, 1}));  // the model's own Mul is kept
  EXPECT_NE(blob.provenance.find(" norm="), std::string::npos) << blob.provenance;
}

struct Refusal {
  const char* toml;
  const char* message;  // after "n.toml "
};

TEST(ImportNormalisation, BadFilesAreRefusedNamingLineAndKey) {
  const Refusal cases[] = {
      {"[actor]\ninput_scale = [1, 1, 1, 1]\n", "line 2: actor.input_scale: the actor's model already has this step"},
      {"[actor]\n\ninput_offset = [0, 0, 0]\n", "line 3: actor.input_offset: 3 values, the actor has 4 inputs"},
      {"[actor]\ninput_offset = [0, \"a\", 0, 0]\n",
       "line 2: actor.input_offset[1]: expected a finite number in the range of a float"},
      {"[actor]\ninput_offset = [0, 0, 0, 1e39]\n",
       "line 2: actor.input_offset[3]: expected a finite number in the range of a float"},
      {"[actor]\noutput_scale = [0]\n", "line 2: actor.output_scale[0]: a scale must not be 0"},
      {"[actor]\ninput_ofset = [0, 0, 0, 0]\n", "line 2: actor.input_ofset: unknown key"},
      {"[actr]\ninput_offset = [0, 0, 0, 0]\n", "line 1: actr: unknown table 'actr' (actor, ve, fallback)"},
      {"[ve]\ninput_offset = [0, 0, 0, 0, 0]\n", "line 1: ve: no ve model was imported"},
      {"[actor]\ninput_offset = 0\n", "line 2: actor.input_offset: expected an array of numbers, one per channel"},
  };
  for (const Refusal& c : cases) {
    const fs::path dir = fresh_dir("import_norm/bad");
    const CliRun r = import_with(dir, c.toml);
    EXPECT_EQ(r.exit_code, 1) << c.toml;
    EXPECT_NE(r.err.find("imb blob import: error: " + (dir / "n.toml").string() + " " + c.message), std::string::npos)
        << c.toml << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.imb")) << c.toml;
  }
}

TEST(ImportNormalisation, ATomlSyntaxErrorNamesItsLine) {
  const fs::path dir = fresh_dir("import_norm/syntax");
  const CliRun r = import_with(dir, "[actor]\ninput_offset = [0, 0,\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((dir / "n.toml").string() + ": line "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.imb"));
}

}  // namespace
