// The checkpoint tests of a run (eval.every, checkpoints.csv): they only read
// the trainer, so a run with them is the same bits as one without; the last
// checkpoint is the end-of-run test of best.imb and final.imb.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/train/train_test_util.hpp"
#include "tools/train/run_folder_format.hpp"
#include "tools/train/train_run.hpp"
#include "tests/support/test_files.hpp"

namespace {

using namespace imb::train;
namespace fs = std::filesystem;

TrainConfig tiny_run(const std::string& plant, const std::string& variant) {
  TrainConfig c = tiny_test_run(plant, variant, 20, 4);
  c.plant.max_steps = std::min(c.plant.max_steps, 200);
  c.final_eval.episodes = 3;
  return c;
}

using imb_test::slurp;

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string cell; std::getline(cs, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

struct RunFiles {
  std::string episodes, gate, final_blob, best_blob, checkpoints;
  nlohmann::json summary;
  bool has_checkpoints = false;
};

RunFiles run(const TrainConfig& c, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("imb_checkpoint_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions o;
  o.progress = false;
  o.out_dir = dir;
  run_training(c, o);
  RunFiles r{slurp(dir / kEpisodesCsv), slurp(dir / kGateCsv), slurp(dir / kFinalBlob), slurp(dir / kBestBlob),
        slurp(dir / kCheckpointsCsv), nlohmann::json::parse(slurp(dir / kSummaryJson)),
        fs::exists(dir / kCheckpointsCsv)};
  fs::remove_all(dir);
  return r;
}

class Checkpoints : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(Checkpoints, LeaveTheRunUnchangedAndTheLastOneIsTheEndOfRunTest) {
  TrainConfig c = tiny_run(GetParam().first, GetParam().second);
  const std::string tag = GetParam().first + "_" + GetParam().second;  // paths once read stay inputs
  const RunFiles plain = run(c, tag + "_plain");
  EXPECT_FALSE(plain.has_checkpoints);  // eval.every = 0: no file
  c.final_eval.every = 2;
  const RunFiles checked = run(c, tag + "_checked");
  EXPECT_EQ(checked.episodes, plain.episodes);
  EXPECT_EQ(checked.gate, plain.gate);
  EXPECT_EQ(checked.final_blob, plain.final_blob);
  EXPECT_EQ(checked.best_blob, plain.best_blob);

  const auto rows = csv_rows(checked.checkpoints);
  ASSERT_EQ(rows.size(), 3u);  // header, after real episodes 2 and 4
  std::string header;
  for (const std::string& cell : rows[0]) header += (header.empty() ? "" : ",") + cell;
  EXPECT_EQ(header, kCheckpointsHeader);
  EXPECT_EQ(rows[1][0], "2");
  EXPECT_EQ(rows[2][0], "4");
  EXPECT_EQ(rows[2][1], std::to_string(checked.summary.at("real_steps_total").get<std::int64_t>()));
  EXPECT_EQ(rows[2][2], "3");
  const auto& eval = checked.summary.at("final_eval");
  EXPECT_EQ(std::stoi(rows[2][3]), eval.at("best.imb").at("balanced").get<int>());
  EXPECT_DOUBLE_EQ(std::stod(rows[2][4]), eval.at("best.imb").at("mean_return").get<double>());
  EXPECT_EQ(std::stoi(rows[2][5]), eval.at("final.imb").at("balanced").get<int>());
  EXPECT_DOUBLE_EQ(std::stod(rows[2][6]), eval.at("final.imb").at("mean_return").get<double>());
}

INSTANTIATE_TEST_SUITE_P(Plants, Checkpoints,
                         ::testing::Values(std::pair<std::string, std::string>{"pendulum", "imb-gated-early"},
                                           std::pair<std::string, std::string>{"pendulum", "ddpg"},
                                           std::pair<std::string, std::string>{"cartpole", "imb-ens"}));

TEST(CheckpointConfig, EveryIsRecordedAndNegativeOrWithoutEpisodesIsRefused) {
  TrainConfig c("pendulum");
  set_config_value(c, "eval.every", "5");
  EXPECT_EQ(c.final_eval.every, 5);
  EXPECT_NE(config_to_toml(c).find("every = 5"), std::string::npos);
  c.final_eval.every = -1;
  EXPECT_THROW(validate_config(c), std::invalid_argument);
  c.final_eval.every = 5;
  c.final_eval.episodes = 0;
  EXPECT_THROW(validate_config(c), std::invalid_argument);
}

}  // namespace
