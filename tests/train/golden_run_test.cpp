// A short training run must give bit-identical output on every x86-64 CPU of
// the build's level (docs/portability.md): the digest of its run folder is
// committed in tests/data/golden_runs.txt. Two CPUs disagree when a libm call
// or a CPU-dependent library path enters the trainer; `imb` builds for a
// fixed -march level, so only run-time dispatch can cause that.
// After an intended change of the trainer, regenerate the file with
//   IMB_WRITE_GOLDEN=1 build/host/bin/train_tests --gtest_filter='GoldenRun.*'
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "tools/blob/blob_codec.hpp"
#include "tests/train/train_test_util.hpp"
#include "tools/train/train_run.hpp"
#include "tests/support/test_files.hpp"

using imb_test::slurp;

namespace {

using namespace imb::train;
namespace fs = std::filesystem;

#ifndef IMB_TEST_DATA_DIR
#error "IMB_TEST_DATA_DIR must point at tests/data"
#endif

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

// 20 real episodes, small budgets: every component of the variant runs.
TrainConfig golden_config(const std::string& variant) {
  TrainConfig c = small_test_run(variant, 10, 20);
  c.record_wall_time = false;
  c.threads = 2;  // the pool's path, on any machine (threads_test.cpp: one thread gives the same bits)
  c.ve_train_steps = 20;
  c.batch = 64;
  c.sr.ep_min = -100;
  c.sr.ep_max = 100;
  c.sim_horizon = 30;
  c.max_updates_per_episode = 30;
  c.min_updates_per_episode = 10;
  c.budget.updates_per_real_step = 0.5;
  c.gate.episodes = 2;
  c.gate.horizon = 100;
  c.gate.arm_score = 15;  // arm within so short a run: the gate's paths run too
  c.rollout.per_real_step = 0.2;
  c.rollout.error_bad = 10.0;  // let the rollouts start in so short a run
  c.final_eval.episodes = 3;
  return c;
}

// The blob's bytes with the provenance text (which names the build's commit)
// and the VE bound cleared, re-encoded in format v1 as the committed digests
// were made: the bound is measured after training, from the trained networks
// and the held-out split (test_ve_bound_export checks it), and v2 only adds
// alignment padding (docs/blob-format.md), so the digest covers the trained
// values, not the container's layout.
std::string blob_without_provenance(const fs::path& file) {
  const std::string bytes = slurp(file);
  imb::HostBlob blob;
  const std::vector<std::uint8_t> raw(bytes.begin(), bytes.end());
  if (imb::decode_blob(raw, blob) != imbrt::Status::ok) return "undecodable";
  blob.provenance.clear();
  blob.ve_bound.clear();
  const auto clean = imb::encode_blob(blob, 1);
  return {clean.begin(), clean.end()};
}

std::string digest_of_run(const TrainConfig& config) {
  // Per process: two test runs at once (say, one under QEMU) must not share it.
  const fs::path dir = fs::temp_directory_path() / ("imb_golden_" + config.variant + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions o;
  o.progress = false;
  o.out_dir = dir;
  run_training(config, o);
  std::uint64_t h = 1469598103934665603ULL;
  for (const char* f : {"episodes.csv", "gate.csv"}) h = fnv1a(slurp(dir / f), h);
  for (const char* f : {"final.imb", "best.imb"}) h = fnv1a(blob_without_provenance(dir / f), h);
  fs::remove_all(dir);
  std::ostringstream os;
  os << std::hex << h;
  return os.str();
}

std::map<std::string, std::string> committed() {
  std::map<std::string, std::string> m;
  std::ifstream in(fs::path(IMB_TEST_DATA_DIR) / "golden_runs.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string variant, digest;
    if (fields >> variant >> digest) m[variant] = digest;
  }
  return m;
}

class GoldenRun : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenRun, RunFolderDigestMatchesTheCommittedOne) {
#if IMBRT_SANITIZED
  // The digests are of the Release (host preset) build: the -O1 sanitizer
  // build computes other, equally deterministic, roundings. CI runs this test
  // in the Release suite.
  GTEST_SKIP() << "golden digests belong to the Release build";
#endif
  const std::string got = digest_of_run(golden_config(GetParam()));
  if (std::getenv("IMB_WRITE_GOLDEN") != nullptr) {
    auto m = committed();
    m[GetParam()] = got;
    std::ofstream out(fs::path(IMB_TEST_DATA_DIR) / "golden_runs.txt");
    out << "# variant digest: FNV-1a 64 of episodes.csv, gate.csv, final.imb, best.imb (provenance cleared) of\n"
           "# tests/train/golden_run_test.cpp's 20-episode run (see there to regenerate)\n";
    for (const auto& [v, d] : m) out << v << " " << d << "\n";
    GTEST_SKIP() << "wrote " << GetParam() << " " << got;
  }
  const auto m = committed();
  ASSERT_TRUE(m.count(GetParam())) << "no committed digest for " << GetParam();
  EXPECT_EQ(got, m.at(GetParam())) << "the trainer's output changed (or differs on this CPU)";
}

// The ensemble with one member and no held-out split is the single VE, bit
// for bit: imb-ens then writes exactly imb-gated's run folder.
TEST(GoldenRunEnsemble, OneMemberWithoutSplitIsImbGatedExactly) {
#if IMBRT_SANITIZED
  GTEST_SKIP() << "golden digests belong to the Release build";
#endif
  TrainConfig c = golden_config("imb-ens");
  c.ve_ensemble = 1;
  c.ve_validation_share = 0;
  const auto m = committed();
  ASSERT_TRUE(m.count("imb-gated"));
  EXPECT_EQ(digest_of_run(c), m.at("imb-gated"));
}

INSTANTIATE_TEST_SUITE_P(Variants, GoldenRun, ::testing::Values("imb", "imb-gated", "ddpg-gated", "ddpg-matched", "gated-mbpo", "imb-ens",
                                           "imb-gated-early"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
