#include <gtest/gtest.h>

#include "core/base/tick.hpp"

namespace imbrt {
namespace {

TEST(Tick, ElapsedIsCorrectAcrossTheWrap) {
  const Tick before_wrap = 0xFFFFFF00u;
  const Tick after_wrap = 0x00000100u;
  EXPECT_EQ(elapsed_ticks(after_wrap, before_wrap), 0x200u);
  EXPECT_EQ(elapsed_ticks(before_wrap, before_wrap), 0u);
}

TEST(Tick, DeadlineReachedAcrossTheWrap) {
  const Tick deadline = 0x00000010u;  // just after the wrap
  EXPECT_FALSE(tick_reached(0xFFFFFFF0u, deadline));
  EXPECT_TRUE(tick_reached(0x00000010u, deadline));
  EXPECT_TRUE(tick_reached(0x00000020u, deadline));
}

TEST(Tick, SequenceNewerAcrossTheWrap) {
  EXPECT_TRUE(sequence_newer(0u, 0xFFFFFFFFu));
  EXPECT_FALSE(sequence_newer(0xFFFFFFFFu, 0u));
  EXPECT_FALSE(sequence_newer(7u, 7u));
  EXPECT_TRUE(sequence_newer(8u, 7u));
}

}  // namespace
}  // namespace imbrt
