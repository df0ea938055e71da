// Bounded work: 100,000 control steps under faults (dropouts, NaN bursts,
// stuck values, blackouts, lost commands) make no heap allocation, on the
// product's own networks (core/plants/cartpole/profile.hpp) loaded from the committed
// blobs, float and Fixed16. tests/core/allocation_counter.cpp counts every
// malloc-family call and so every operator new; the sanitizer build cannot
// count, and there the test skips, saying so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"
#include "tests/core/allocation_counter.hpp"

namespace imbrt {
using namespace cartpole;  // the plant these tests run
namespace {

using test::allocations;

std::vector<std::uint8_t> read_blob(const std::string& name) {
  std::ifstream in(std::string(IMB_TEST_DATA_DIR) + "/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Deterministic pseudo-random faults (an LCG: no <random>, no allocation).
SensorSample faulty_sample(std::uint32_t k, std::uint32_t r, const StateVector& last_command_state) {
  SensorSample s;
  s.present = r >= 40 && (k % 400) >= 30;  // ~16 % dropouts + a 30-step blackout every 400
  s.stamp = k * 20000u;
  s.sequence = k;
  s.value = last_command_state;
  if (r < 8) s.value[2] = std::numeric_limits<float>::quiet_NaN();
  if (k % 1000 < 10) s.value = {0.1f, 0.1f, 0.01f, 0.01f};  // stuck
  return s;
}

template <class S>
void hundred_thousand_faulty_steps_allocate_nothing(const std::string& blob_name) {
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
  const std::vector<std::uint8_t> bytes = read_blob(blob_name);
  auto nets = std::make_unique<CartpoleNetworks<S>>();
  ASSERT_EQ(load_cartpole_networks<S>(std::as_bytes(std::span(bytes)), *nets), Status::ok) << blob_name;
  for (int si = 0; si < kStrategyCount; ++si) {
    const ControlConfig cfg =
        configure_from_blob(apply_strategy(ControlConfig{}, static_cast<Strategy>(si)), nets->metadata);
    auto step = std::make_unique<CartpoleControlStep<S>>(nets->actor, nets->ve, nets->fallback, cfg);
    step->reset(0);
    std::uint32_t lcg = 12345;
    float checksum = 0;
    const long before = allocations();
    for (std::uint32_t k = 0; k < 100000; ++k) {
      lcg = lcg * 1664525u + 1013904223u;
      const std::uint32_t r = lcg >> 24;
      const float phase = static_cast<float>(k % 97) * 0.001f;
      const SensorSample s = faulty_sample(k, r, {phase, -phase, 0.5f * phase, 0.0f});
      const StepOutput out = step->step(s, s.stamp);
      step->acknowledge(r % 16 != 0);
      checksum += out.command;
    }
    EXPECT_EQ(allocations() - before, 0) << blob_name << ", " << to_string(static_cast<Strategy>(si));
    EXPECT_TRUE(std::isfinite(checksum));
    EXPECT_EQ(step->health().steps, 100000u);
  }
}

TEST(ControlStepAllocation, FloatCartpoleNetworksHundredThousandFaultyStepsAllocateNothing) {
  hundred_thousand_faulty_steps_allocate_nothing<float>("trained_cartpole.imb");
}

TEST(ControlStepAllocation, Fixed16CartpoleNetworksHundredThousandFaultyStepsAllocateNothing) {
  hundred_thousand_faulty_steps_allocate_nothing<Fixed16>("example_actor_fixed.imb");
}

// The counter itself must see the allocations the step would make, or the
// tests above could never fail.
TEST(ControlStepAllocation, CounterSeesAStdVector) {
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
  const long before = allocations();
  auto v = std::make_unique<std::vector<float>>(64);
  EXPECT_GE(allocations() - before, 2);
}

}  // namespace
}  // namespace imbrt
