// core/base's branch-free helpers: is_finite agrees with std::isfinite on
// every class of float (and on a sweep of bit patterns), choose and
// choose_ref pick what `?:` would, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/base/choose.hpp"
#include "core/base/finite.hpp"

namespace imbrt {
namespace {

TEST(IsFinite, AgreesWithStdIsfiniteOnEveryClassOfFloat) {
  using L = std::numeric_limits<float>;
  for (float x : {0.0f, -0.0f, 1.0f, -1.0f, L::min(), L::denorm_min(), -L::denorm_min(), L::max(), L::lowest(),
                  L::infinity(), -L::infinity(), L::quiet_NaN(), -L::quiet_NaN(), L::signaling_NaN()})
    EXPECT_EQ(is_finite(x), std::isfinite(x)) << x;
  static_assert(is_finite(1.0f) && !is_finite(L::infinity()));
}

TEST(IsFinite, AgreesWithStdIsfiniteOnASweepOfBitPatterns) {
  int disagree = 0;
  for (std::uint64_t b = 0; b <= 0xFFFFFFFFull; b += 65521) {  // a prime stride: every exponent, many mantissas
    const float x = std::bit_cast<float>(static_cast<std::uint32_t>(b));
    disagree += is_finite(x) != std::isfinite(x);
  }
  for (std::uint32_t b : {0x7F7FFFFFu, 0x7F800000u, 0x7F800001u, 0xFF800000u, 0xFF7FFFFFu, 0x7FFFFFFFu})
    disagree += is_finite(std::bit_cast<float>(b)) != std::isfinite(std::bit_cast<float>(b));
  EXPECT_EQ(disagree, 0);
}

TEST(Choose, PicksWhatTheConditionalWould) {
  EXPECT_EQ(std::bit_cast<std::uint32_t>(choose(true, -0.0f, 0.0f)), std::bit_cast<std::uint32_t>(-0.0f));
  EXPECT_EQ(std::bit_cast<std::uint32_t>(choose(false, -0.0f, 0.0f)), std::bit_cast<std::uint32_t>(0.0f));
  EXPECT_TRUE(std::isnan(choose(true, std::numeric_limits<float>::quiet_NaN(), 1.0f)));
  EXPECT_EQ(choose_bits(true, 7u, 9u), 7u);
  EXPECT_EQ(choose_bits(false, 7u, 9u), 9u);
  const int a = 1, b = 2;
  EXPECT_EQ(&choose_ref(true, a, b), &a) << "a reference to the object itself, not a copy";
  EXPECT_EQ(&choose_ref(false, a, b), &b);
}

}  // namespace
}  // namespace imbrt
