// imb ve linearise BLOB --out OUT (tools/train/ve_linearise.hpp): for every
// registered plant with a linearisation, the written blob's VE, run through
// core's compiled model (what the firmware runs), is the plant's linear model
// s' = A s + B a + c within 1e-5 on random states; the actor, fallback and
// metadata are the base's; the model is the one the LQR fallback stabilises.
// Refusals: a Fixed16 blob, a blob without a VE, a blob of another plant than
// --plant, an unknown --plant, a plant without a linear fallback; nothing is
// written then.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tests/cli/blob_files.hpp"
#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/example_blob.hpp"
#include "tools/plants/lqr_fallback.hpp"
#include "tools/plants/observation_model.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace {
namespace fs = std::filesystem;

using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;
using imb_test::write_blob;

imb::HostBlob read_blob(const std::string& path) { return imb::decode_named_blob(imb::read_file(path), path); }

imb::plants::ObservationModel model_of(const std::string& plant) {
  return imb::plants::visit_plant(plant, []<class P>() { return imb::plants::default_observation_model<P>(); });
}

// The model under the plant's LQR fallback a = w · s, from s0 moved 1e-3 along
// each channel the fallback weighs: the worst distance from s0 after 2000 steps.
double distance_after_fallback(const std::string& plant, const imb::plants::ObservationModel& m) {
  const std::vector<double> w =
      imb::plants::visit_plant(plant, []<class P>() { return imb::plants::default_lqr_fallback_weights<P>(); });
  double worst = 0;
  for (int j = 0; j < m.dim; ++j) {
    if (w[static_cast<std::size_t>(j)] == 0.0) continue;
    std::vector<double> s = m.operating_point;
    s[static_cast<std::size_t>(j)] += 1e-3;
    for (int step = 0; step < 2000; ++step) {
      double u = 0;
      for (int k = 0; k < m.dim; ++k) u += w[static_cast<std::size_t>(k)] * s[static_cast<std::size_t>(k)];
      s = m.next(s, u);
    }
    for (int k = 0; k < m.dim; ++k)
      worst = std::max(worst, std::fabs(s[static_cast<std::size_t>(k)] - m.operating_point[static_cast<std::size_t>(k)]));
  }
  return worst;
}

