// det:: functions against libm over the ranges the plant, trainer and fault
// injectors use, and beyond: a few ulp, the right special values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <algorithm>
#include <random>

#include "sim/det_math.hpp"

namespace {

namespace det = imb::det;

// Error in units of the reference's last place (ulp of max(|ref|, floor)).
double ulps(double got, double ref, double floor = 1e-300) {
  const double scale = std::max(std::abs(ref), floor);
  return std::abs(got - ref) / (std::nextafter(scale, INFINITY) - scale);
}

template <class F, class G>
double worst_ulps(F mine, G libm, double lo, double hi, double floor = 1e-300) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(lo, hi);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = u(rng);
    worst = std::max(worst, ulps(mine(x), libm(x), floor));
  }
  return worst;
}

TEST(DetMath, SinCosWithinFourUlpOverWideRanges) {
  // Near a zero of sin/cos the error is measured against 1 (absolute ~1e-16).
  EXPECT_LE(worst_ulps(det::sin, [](double x) { return std::sin(x); }, -0.5, 0.5), 2.0);
  EXPECT_LE(worst_ulps(det::cos, [](double x) { return std::cos(x); }, -0.5, 0.5), 2.0);
  EXPECT_LE(worst_ulps(det::sin, [](double x) { return std::sin(x); }, -100, 100, 1.0), 4.0);
  EXPECT_LE(worst_ulps(det::cos, [](double x) { return std::cos(x); }, -100, 100, 1.0), 4.0);
}

TEST(DetMath, ExpLogTanhWithinFourUlp) {
  EXPECT_LE(worst_ulps(det::exp, [](double x) { return std::exp(x); }, -700, 700), 4.0);
  EXPECT_LE(worst_ulps(det::log, [](double x) { return std::log(x); }, 1e-300, 10), 4.0);
  EXPECT_LE(worst_ulps(det::log, [](double x) { return std::log(x); }, 0.5, 2.0, 1e-3), 4.0);
  EXPECT_LE(worst_ulps(det::tanh, [](double x) { return std::tanh(x); }, -25, 25), 4.0);
  EXPECT_LE(worst_ulps(det::tanh, [](double x) { return std::tanh(x); }, -1e-3, 1e-3), 4.0);
  EXPECT_LE(worst_ulps(det::expm1, [](double x) { return std::expm1(x); }, -0.5, 0.5), 4.0);
}

// The pendulum's angle from (cos θ, sin θ) (sim/pendulum.hpp, PendulumTask::score).
TEST(DetMath, Atan2WithinAFewUlpInEveryQuadrant) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 100000; ++i) {
    const double y = u(rng), x = u(rng);
    const double want = std::atan2(y, x);
    ASSERT_NEAR(imb::det::atan2(y, x), want, 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(want)))
        << y << ", " << x;
  }
  EXPECT_EQ(imb::det::atan2(0.0, 1.0), 0.0);
  EXPECT_NEAR(imb::det::atan2(0.0, -1.0), std::numbers::pi, 1e-15);
  EXPECT_NEAR(imb::det::atan2(1.0, 0.0), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(imb::det::atan2(-1.0, 0.0), -std::numbers::pi / 2, 1e-15);
  EXPECT_TRUE(std::isnan(imb::det::atan2(std::numeric_limits<double>::quiet_NaN(), 1.0)));
}

TEST(DetMath, SpecialValues) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  EXPECT_TRUE(std::isnan(det::sin(inf)));
  EXPECT_TRUE(std::isnan(det::cos(nan)));
  EXPECT_EQ(det::exp(1000.0), inf);
  EXPECT_EQ(det::exp(-1000.0), 0.0);
  EXPECT_EQ(det::exp(0.0), 1.0);
  EXPECT_EQ(det::log(1.0), 0.0);
  EXPECT_EQ(det::log(0.0), -inf);
  EXPECT_TRUE(std::isnan(det::log(-1.0)));
  EXPECT_EQ(det::tanh(50.0), 1.0);
  EXPECT_EQ(det::tanh(-50.0), -1.0);
}

TEST(DetMath, StandardNormalHasUnitMomentsAndIsReproducible) {
  std::mt19937_64 a(3), b(3);
  det::StandardNormal na, nb;
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = na(a);
    ASSERT_EQ(x, nb(b));
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

}  // namespace
