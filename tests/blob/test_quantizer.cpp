// Quantizer: Q-format choice, the overflow rule, refusal of fixed input,
// determinism, and the measured float-vs-fixed error through core's models.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "blob_test_util.hpp"
#include "tools/blob/blob_codec.hpp"
#include "sim/cartpole.hpp"
#include "tools/blob/example_blob.hpp"
#include "tools/blob/quantize_error.hpp"
#include "tools/blob/quantizer.hpp"

namespace {

using imb::HostBlob;
using imbrt::NumberType;

std::vector<imb::InputRows> uniform_calibration(const HostBlob& b, int samples, std::uint64_t seed) {
  std::vector<imb::InputRows> cal;
  for (std::size_t i = 0; i < b.networks.size(); ++i)
    cal.push_back(imb::calibration_inputs(b.networks[i], nullptr, samples, seed + i));
  return cal;
}

TEST(FracBits, LargestFormatThatHoldsTheValue) {
  EXPECT_EQ(imb::frac_bits_for(0.0f), 15);
  EXPECT_EQ(imb::frac_bits_for(0.9f), 15);
  EXPECT_EQ(imb::frac_bits_for(1.0f), 14);  // 1.0 · 2^15 = 32768 does not fit int16
  EXPECT_EQ(imb::frac_bits_for(1.9f), 14);
  EXPECT_EQ(imb::frac_bits_for(18.0f), 10);
  EXPECT_EQ(imb::frac_bits_for(40000.0f), 0);
}

TEST(CalibrationInputs, UniformInTheNormalisationRangeAndSeeded) {
  const HostBlob b = imb::make_example_blob(1);
  const auto& actor = b.networks[0];
  const auto rows = imb::calibration_inputs(actor, nullptr, 2000, 7);
  ASSERT_EQ(rows.size(), 2000u);
  float max_theta = 0.0f;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 4u);
    for (int i = 0; i < 4; ++i) EXPECT_LE(std::fabs(r[i] * actor.input_scale[i]), 1.0f + 1e-6f);
    max_theta = std::max(max_theta, std::fabs(r[2]));
  }
  EXPECT_GT(max_theta, 0.9f * imb::plant::CartPoleTask::kExampleStateRange[2]);  // the range is actually covered
  EXPECT_EQ(rows, imb::calibration_inputs(actor, nullptr, 2000, 7));
  EXPECT_NE(rows, imb::calibration_inputs(actor, nullptr, 2000, 8));
}

TEST(CalibrationInputs, CsvColumnsFirstMissingColumnsDrawn) {
  const HostBlob b = imb::make_example_blob(1);
  imb::CsvTable csv;
  csv.columns = 4;
  csv.rows = {{0.1f, 0.2f, 0.03f, 0.4f}, {-1.0f, 0.0f, 0.0f, 2.0f}};
  const auto ve_rows = imb::calibration_inputs(b.networks[1], &csv, 0, 1);  // VE takes 5 inputs
  ASSERT_EQ(ve_rows.size(), 2u);
  EXPECT_EQ(ve_rows[1][0], -1.0f);
  EXPECT_EQ(ve_rows[1][3], 2.0f);
  EXPECT_LE(std::fabs(ve_rows[1][4]), 1.0f);  // action column drawn from the VE's range
}

TEST(Quantize, EveryRowSatisfiesTheOverflowRule) {
  // Large, dense weights force the quantizer below the format max|w| allows.
  HostBlob b = imb::make_example_blob(3);
  for (float& w : b.networks[0].layers[1].weight) w = (w > 0.0f ? 0.9f : -0.9f);
  const HostBlob q = imb::quantize_blob(b, uniform_calibration(b, 500, 1));
  for (const auto& net : q.networks)
    for (const auto& l : net.layers)
      for (int o = 0; o < l.out; ++o) {
        std::int64_t bound = std::llabs(l.bias_q[static_cast<std::size_t>(o)]);
        for (int i = 0; i < l.in; ++i) bound += std::llabs(l.weight_q[static_cast<std::size_t>(o * l.in + i)]) * 32767;
        EXPECT_LT(bound, std::int64_t{1} << 31);
      }
  EXPECT_LT(q.networks[0].layers[1].weight_frac_bits, imb::frac_bits_for(0.9f));
  HostBlob parsed;
  EXPECT_EQ(imb::decode_blob(imb::encode_blob(q), parsed), imbrt::Status::ok);
}

