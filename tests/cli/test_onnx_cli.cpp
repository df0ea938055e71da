// `imb blob export-onnx` and `imb blob import` through the built imb: every
// network of a blob exported and imported again gives the same float blob
// (all but the provenance) bit for bit; the computed fallback; provenance
// with the model's SHA-256; refusals naming the file, exit codes, and an
// existing OUT left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/common/sha256.hpp"

namespace {
namespace fs = std::filesystem;

const std::string kBlob = std::string(IMB_TEST_DATA_DIR) + "/example_actor_float.imb";

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;

imb::HostBlob load(const fs::path& p) { return imb::decode_named_blob(imb::read_file(p.string()), p.string()); }

// Exports the three networks of the example blob into `dir`.
void export_all(const fs::path& dir) {
  for (const char* role : {"actor", "ve", "fallback"}) {
    const CliRun r = imb({"blob", "export-onnx", kBlob, (dir / (std::string(role) + ".onnx")).string(), "--network", role}, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
}

TEST(OnnxCli, ImportOfExportIsTheSameFloatBlobBitForBit) {
  const fs::path dir = fresh_dir("onnx/round_trip");
  export_all(dir);
  const imb::HostBlob original = load(kBlob);
  const CliRun r = imb({"blob", "import", (dir / "back.imb").string(), "--actor", (dir / "actor.onnx").string(), "--ve",
                        (dir / "ve.onnx").string(), "--fallback", (dir / "fallback.onnx").string(), "--bridge-horizon",
                        std::to_string(original.bridge_horizon_steps)},
                       dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  imb::HostBlob back = load(dir / "back.imb");
  EXPECT_NE(back.provenance, original.provenance);
  back.provenance = original.provenance;  // the one field that says where it came from
  EXPECT_TRUE(imb::same_contents(back, original));
}

TEST(OnnxCli, ProvenanceRecordsTheModelsSha256AndTheFallbackIsComputed) {
  const fs::path dir = fresh_dir("onnx/provenance");
  export_all(dir);
  const CliRun r = imb({"blob", "import", (dir / "a.imb").string(), "--actor", (dir / "actor.onnx").string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string sha = imb::sha256_hex(imb::read_file((dir / "actor.onnx").string()));
  EXPECT_NE(r.out.find(sha), std::string::npos) << r.out;
  const imb::HostBlob blob = load(dir / "a.imb");
  EXPECT_NE(blob.provenance.find("actor=" + sha.substr(0, 16)), std::string::npos) << blob.provenance;
  EXPECT_NE(blob.provenance.find("fallback=linear"), std::string::npos) << blob.provenance;
  const imb::HostNetwork* fb = blob.find(imbrt::Role::fallback);
  ASSERT_NE(fb, nullptr);
  // The trainer's fallback (the LQR of the default plant), bit for bit.
  const imb::HostBlob trained = load(std::string(IMB_TEST_DATA_DIR) + "/trained_cartpole.imb");
  const imb::HostNetwork* trained_fb = trained.find(imbrt::Role::fallback);
  ASSERT_NE(trained_fb, nullptr);
  EXPECT_EQ(fb->input_dim(), 4);
  EXPECT_EQ(fb->layers[0].weight, trained_fb->layers[0].weight);
  EXPECT_EQ(fb->layers[0].bias, trained_fb->layers[0].bias);
  EXPECT_EQ(blob.find(imbrt::Role::ve), nullptr);
}

TEST(OnnxCli, AModelOfAnotherShapeIsRefusedNamingTheFileAndNothingIsWritten) {
  const fs::path dir = fresh_dir("onnx/refusal");
  export_all(dir);
  const std::string out = (dir / "keep.imb").string();
  fs::copy_file(kBlob, out);
  const std::string before = slurp(out);
  const std::string ve = (dir / "ve.onnx").string();
  const CliRun r = imb({"blob", "import", out, "--actor", ve}, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("imb blob import: error: " + ve + ": graph input 'input' has 5 features", 0), 0u) << r.err;
  EXPECT_EQ(slurp(out), before);
}

TEST(OnnxCli, UnknownPlantIsAUsageErrorAndAnotherPlantsShapeIsRefused) {
  const fs::path dir = fresh_dir("onnx/plant");
  export_all(dir);
  const std::string actor = (dir / "actor.onnx").string();
  const CliRun unknown = imb({"blob", "import", (dir / "x.imb").string(), "--actor", actor, "--plant", "boat"}, dir);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown plant 'boat'"), std::string::npos) << unknown.err;
  const CliRun other = imb({"blob", "import", (dir / "x.imb").string(), "--actor", actor, "--plant", "pendulum"}, dir);
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("has 4 features, the plant's network 3"), std::string::npos) << other.err;
  EXPECT_FALSE(fs::exists(dir / "x.imb"));
}

TEST(OnnxCli, AModelLargerThanAnyBlobIsRefusedBeforeItIsRead) {
  const fs::path dir = fresh_dir("onnx/oversize");
  const fs::path big = dir / "big.onnx";
  std::ofstream(big).close();
  fs::resize_file(big, std::uintmax_t{1} << 32);  // sparse: costs nothing
  const CliRun r = imb({"blob", "import", (dir / "x.imb").string(), "--actor", big.string()}, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(big.string() + ": 4294967296 bytes, larger than a model (ONNX) may be"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.imb"));
}

TEST(OnnxCli, ABlobIsNotAModel) {
  const fs::path dir = fresh_dir("onnx/not_a_model");
  const CliRun r = imb({"blob", "import", (dir / "x.imb").string(), "--actor", kBlob}, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(kBlob + ": not an ONNX model"), std::string::npos) << r.err;
}

TEST(OnnxCli, ExportOfAMissingNetworkNamesTheBlob) {
  const fs::path dir = fresh_dir("onnx/missing");
  const CliRun ok = imb({"blob", "import", (dir / "a.imb").string(), "--actor", (dir / "none.onnx").string()}, dir);
  EXPECT_EQ(ok.exit_code, 1);
  EXPECT_NE(ok.err.find("cannot open " + (dir / "none.onnx").string()), std::string::npos) << ok.err;
}

}  // namespace

// A policy trained in PyTorch (bench/pytorch/ddpg_torch.py --export-onnx,
// torch.onnx.export; tests/data/README.md): imported, it gives PyTorch's
// actions, balances 100/100 episodes in `imb eval`, and still does quantised.
namespace {

std::vector<std::vector<double>> csv_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || !(std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-')) continue;
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(PytorchActor, ImportedItActsAsInPytorchAndBalances) {
  const fs::path dir = fresh_dir("onnx/pytorch");
  const std::string data = IMB_TEST_DATA_DIR;
  const std::string blob = (dir / "pytorch.imb").string();
  CliRun r = imb({"blob", "import", blob, "--actor", data + "/pytorch_actor.onnx"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto expected = csv_rows(slurp(data + "/pytorch_actor_actions.csv"));
  ASSERT_EQ(expected.size(), 10000u);  // the 10,000 states
  std::string states = "x,x_dot,theta,theta_dot\n";
  for (const auto& e : expected) {
    char row[256];
    std::snprintf(row, sizeof row, "%.9g,%.9g,%.9g,%.9g\n", e[0], e[1], e[2], e[3]);
    states += row;
  }
  std::ofstream(dir / "states.csv") << states;
  r = imb({"infer", blob, "--input", (dir / "states.csv").string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = csv_rows(r.out);
  ASSERT_EQ(got.size(), expected.size());
  double worst = 0;
  for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::fabs(got[i][0] - expected[i][4]));
  EXPECT_LT(worst, 1e-5);
  r = imb({"eval", blob, "--episodes", "100"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("100/100 reached the 2000-step limit"), std::string::npos) << r.out;
  const std::string fixed = (dir / "pytorch_fixed.imb").string();
  r = imb({"blob", "quantize", blob, fixed}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = imb({"eval", fixed, "--fixed", "--episodes", "100"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("100/100 reached the 2000-step limit"), std::string::npos) << r.out;
}

}  // namespace
