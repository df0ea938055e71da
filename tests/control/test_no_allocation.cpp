// Bounded work: 100,000 control steps under faults (dropouts, NaN bursts,
// stuck values, blackouts, lost commands) make no heap allocation. The global
// operator new is replaced to count; sanitizer builds own operator new, so
// there the count is skipped.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "core/control/control_step.hpp"
#include "core/control/strategy.hpp"
#include "tests/control/stand_in_models.hpp"

#ifndef IMBRT_SANITIZED
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace imbrt {
namespace {

using Step = ControlStep<test::LinearPolicy, test::EulerVe, test::LinearPolicy>;

long allocations() {
#ifndef IMBRT_SANITIZED
  return g_allocations.load();
#else
  return 0;
#endif
}

TEST(ControlStepAllocation, HundredThousandFaultyStepsAllocateNothing) {
  const test::LinearPolicy policy = test::LinearPolicy::lqr();
  const test::EulerVe ve;
  for (int si = 0; si < kStrategyCount; ++si) {
    Step step(policy, ve, policy, apply_strategy(ControlConfig{}, static_cast<Strategy>(si)));
    step.reset(0);
    std::uint32_t lcg = 12345;  // deterministic pseudo-random faults, no <random> allocation
    float checksum = 0;
    const long before = allocations();
    for (std::uint32_t k = 0; k < 100000; ++k) {
      lcg = lcg * 1664525u + 1013904223u;
      const std::uint32_t r = lcg >> 24;
      SensorSample s;
      s.present = r >= 40 && (k % 400) >= 30;  // ~16 % dropouts + a 30-step blackout every 400
      s.stamp = k * 20000u;
      s.sequence = k;
      const float phase = static_cast<float>(k % 97) * 0.001f;
      s.value = {phase, -phase, 0.5f * phase, 0.0f};
      if (r < 8) s.value[2] = std::numeric_limits<float>::quiet_NaN();
      if (k % 1000 < 10) s.value = {0.1f, 0.1f, 0.01f, 0.01f};  // stuck
      const StepOutput out = step.step(s, s.stamp);
      step.acknowledge(r % 16 != 0);
      checksum += out.command;
    }
    EXPECT_EQ(allocations() - before, 0) << to_string(static_cast<Strategy>(si));
    EXPECT_TRUE(std::isfinite(checksum));
    EXPECT_EQ(step.health().steps, 100000u);
  }
}

}  // namespace
}  // namespace imbrt