TEST(Quantize, RefusesAFixedPointInput) {
  const HostBlob fixed = blobtest::make_small_blob(NumberType::fixed16);
  EXPECT_THROW(imb::quantize_blob(fixed, uniform_calibration(fixed, 10, 1)), std::invalid_argument);
}

TEST(Quantize, SameSeedGivesIdenticalBytes) {
  const HostBlob b = imb::make_example_blob(5);
  const auto a = imb::encode_blob(imb::quantize_blob(b, uniform_calibration(b, 300, 9)));
  const auto c = imb::encode_blob(imb::quantize_blob(b, uniform_calibration(b, 300, 9)));
  EXPECT_EQ(a, c);
}

TEST(Quantize, HeadroomLowersCalibratedFormats) {
  const HostBlob b = imb::make_example_blob(1);
  const auto cal = uniform_calibration(b, 500, 1);
  const HostBlob tight = imb::quantize_blob(b, cal, 0);
  const HostBlob loose = imb::quantize_blob(b, cal, 2);
  EXPECT_EQ(loose.networks[0].input_frac_bits, tight.networks[0].input_frac_bits - 2);
  EXPECT_EQ(loose.networks[0].layers[0].output_frac_bits, tight.networks[0].layers[0].output_frac_bits - 2);
  EXPECT_EQ(loose.networks[0].layers[2].output_frac_bits, tight.networks[0].layers[2].output_frac_bits);  // tanh
}

// The bound this test holds the quantizer to, over 10,000 inputs uniform in the
// normalisation range (measured on the example blob: actor 3.1e-4, VE <= 6.1e-5,
// fallback 2.4e-3; see docs/blob-tools.md). The bounds leave ~3x margin.
TEST(QuantizeError, ExampleBlobStaysWithinTheDocumentedBoundOver10000Inputs) {
  for (std::uint64_t seed : {1u, 2u}) {
    const HostBlob b = imb::make_example_blob(seed);
    const auto cal = uniform_calibration(b, 10000, 1);
    const auto float_bytes = imb::encode_blob(b);
    const auto fixed_bytes = imb::encode_blob(imb::quantize_blob(b, cal));
    const double bound[] = {1e-3, 2e-4, 1e-2};  // actor (action units), VE (state units), fallback
    for (std::size_t i = 0; i < b.networks.size(); ++i) {
      const auto& net = b.networks[i];
      const auto errors = imb::measure_quantization_error(float_bytes, fixed_bytes, net.role, net.residual, cal[i]);
      ASSERT_EQ(errors.size(), static_cast<std::size_t>(net.output_dim()));
      for (const auto& e : errors) {
        EXPECT_LT(e.worst_abs, bound[i]) << "seed " << seed << " network " << i;
        EXPECT_LE(e.mean_abs, e.worst_abs);
        EXPECT_GT(e.range, 0.0);
      }
    }
  }
}

TEST(QuantizeError, DetectsAWrongFormat) {
  // Sanity check of the measurement itself: a deliberately bad output format
  // (too few fractional bits) must show up as a large error.
  const HostBlob b = imb::make_example_blob(1);
  const auto cal = uniform_calibration(b, 500, 1);
  HostBlob q = imb::quantize_blob(b, cal);
  q.networks[2].layers[0].output_frac_bits = 0;  // fallback output in whole action units
  const auto errors = imb::measure_quantization_error(imb::encode_blob(b), imb::encode_blob(q),
                                                      imbrt::Role::fallback, false, cal[2]);
  EXPECT_GT(errors[0].worst_abs, 0.1);
}

}  // namespace
