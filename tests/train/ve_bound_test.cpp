// The calibrated VE bound of an exported blob (tools/train/ve_bound.hpp):
// the quantile of the blob's own VE error on held-out transitions, and the
// trainer writing it into every blob of an ensemble run and into no other.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tests/train/train_test_util.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/train_run.hpp"
#include "tools/train/trainer.hpp"
#include "tools/train/ve_bound.hpp"

namespace {

constexpr int kObsDim = 4;  // the cart-pole's channels


using namespace imb::train;
namespace fs = std::filesystem;

TrainConfig tiny_config(const std::string& variant) {
  TrainConfig c = small_test_run(variant, 4, 12);
  c.record_wall_time = false;
  c.ve_train_steps = 10;
  c.batch = 64;
  c.max_updates_per_episode = 20;
  c.min_updates_per_episode = 5;
  c.final_eval.episodes = 1;
  return c;
}

TEST(VeBound, IsTheQuantileOfTheBlobsOwnVeError) {
  Trainer t(tiny_config("imb"));
  const ExportInputs in = current_export_inputs(t);
  const auto bytes = imb::encode_blob(make_plant_blob(in, plant_facts(t.config())));
  // 1000 transitions whose next state is the VE's own prediction plus a known
  // error of +-(i + 1) · step[k] on dimension k.
  constexpr int n = 1000;
  imb::InputRows rows;
  for (int i = 0; i < n; ++i)
    rows.push_back({0.01f * static_cast<float>(i % 7), 0.0f, -0.001f * static_cast<float>(i % 5), 0.1f, 0.5f});
  const imb::InputRows pred = imb::run_core_network(bytes, imb::Role::ve, rows);
  ReplayBuffer buf(n, kObsDim);
  const double step[kObsDim] = {1e-5, 2e-5, 3e-6, 5e-4};
  for (int i = 0; i < n; ++i) {
    Transition tr{};
    for (int k = 0; k < kObsDim; ++k) {
      tr.obs[k] = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      const double sign = (i % 2) ? 1.0 : -1.0;
      tr.next_obs[k] = static_cast<float>(pred[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] +
                                          sign * (i + 1) * step[k]);
    }
    tr.action = 0.5f;
    buf.add(tr);
  }
  const std::vector<float> bound = measure_ve_bound(bytes, buf);
  ASSERT_EQ(bound.size(), static_cast<std::size_t>(kObsDim));
  for (int k = 0; k < kObsDim; ++k) {
    // p99.9 of 1000 errors (i + 1) · step: the 999th smallest, 999 · step (float rounding of s' aside).
    EXPECT_NEAR(bound[static_cast<std::size_t>(k)], 999 * step[k], 1e-6 + 1e-3 * 999 * step[k]) << k;
    EXPECT_LT(bound[static_cast<std::size_t>(k)], 1000 * step[k]) << k;
  }
  EXPECT_TRUE(measure_ve_bound(bytes, ReplayBuffer(4, kObsDim)).empty());  // nothing held out: no bound
}

struct RunBlobs {
  imb::HostBlob final_blob, best_blob;
  nlohmann::json summary;
};

RunBlobs run(const std::string& variant) {
  const fs::path dir = fs::temp_directory_path() / ("imb_ve_bound_" + variant + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions o;
  o.progress = false;
  o.out_dir = dir;
  run_training(tiny_config(variant), o);
  RunBlobs r;
  EXPECT_EQ(imb::decode_blob(imb::read_file((dir / "final.imb").string()), r.final_blob), imbrt::Status::ok);
  EXPECT_EQ(imb::decode_blob(imb::read_file((dir / "best.imb").string()), r.best_blob), imbrt::Status::ok);
  std::ifstream in(dir / "summary.json");
  r.summary = nlohmann::json::parse(in);
  fs::remove_all(dir);
  return r;
}

TEST(VeBoundExport, AnEnsembleRunWritesABoundIntoEveryBlob) {
  const RunBlobs r = run("imb-ens");
  for (const imb::HostBlob* b : {&r.final_blob, &r.best_blob}) {
    ASSERT_EQ(b->ve_bound.size(), static_cast<std::size_t>(kObsDim));
    for (float v : b->ve_bound) {
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_GT(v, 0.0f);
    }
  }
  const auto& listed = r.summary["final_eval"]["final.imb"]["ve_bound"];
  ASSERT_EQ(listed.size(), static_cast<std::size_t>(kObsDim));
  EXPECT_FLOAT_EQ(listed[2].get<float>(), r.final_blob.ve_bound[2]);
}

TEST(VeBoundExport, SingleVeVariantsHaveNoHeldOutSplitAndNoBound) {
  const RunBlobs r = run("imb-gated");
  EXPECT_TRUE(r.final_blob.ve_bound.empty());
  EXPECT_TRUE(r.best_blob.ve_bound.empty());
  EXPECT_TRUE(r.summary["final_eval"]["best.imb"]["ve_bound"].is_null());
}

}  // namespace
