// The PyTorch client end to end on the host (issue 25, item 4; README "Bring
// your own policy"): the imported PyTorch actor gets a VE fitted from a log
// of itself exploring, is quantised with its Fixed16 actor within the
// documented bound of float (1 % of the action range, README; here on
// PyTorch's 10,000 reference states), and both blobs hold a short campaign.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/imb_process.hpp"

namespace {
namespace fs = std::filesystem;
using imb_test::CliRun;
using imb_test::fresh_dir;
using imb_test::imb;

const std::string kData = IMB_TEST_DATA_DIR;
const std::string kScenarios = kData + "/../../targets/fault_host/scenarios/";
constexpr double kFixed16Bound = 0.01 * 2.0;  // 1 % of the action range [-1, 1]

// The first column of every numeric line of `text`.
std::vector<double> first_column(const std::string& text) {
  std::vector<double> v;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && (line[0] == '-' || (line[0] >= '0' && line[0] <= '9'))) v.push_back(std::stod(line));
  return v;
}

// Survival of every ve-bridging row of a campaign.csv.
std::vector<double> survivals(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<double> s;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (cells.size() > 4 && cells[1] == "ve-bridging") s.push_back(std::stod(cells[4]));
  }
  return s;
}

CliRun campaign(const fs::path& dir, const std::string& blob, const std::string& out) {
  return imb({"campaign", "--blob", blob, "--scenario", kScenarios + "nominal.toml", "--scenario",
              kScenarios + "sensor_loss_20.toml", "--scenario", kScenarios + "blackout_025.toml", "--episodes", "5",
              "--steps", "600", "--strategy", "ve-bridging", "--sweep-lengths", "25", "--sweep-episodes", "5", "--out",
              (dir / out).string()},
             dir);
}

TEST(PytorchClient, ImportedActorWithAFittedVeIsQuantisedWithinTheBoundAndHoldsACampaign) {
  const fs::path dir = fresh_dir("pytorch_client");
  const std::string actor = (dir / "actor.imb").string(), log = (dir / "log.csv").string();
  const std::string with_ve = (dir / "with_ve.imb").string(), fixed = (dir / "fixed.imb").string();
  CliRun r = imb({"blob", "import", actor, "--actor", kData + "/pytorch_actor.onnx"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = imb({"ve", "log", actor, log, "--rows", "6000", "--seed", "3"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = imb({"ve", "fit", log, with_ve, "--base", actor, "--members", "2", "--steps", "3000", "--horizon", "10"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = imb({"blob", "quantize", with_ve, fixed}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // The Fixed16 actor against the float one on PyTorch's reference states.
  std::ifstream in(kData + "/pytorch_actor_actions.csv");
  std::string states, line;
  std::getline(in, line);
  states = "x,x_dot,theta,theta_dot\n";
  while (std::getline(in, line)) states += line.substr(0, line.rfind(',')) + "\n";
  std::ofstream(dir / "states.csv") << states;
  const CliRun f = imb({"infer", with_ve, "--input", (dir / "states.csv").string()}, dir);
  const CliRun q = imb({"infer", fixed, "--input", (dir / "states.csv").string()}, dir);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const std::vector<double> af = first_column(f.out), aq = first_column(q.out);
  ASSERT_EQ(af.size(), 10000u);
  ASSERT_EQ(aq.size(), af.size());
  double worst = 0;
  for (std::size_t i = 0; i < af.size(); ++i) worst = std::max(worst, std::fabs(af[i] - aq[i]));
  EXPECT_LT(worst, kFixed16Bound);

  for (const auto& [blob, out] : {std::pair{with_ve, "c_float"}, std::pair{fixed, "c_fixed"}}) {
    r = campaign(dir, blob, out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<double> s = survivals(dir / out / "campaign.csv");
    ASSERT_EQ(s.size(), 3u) << out;
    for (double v : s) EXPECT_EQ(v, 1.0) << out;
  }
}

}  // namespace
