// `imb ve log` through the built imb: the log is what `imb ve fit` reads,
// its actions are the blob's actor's on the logged (measured) state plus the
// exploration noise, and dropped samples show up as gaps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/imb_process.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/host_forward.hpp"

namespace {
namespace fs = std::filesystem;

const std::string kBase = std::string(IMB_TEST_DATA_DIR) + "/trained_cartpole.imb";

std::vector<std::vector<double>> read_rows(const fs::path& p, std::string& header) {
  std::ifstream in(p);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> r;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

TEST(VeLogCli, WithoutNoiseTheLogIsTheActorsClosedLoop) {
  const fs::path dir = imb_test::fresh_dir("ve_log/clean");
  const auto r = imb_test::imb({"ve", "log", kBase, (dir / "log.csv").string(), "--rows", "500", "--action-noise", "0",
                                "--sensor-noise", "0", "--drop", "0"},
                               dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = read_rows(dir / "log.csv", header);
  EXPECT_EQ(header, "x,x_dot,theta,theta_dot,action,next_x,next_x_dot,next_theta,next_theta_dot");
  ASSERT_EQ(rows.size(), 500u);
  const imb::HostBlob blob = imb::decode_named_blob(imb::read_file(kBase), kBase);
  const imb::HostNetwork* actor = blob.find(imbrt::Role::actor);
  ASSERT_NE(actor, nullptr);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<float> s(rows[i].begin(), rows[i].begin() + 4);
    EXPECT_NEAR(rows[i][4], imb::host_forward(*actor, s).physical_output[0], 1e-6) << "row " << i;
    if (i > 0 && i % 400 != 0) {  // one run, restarted only after --episode-steps (400)
      for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(rows[i][k], rows[i - 1][5 + k]) << "row " << i;
    }
  }
}

TEST(VeLogCli, NoisyLogHasGapsAndActionsInRange) {
  const fs::path dir = imb_test::fresh_dir("ve_log/noisy");
  const auto r = imb_test::imb(
      {"ve", "log", kBase, (dir / "log.csv").string(), "--rows", "4000", "--drop", "0.05", "--seed", "7"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = read_rows(dir / "log.csv", header);
  ASSERT_EQ(rows.size(), 4000u);
  int breaks = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_TRUE(rows[i][4] >= -1.0 && rows[i][4] <= 1.0) << "row " << i;
    if (i > 0) breaks += rows[i][0] != rows[i - 1][5] ? 1 : 0;
  }
  EXPECT_GT(breaks, 150);  // ~5 % dropped (~200) plus the restarts
  EXPECT_LT(breaks, 300);
}

TEST(VeLogCli, AnUnknownPolicyIsAUsageError) {
  const fs::path dir = imb_test::fresh_dir("ve_log/policy");
  const auto r = imb_test::imb({"ve", "log", kBase, (dir / "log.csv").string(), "--policy", "critic"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("imb ve log: error: --policy"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "log.csv"));
}

}  // namespace
