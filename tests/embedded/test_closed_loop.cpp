// One closed-loop episode on the machine the tests run on (x86-64, or
// aarch64 under qemu-aarch64): the trained blob's actor, VE and LQR fallback
// in core/'s control step around the simulated cart-pole, 2000 steps with a
// 0.5 s sensor blackout every 4 s, as targets/mps2/fw_control_loop.cpp does
// on the microcontroller. The pole must stay up and the VE bridge every blackout.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"
#include "sim/cartpole.hpp"

namespace imbrt {
namespace {
using namespace cartpole;  // the plant this test runs

constexpr int kSteps = 2000;
constexpr int kBlackoutEvery = 200;
constexpr int kBlackoutLength = 25;

TEST(ClosedLoop, TrainedFloatBlobBalancesThroughBlackouts) {
  std::ifstream in(std::string(IMBRT_TEST_DATA_DIR) + "/trained_cartpole.imb", std::ios::binary);
  const std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(chars.empty()) << "tests/data/trained_cartpole.imb missing";
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(chars.data()), chars.size());
  static CartpoleNetworks<float> nets;
  ASSERT_EQ(load_cartpole_networks(bytes, nets), Status::ok);
  const ControlConfig cfg =
      apply_strategy(configure_from_blob(ControlConfig{}, nets.metadata), Strategy::ve_bridging);
  CartpoleControlStep<float> control(nets.actor, nets.ve, nets.fallback, cfg);

  imb::plant::CartPole plant;
  plant.reset(imb::plant::CartPoleState{0.05, 0.0, 0.03, 0.0});
  Tick now = 0xFFF00000u;  // wraps during the episode on purpose
  control.reset(now);
  int survived = 0;
  for (int k = 0; k < kSteps; ++k) {
    const auto& s = plant.state();
    SensorSample sample;
    sample.present = (k % kBlackoutEvery) >= kBlackoutLength || k < kBlackoutEvery;
    sample.sequence = static_cast<std::uint32_t>(k);
    sample.stamp = now;
    sample.value = {static_cast<float>(s.x), static_cast<float>(s.x_dot), static_cast<float>(s.theta),
                    static_cast<float>(s.theta_dot)};
    const StepOutput out = control.step(sample, now);
    ASSERT_TRUE(std::isfinite(out.command)) << "step " << k;
    now += cfg.period_ticks;
    if (plant.step(out.command).terminated) break;
    ++survived;
  }
  EXPECT_EQ(survived, kSteps);
  const auto bridging = control.health().steps_in_mode[static_cast<int>(Mode::bridging)];
  EXPECT_GE(bridging, static_cast<unsigned>((kSteps - 1) / kBlackoutEvery * kBlackoutLength));
}

}  // namespace
}  // namespace imbrt