TEST(VeLinearise, EveryPlantsVeIsItsLinearModelThroughCore) {
  for (const std::string& plant : imb::plants::plant_ids()) {
    SCOPED_TRACE(plant);
    const fs::path dir = fresh_dir("linearise_" + plant);
    const imb::HostBlob example = imb::make_example_blob(1, plant);
    const std::string base = write_blob(dir, "base.imb", example);
    const std::string out = (dir / "linear.imb").string();
    const CliRun r = imb({"ve", "linearise", base, "--out", out}, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;

    const imb::HostBlob lin = read_blob(out);
    EXPECT_EQ(lin.plant_id, example.plant_id);
    EXPECT_EQ(lin.bridge_horizon_steps, example.bridge_horizon_steps);
    EXPECT_NE(lin.provenance.find("+ve linearised"), std::string::npos) << lin.provenance;
    for (imb::Role role : {imb::Role::actor, imb::Role::fallback}) {  // kept bit for bit
      ASSERT_NE(lin.find(role), nullptr);
      ASSERT_EQ(lin.find(role)->layers.size(), example.find(role)->layers.size());
      for (std::size_t k = 0; k < lin.find(role)->layers.size(); ++k) {
        EXPECT_EQ(lin.find(role)->layers[k].weight, example.find(role)->layers[k].weight);
        EXPECT_EQ(lin.find(role)->layers[k].bias, example.find(role)->layers[k].bias);
      }
    }
    const imb::HostNetwork& ve = *lin.find(imb::Role::ve);
    const imb::HostNetwork& old = *example.find(imb::Role::ve);
    ASSERT_EQ(ve.layers.size(), old.layers.size());
    EXPECT_EQ(ve.input_offset, old.input_offset);  // the VE's normalisation is kept
    EXPECT_EQ(ve.output_scale, old.output_scale);

    const imb::plants::ObservationModel m = model_of(plant);
    ASSERT_EQ(m.dim + 1, ve.input_dim());
    EXPECT_LT(distance_after_fallback(plant, m), 1e-9) << "the LQR fallback does not stabilise the model";
    const std::vector<double> rest = m.next(m.operating_point, 0.0);
    for (int k = 0; k < m.dim; ++k) EXPECT_NEAR(rest[static_cast<std::size_t>(k)], m.operating_point[static_cast<std::size_t>(k)], 1e-12);

    // Random states and actions across the VE's normalisation range (offset ± 1/scale).
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    imb::InputRows rows(500);
    for (auto& row : rows)
      for (int i = 0; i < ve.input_dim(); ++i)
        row.push_back(static_cast<float>(ve.input_offset[static_cast<std::size_t>(i)] +
                                         unit(rng) / ve.input_scale[static_cast<std::size_t>(i)]));
    for (auto& row : rows) row.back() = std::clamp(row.back(), -1.0f, 1.0f);  // the applied action
    const imb::InputRows predicted = imb::run_core_network(imb::read_file(out), imb::Role::ve, rows);
    double worst = 0;
    for (std::size_t r2 = 0; r2 < rows.size(); ++r2) {
      const std::vector<double> s(rows[r2].begin(), rows[r2].end() - 1);
      const std::vector<double> expected = m.next(s, rows[r2].back());
      for (int k = 0; k < m.dim; ++k)
        worst = std::max(worst, std::fabs(predicted[r2][static_cast<std::size_t>(k)] - expected[static_cast<std::size_t>(k)]) /
                                    std::max(1.0, std::fabs(expected[static_cast<std::size_t>(k)])));
    }
    EXPECT_LT(worst, 1e-5);
  }
}

TEST(VeLinearise, LineariseAndChooseRefuseAFixedPointBlobABlobWithoutAVeAndWriteNothing) {
  const std::string plant = imb::plants::default_plant_id();
  const fs::path dir = fresh_dir("linearise_refusals");
  const std::string base = write_blob(dir, "base.imb", imb::make_example_blob(1, plant));
  const std::string fixed = (dir / "fixed.imb").string();
  ASSERT_EQ(imb({"blob", "quantize", base, fixed}, dir).exit_code, 0);
  imb::HostBlob no_ve = imb::make_example_blob(1, plant);
  std::erase_if(no_ve.networks, [](const imb::HostNetwork& n) { return n.role == imb::Role::ve; });
  const std::string without = write_blob(dir, "no_ve.imb", no_ve);
  const std::string out = (dir / "out.imb").string();
  struct Case {
    std::string blob, says;
  };
  std::vector<std::pair<std::string, Case>> cases;
  for (const std::string command : {"linearise", "choose"})
    for (const Case& c : {Case{fixed, "not a float32 blob"}, Case{without, "has no VE network"},
                          Case{(dir / "missing.imb").string(), "missing.imb"}})
      cases.emplace_back(command, c);
  for (const auto& [command, c] : cases) {
    SCOPED_TRACE(command + " " + c.blob);
    std::ofstream(out) << "keep";
    const CliRun r = imb({"ve", command, c.blob, "--out", out}, dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind("imb ve " + command + ": error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.blob), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(slurp(out), "keep");
  }
}

TEST(VeLinearise, PlantSemanticsAsEveryBlobCommand) {
  const std::vector<std::string> ids = imb::plants::plant_ids();
  ASSERT_GE(ids.size(), 2u);
  const fs::path dir = fresh_dir("linearise_plant");
  const std::string base = write_blob(dir, "base.imb", imb::make_example_blob(1, ids[0]));
  const std::string out = (dir / "out.imb").string();
  const CliRun other = imb({"ve", "linearise", base, "--out", out, "--plant", ids[1]}, dir);
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find(base + ": blob is for plant '" + ids[0] + "'"), std::string::npos) << other.err;
  const CliRun unknown = imb({"ve", "linearise", base, "--out", out, "--plant", "no-such-plant"}, dir);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown plant 'no-such-plant'"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(imb({"ve", "linearise", base, "--out", out, "--plant", ids[0]}, dir).exit_code, 0);
}

// A plant whose profile says it has no linear fallback has no model to offer.
struct PlantWithoutLinearFallback {
  struct Profile {
    static constexpr bool kHasLinearFallback = false;
  };
  struct Sim {
    struct Params {};
  };
  static constexpr const char* kId = "no-lqr";
};

TEST(VeLinearise, APlantWithoutALinearFallbackIsRefused) {
  try {
    imb::plants::observation_model<PlantWithoutLinearFallback>({});
    FAIL() << "no refusal";
  } catch (const imb::plants::NoLinearModel& e) {
    EXPECT_NE(std::string(e.what()).find("plant 'no-lqr' has no linear fallback"), std::string::npos) << e.what();
  }
}

// imb ve choose: the better of the two predictors at the bridging horizon. An
// untrained VE loses to the linearisation; a blob whose VE already is the
// linearisation ties, and a tie keeps the blob byte for byte.
TEST(VeChoose, PicksTheLowerKStepErrorAndKeepsTheBlobOnATie) {
  const std::string plant = imb::plants::default_plant_id();
  const fs::path dir = fresh_dir("choose");
  const std::string base = write_blob(dir, "base.imb", imb::make_example_blob(1, plant));
  const std::string chosen = (dir / "chosen.imb").string();
  const CliRun r = imb({"ve", "choose", base, "--out", chosen, "--rows", "2000", "--horizon", "5"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("with the linear VE"), std::string::npos) << r.out;
  EXPECT_NE(read_blob(chosen).provenance.find("+ve linearised"), std::string::npos);

  const std::string again = (dir / "again.imb").string();
  const CliRun tie = imb({"ve", "choose", chosen, "--out", again, "--rows", "2000", "--horizon", "5", "--fixed16"}, dir);
  ASSERT_EQ(tie.exit_code, 0) << tie.err;
  EXPECT_NE(tie.out.find("with its own VE"), std::string::npos) << tie.out;
  EXPECT_EQ(slurp(again), slurp(chosen));
}

}  // namespace
