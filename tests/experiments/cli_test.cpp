// `imb eval`, `imb report` and `imb sweep` as a user runs them: exit codes,
// messages, and the files they leave.
#include <gtest/gtest.h>

#include "tests/experiments/run_imb.hpp"
#include "tests/experiments/synthetic_run.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/example_blob.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;

TEST(EvalCli, PrintsLengthsAndWritesTheTrace) {
  const fs::path dir = test::fresh_dir("eval_cli");
  write_file((dir / "a.imb").string(), encode_blob(make_example_blob(2)));
  const auto r = test::run_imb("eval " + (dir / "a.imb").string() + " --episodes 2 --trace " +
                               (dir / "t.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("episode 2: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 episodes: mean"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("control quality: worst |theta| "), std::string::npos) << r.output;
  EXPECT_TRUE(fs::file_size(dir / "t.csv") > 100);
}

TEST(EvalCli, CorruptBlobExitsOneNamingTheFileAndTheCheck) {
  const fs::path dir = test::fresh_dir("eval_corrupt");
  auto bytes = encode_blob(make_example_blob(2));
  bytes[40] ^= 0x01;
  write_file((dir / "bad.imb").string(), bytes);
  const auto r = test::run_imb("eval " + (dir / "bad.imb").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("imb eval: error: " + (dir / "bad.imb").string() + ": crc_mismatch"), std::string::npos)
      << r.output;
}

TEST(ReportCli, WritesIntoOutAndFailsClearlyOnAnEmptyFolder) {
  const fs::path dir = test::fresh_dir("report_cli");
  test::write_synthetic_run(dir / "runs" / "imb-s1", {"imb", 1, test::ramp(30, 50), 0});
  test::write_synthetic_run(dir / "runs" / "ddpg-s1", {"ddpg", 1, test::ramp(5, 50), 0});
  auto r = test::run_imb("report " + (dir / "runs").string() + " --out " + (dir / "out").string() +
                         " --title 'a title'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "out" / "learning_curves.png"));
  fs::create_directories(dir / "empty");
  r = test::run_imb("report " + (dir / "empty").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("imb report: error:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no finished run folder"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace imb
