#pragma once
// Elementary functions built from + - * / and exact library calls only
// (nearbyint, ldexp, frexp, sqrt), so a result depends on the compiled
// instruction set and nothing else. glibc picks its exp/log/sin/cos/tanh/pow
// implementations at run time by CPU (FMA or not), which made training
// trajectories differ between two x86-64 machines running one binary.
// Accuracy: a few ulp over the ranges the plant, the trainer and the fault
// injectors use; tests/sim/det_math_test.cpp checks it against libm.
#include <cmath>
#include <numbers>
#include <cstdint>
#include <limits>
#include <random>

namespace imb::det {

namespace detail {
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2, upper 32 bits
constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
constexpr double kPio2Hi = 1.57079632673412561417e+00;  // pi/2 in three parts
constexpr double kPio2Mid = 6.07710050650619224932e-11;
constexpr double kPio2Lo = 2.02226624879595063154e-21;

// sin(r), cos(r) for |r| <= pi/4: Taylor series to r^19 / r^20 (truncation < 1e-20).
inline double sin_kernel(double r) {
  const double z = r * r;
  double p = 1.0 / 121645100408832000.0;  // 1/19!
  p = p * -z + 1.0 / 355687428096000.0;
  p = p * -z + 1.0 / 1307674368000.0;
  p = p * -z + 1.0 / 6227020800.0;
  p = p * -z + 1.0 / 39916800.0;
  p = p * -z + 1.0 / 362880.0;
  p = p * -z + 1.0 / 5040.0;
  p = p * -z + 1.0 / 120.0;
  p = p * -z + 1.0 / 6.0;
  return r - r * z * p;
}
inline double cos_kernel(double r) {
  const double z = r * r;
  double p = 1.0 / 2432902008176640000.0;  // 1/20!
  p = p * -z + 1.0 / 6402373705728000.0;
  p = p * -z + 1.0 / 20922789888000.0;
  p = p * -z + 1.0 / 87178291200.0;
  p = p * -z + 1.0 / 479001600.0;
  p = p * -z + 1.0 / 3628800.0;
  p = p * -z + 1.0 / 40320.0;
  p = p * -z + 1.0 / 720.0;
  p = p * -z + 1.0 / 24.0;
  p = p * -z + 0.5;
  return 1.0 - z * p;
}
// Quadrant k and remainder r with x = k pi/2 + r (Cody-Waite; |x| < 1e9).
inline double reduce_pio2(double x, std::int64_t& k) {
  const double kf = std::nearbyint(x * (2.0 / 3.14159265358979323846));
  k = static_cast<std::int64_t>(kf);
  return ((x - kf * kPio2Hi) - kf * kPio2Mid) - kf * kPio2Lo;
}
// e^r - 1 for |r| <= 0.5: Taylor series to r^18.
inline double expm1_series(double r) {
  double p = 1.0 / 6402373705728000.0;  // 1/18!
  p = p * r + 1.0 / 355687428096000.0;
  p = p * r + 1.0 / 20922789888000.0;
  p = p * r + 1.0 / 1307674368000.0;
  p = p * r + 1.0 / 87178291200.0;
  p = p * r + 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  return r + r * r * p;
}
}  // namespace detail

inline double sin(double x) {
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  std::int64_t k;
  const double r = detail::reduce_pio2(x, k);
  switch (k & 3) {
    case 0: return detail::sin_kernel(r);
    case 1: return detail::cos_kernel(r);
    case 2: return -detail::sin_kernel(r);
    default: return -detail::cos_kernel(r);
  }
}

inline double cos(double x) {
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  std::int64_t k;
  const double r = detail::reduce_pio2(x, k);
  switch (k & 3) {
    case 0: return detail::cos_kernel(r);
    case 1: return -detail::sin_kernel(r);
    case 2: return -detail::cos_kernel(r);
    default: return detail::sin_kernel(r);
  }
}

// atan2(y, x) in [-pi, pi], from + - * / and sqrt: two argument halvings
// (atan t = 2 atan(t / (1 + sqrt(1 + t^2)))) bring |t| <= 1 below 0.2, then
// the Taylor series to t^31 (truncation < 1e-23).
inline double atan2(double y, double x) {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0 && y == 0) return 0.0;
  const double ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  const bool swapped = ay > ax;  // atan(y/x) = pi/2 - atan(x/y)
  double t = swapped ? ax / ay : ay / ax;
  for (int i = 0; i < 2; ++i) t = t / (1.0 + std::sqrt(1.0 + t * t));
  const double t2 = t * t;
  double series = 0;
  for (int n = 31; n >= 1; n -= 2) series = 1.0 / n - t2 * series;
  double a = 4.0 * t * series;  // atan of the first quadrant's ratio
  if (swapped) a = std::numbers::pi / 2 - a;
  if (x < 0) a = std::numbers::pi - a;
  return y < 0 ? -a : a;
}

inline double exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.78) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  const double kf = std::nearbyint(x * 1.44269504088896340736);
  const double r = (x - kf * detail::kLn2Hi) - kf * detail::kLn2Lo;  // |r| <= 0.35
  return std::ldexp(1.0 + detail::expm1_series(r), static_cast<int>(kf));
}

inline double expm1(double x) {
  if (x > -0.5 && x < 0.5) return detail::expm1_series(x);
  return exp(x) - 1.0;
}

inline double log(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  // log m = 2 atanh(s), s = (m-1)/(m+1), |s| <= 0.172: odd series to s^27.
  const double s = (m - 1.0) / (m + 1.0);
  const double z = s * s;
  double p = 1.0 / 27.0;
  for (int n = 25; n >= 3; n -= 2) p = p * z + 1.0 / n;
  const double log_m = 2.0 * s + 2.0 * s * z * p;
  const double ef = e;
  return ef * detail::kLn2Hi + (ef * detail::kLn2Lo + log_m);
}

inline double tanh(double x) {
  if (std::isnan(x)) return x;
  const double a = x < 0 ? -x : x;
  if (a > 22.0) return x < 0 ? -1.0 : 1.0;
  const double e = expm1(2.0 * a);
  const double t = e / (e + 2.0);
  return x < 0 ? -t : t;
}

// Standard normal deviates by Marsaglia's polar method on det::log; keeps
// the spare deviate like std::normal_distribution does.
class StandardNormal {
 public:
  template <class Rng>
  double operator()(Rng& rng) {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double a, b, q;
    do {
      a = u(rng);
      b = u(rng);
      q = a * a + b * b;
    } while (q >= 1.0 || q == 0.0);
    const double f = std::sqrt(-2.0 * log(q) / q);
    spare_ = a * f;
    has_spare_ = true;
    return b * f;
  }
  void reset() { has_spare_ = false; }

 private:
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace imb::det
