// The built `imb infer` and `imb blob quantize` end to end: infer against a
// direct core forward, CSV input errors naming the line, quantize's
// calibration, error report and VE bound, and nothing written on a failure.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "cli_run.hpp"
#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"

namespace {

using clitest::CliRun;
using clitest::contains;
using clitest::imb;
using clitest::kData;
using clitest::kFixedBlob;
using clitest::kFloatBlob;
using clitest::slurp;
using clitest::write_bytes;

std::vector<std::vector<float>> parse_output_csv(const std::string& text) {
  std::vector<std::vector<float>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<float> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stof(cell));
    rows.push_back(row);
  }
  return rows;
}

// `imb blob quantize` of the float example into DIR/q.imb, with `calibration`
// as DIR/cal.csv.
CliRun quantize_calibrated(const std::string& dir, const std::string& calibration) {
  std::ofstream(dir + "/cal.csv") << calibration;
  return imb("blob quantize '" + kFloatBlob + "' '" + dir + "/q.imb' --calibration '" + dir + "/cal.csv'", dir);
}

// quantize carries the float blob's VE bound over, widened by the Fixed16
// VE's measured error, so the bound still covers the network the blob holds.
TEST(CliQuantize, WidensTheVeBoundByTheQuantisationError) {
  const auto dir = blobtest::temp_dir("CliQuantizeVeBound");
  imb::HostBlob b;
  ASSERT_EQ(imb::decode_blob(imb::read_file(kFloatBlob), b), imbrt::Status::ok);
  b.ve_bound = {1e-4f, 2e-4f, 0.0f, 3e-4f};
  const auto in = write_bytes(dir, "bound.imb", imb::encode_blob(b));
  const CliRun r = imb("blob quantize '" + in + "' '" + dir + "/q.imb'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "VE error bound, widened")) << r.out;
  imb::HostBlob q;
  ASSERT_EQ(imb::decode_blob(imb::read_file(dir + "/q.imb"), q), imbrt::Status::ok);
  ASSERT_EQ(q.ve_bound.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_GT(q.ve_bound[k], b.ve_bound[k]) << k;  // Fixed16 is never exact
}

// Random physical states, a CSV of them, and the same through core directly.
template <class Model>
void expect_infer_matches_core(const std::string& blob_path, const std::string& network, int seed) {
  const auto dir = blobtest::temp_dir("CliInfer_" + network + std::to_string(seed));
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<std::array<float, Model::kIn>> inputs(40);
  std::ostringstream csv;
  csv.precision(9);  // round-trips a float exactly
  csv << "x,x_dot,theta,theta_dot" << (Model::kIn == 5 ? ",action" : "") << "\n";
  for (auto& in : inputs) {
    for (int i = 0; i < Model::kIn; ++i) {
      in[i] = u(rng) * (i == 2 ? 0.2f : 2.0f);
      csv << (i ? "," : "") << in[i];
    }
    csv << "\n";
  }
  const CliRun r = imb("infer '" + blob_path + "' --network " + network, dir, csv.str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = parse_output_csv(r.out);
  ASSERT_EQ(got.size(), inputs.size());

  const auto bytes = imb::read_file(blob_path);
  imbrt::BlobView view;
  ASSERT_EQ(imbrt::parse_blob(std::as_bytes(std::span(bytes)), view), imbrt::Status::ok);
  auto model = std::make_unique<Model>();
  const imbrt::Role role = network == "actor" ? imbrt::Role::actor : network == "ve" ? imbrt::Role::ve : imbrt::Role::fallback;
  ASSERT_EQ(imbrt::load_network(view, role, *model), imbrt::Status::ok);
  for (std::size_t r_i = 0; r_i < inputs.size(); ++r_i) {
    std::array<float, Model::kOut> want{};
    model->forward(inputs[r_i], want);
    ASSERT_EQ(got[r_i].size(), want.size());
    for (int j = 0; j < Model::kOut; ++j) EXPECT_EQ(got[r_i][j], want[j]) << "row " << r_i << " output " << j;
  }
}

TEST(CliInfer, FloatActorGivesTheSameActionsAsCore) {
  expect_infer_matches_core<imbrt::CartpoleActor<float>>(kFloatBlob, "actor", 1);
}
TEST(CliInfer, FixedActorGivesTheSameActionsAsCore) {
  expect_infer_matches_core<imbrt::CartpoleActor<imbrt::Fixed16>>(kFixedBlob, "actor", 2);
}
TEST(CliInfer, FixedVeAndFloatFallbackMatchCore) {
  expect_infer_matches_core<imbrt::CartpoleVe<imbrt::Fixed16>>(kFixedBlob, "ve", 3);
  expect_infer_matches_core<imbrt::CartpoleFallback<float>>(kFloatBlob, "fallback", 4);
}

TEST(CliInfer, BadRowNamesItsLine) {
  const auto dir = blobtest::temp_dir("CliInferBadRow");
  const CliRun r = imb("infer '" + kFloatBlob + "'", dir, "x,x_dot,theta,theta_dot\n0,0,0,0\n0,zero,0,0\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "imb infer: error: <stdin> line 3: bad value 'zero' for column 2")) << r.err;
  const CliRun short_row = imb("infer '" + kFloatBlob + "'", dir, "0,0,0,0\n0,0,0\n");
  EXPECT_EQ(short_row.exit_code, 1);
  EXPECT_TRUE(contains(short_row.err, "line 2")) << short_row.err;
  const CliRun bad_net = imb("infer '" + kFloatBlob + "' --network critic", dir, "0,0,0,0\n");
  EXPECT_EQ(bad_net.exit_code, 2);  // a usage error (docs/cli.md)
}

TEST(CliQuantize, RefusesFixedInputAndCorruptInput) {
  const auto dir = blobtest::temp_dir("CliQuantizeRefuse");
  const CliRun r = imb("blob quantize '" + kFixedBlob + "' '" + dir + "/out.imb'", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "already fixed point")) << r.err;
  const auto corrupt = write_bytes(dir, "c.imb", blobtest::with_byte_flipped(imb::read_file(kFloatBlob), 300));
  const CliRun c = imb("blob quantize '" + corrupt + "' '" + dir + "/out.imb'", dir);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_TRUE(contains(c.err, "crc_mismatch")) << c.err;
}

TEST(CliQuantize, CalibrationCsvGivesAValidFixedBlobAndAnErrorReport) {
  const auto dir = blobtest::temp_dir("CliQuantizeCsv");
  const CliRun r = quantize_calibrated(dir, "x,x_dot,theta,theta_dot\n0,0,0.05,0\n1,-0.5,-0.1,1\n-2,2,0.2,-2.5\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "3 rows")) << r.out;
  EXPECT_TRUE(contains(r.out, "worst |error|")) << r.out;
  imb::HostBlob q;
  ASSERT_EQ(imb::decode_blob(imb::read_file(dir + "/q.imb"), q), imbrt::Status::ok);
  EXPECT_EQ(q.number_type, imbrt::NumberType::fixed16);
}

TEST(CliInfer, BadFirstRowsEmptyAndHeaderOnlyInputsAreErrors) {
  const auto dir = blobtest::temp_dir("CliInferHostile");
  const std::pair<std::string, std::string> cases[] = {
      {"nan,0,0,0\n0,0,0,0\n", "<stdin> line 1: bad value 'nan' for column 1"},
      {"0,,0,0\n0,0,0,0\n", "<stdin> line 1: bad value '' for column 2"},
      {"1e39,0,0,0\n0,0,0,0\n", "bad value '1e39' for column 1: expected a finite number in the range"},
      {"0;0;0;0\n0,0,0,0\n", "not ';'"},
      {"", "<stdin>: no data rows"},
      {"x,x_dot,theta,theta_dot\n", "<stdin>: only a header, no data rows"},
  };
  for (const auto& [input, message] : cases) {
    const CliRun r = imb("infer '" + kFloatBlob + "'", dir, input);
    EXPECT_EQ(r.exit_code, 1) << input;
    EXPECT_TRUE(contains(r.err, message)) << input << " -> " << r.err;
    EXPECT_EQ(r.out, "") << input;
  }
  // A byte order mark is not a header: the row is kept.
  const CliRun bom = imb("infer '" + kFloatBlob + "'", dir, "\xEF\xBB\xBF" "0,0,0.05,0\n");
  ASSERT_EQ(bom.exit_code, 0) << bom.err;
  EXPECT_EQ(parse_output_csv(bom.out).size(), 1u);
}

TEST(CliInfer, HugeFiniteInputsNeverPrintNan) {
  const auto dir = blobtest::temp_dir("CliInferHuge");
  // 3.4e38 is a finite float32, but (x − offset) · scale and W·x overflow a
  // float network to ±inf, and inf − inf is nan: the fallback's gains (and the
  // trained actor) mix signs.
  const std::string rows = "0,0,0,0\n3.4e38,-3.4e38,3.4e38,-3.4e38\n";
  const std::string not_finite = "<stdin> line 2: the fallback network's output is not finite";
  const CliRun f = imb("infer '" + kFloatBlob + "' --network fallback", dir, rows);
  EXPECT_EQ(f.exit_code, 1) << f.out;
  EXPECT_FALSE(contains(f.out, "nan")) << f.out;
  EXPECT_TRUE(contains(f.err, not_finite)) << f.err;
  // The trained actor: which huge input overflows depends on its weights, so try
  // ±3.4e38 on each input alone. Each row prints a finite action or is refused
  // by name; a ReLU net with mixed-sign weights overflows on at least one.
  int refused = 0;
  for (int i = 0; i < 8; ++i) {
    std::string row = "0,0,0,0";
    row.replace(2 * (i / 2), 1, i % 2 == 0 ? "3.4e38" : "-3.4e38");
    const CliRun r = imb("infer '" + kData + "/trained_cartpole.imb'", dir, "0,0,0,0\n" + row + "\n");
    EXPECT_FALSE(contains(r.out, "nan")) << row << "\n" << r.out;
    if (r.exit_code == 0) {
      const auto outputs = parse_output_csv(r.out);
      ASSERT_EQ(outputs.size(), 2u) << row;
      EXPECT_TRUE(std::isfinite(outputs[1][0])) << row;
    } else {
      EXPECT_EQ(r.exit_code, 1) << row;
      EXPECT_TRUE(contains(r.err, "<stdin> line 2: the actor network's output is not finite")) << row << ": " << r.err;
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
  const CliRun q = imb("infer '" + kFixedBlob + "' --network fallback", dir, rows);  // fixed point saturates
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const auto outputs = parse_output_csv(q.out);
  ASSERT_EQ(outputs.size(), 2u);
  for (const auto& row : outputs)
    for (float v : row) EXPECT_TRUE(std::isfinite(v));
}

TEST(CliQuantize, OneCalibrationRowReportsNoPercentageOfAZeroRange) {
  const auto dir = blobtest::temp_dir("CliQuantizeOneRow");
  const CliRun r = quantize_calibrated(dir, "x,x_dot,theta,theta_dot\n0.1,0,0.05,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "1 rows")) << r.out;
  EXPECT_FALSE(contains(r.out, "worst 0%")) << r.out;
  EXPECT_TRUE(contains(r.out, "no % of range")) << r.out;
}

TEST(CliQuantize, BadCalibrationCsvIsRefusedAndNothingIsWritten) {
  const auto dir = blobtest::temp_dir("CliQuantizeBadCsv");
  const std::pair<std::string, std::string> cases[] = {
      {"nan,0,0,0\n", "cal.csv line 1: bad value 'nan' for column 1"},
      {"x,x_dot,theta,theta_dot\n", "only a header"},
      {"", "no data rows"},
      {"0,0,0,0\n3.4e38,3.4e38,3.4e38,3.4e38\n", "cal.csv line 2: the float"},
  };
  for (const auto& [csv, message] : cases) {
    const CliRun r = quantize_calibrated(dir, csv);
    EXPECT_EQ(r.exit_code, 1) << csv;
    EXPECT_TRUE(contains(r.err, message)) << csv << " -> " << r.err;
    EXPECT_FALSE(std::ifstream(dir + "/q.imb").good()) << csv;
  }
}

TEST(CliQuantize, AFailedMeasurementWritesNothing) {
  // A blob core has no compiled model for (not the cart-pole shapes, though
  // the cart-pole's plant id and period, which quantize checks first):
  // quantisation succeeds, measuring the error fails, and OUT must keep its
  // old content.
  const auto dir = blobtest::temp_dir("CliQuantizeUnmeasurable");
  imb::HostBlob small = blobtest::make_small_blob(imbrt::NumberType::float32);
  small.plant_id = imbrt::cartpole::Profile::kPlantId;
  small.control_period_us = imbrt::cartpole::Profile::kControlPeriodUs;
  const auto in = write_bytes(dir, "small.imb", imb::encode_blob(small));
  std::ofstream(dir + "/q.imb") << "old";
  const CliRun r = imb("blob quantize '" + in + "' '" + dir + "/q.imb'", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "shape_mismatch")) << r.err;
  EXPECT_EQ(slurp(dir + "/q.imb"), "old");
}

}  // namespace
