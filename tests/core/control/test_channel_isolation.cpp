// Per-channel fault isolation (core/control/channel_isolation.hpp): which
// channel is wrong, a bias learned and subtracted, noise spikes bridged over
// without learning, re-admission, and no isolation without a reference.
#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "core/control/channel_isolation.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/plants/pendulum/profile.hpp"

namespace imbrt {
namespace {

using Plant = cartpole::Profile;
using Isolator = ChannelIsolatorT<Plant>;
using Config = IsolationConfigT<Plant>;
using State = Plant::State;

constexpr State kBound{0.02f, 0.08f, 0.02f, 0.08f};
constexpr State kTruth{0.1f, 0.2f, 0.01f, -0.3f};

// One consecutive sample `z` against a perfect prediction of the truth; the
// decision is committed as accepted. `began` counts the samples on which a
// channel began to be predicted.
Isolator::Decision feed(Isolator& iso, const Config& cfg, const State& z, bool consecutive = true,
                        int* began = nullptr) {
  const Isolator::Decision d = iso.evaluate(cfg, z, kTruth, kBound, consecutive);
  const bool b = iso.commit(cfg, d, kTruth, Plant::kSensorRangeAbs, true);
  if (began != nullptr) *began += b ? 1 : 0;
  return d;
}

State with(State s, int i, float add) {
  s[static_cast<std::size_t>(i)] += add;
  return s;
}

TEST(ChannelIsolation, AConsistentSampleIsMeasuredWhole) {
  Isolator iso;
  const auto d = feed(iso, Config{}, with(kTruth, 0, 0.005f));
  EXPECT_EQ(d.predicted_count, 0);
  EXPECT_FLOAT_EQ(d.fused[0], kTruth[0] + 0.005f);
}

TEST(ChannelIsolation, AStepBiasIsPinnedOnItsChannelLearnedAndSubtracted) {
  Isolator iso;
  const Config cfg;
  const float bias = 0.05236f;  // 3° on θ: 2.6 bounds
  const State z = with(kTruth, Plant::kTheta, bias);
  int began = 0;
  const auto first = feed(iso, cfg, z, true, &began);
  ASSERT_TRUE(first.is_predicted(Plant::kTheta));
  EXPECT_EQ(first.predicted_count, 1) << "only θ is blamed";
  EXPECT_FLOAT_EQ(first.fused[Plant::kTheta], kTruth[Plant::kTheta]) << "θ predicted, not measured";
  EXPECT_FLOAT_EQ(first.fused[Plant::kX], kTruth[Plant::kX]) << "the healthy channels are measured";
  int readmitted_at = -1;
  for (int k = 1; k < 200 && readmitted_at < 0; ++k)
    if (!feed(iso, cfg, z, true, &began).is_predicted(Plant::kTheta)) readmitted_at = k;
  ASSERT_GT(readmitted_at, 0) << "a constant offset must be re-admitted";
  EXPECT_LT(readmitted_at, 60);
  EXPECT_NEAR(iso.offset()[Plant::kTheta], bias, 0.5f * kBound[Plant::kTheta]);
  const auto after = feed(iso, cfg, z, true, &began);
  EXPECT_NEAR(after.fused[Plant::kTheta], kTruth[Plant::kTheta], 0.5f * kBound[Plant::kTheta])
      << "re-admitted with the offset subtracted";
  EXPECT_EQ(began, 1) << "one isolation, from the first biased sample to re-admission";
}

TEST(ChannelIsolation, TheOffsetIsLearnedBackWhenTheBiasGoesAway) {
  Isolator iso;
  const Config cfg;
  const State biased = with(kTruth, Plant::kX, 0.3f);
  for (int k = 0; k < 200; ++k) feed(iso, cfg, biased);
  ASSERT_NEAR(iso.offset()[Plant::kX], 0.3f, 0.01f);
  for (int k = 0; k < 200; ++k) feed(iso, cfg, kTruth);
  EXPECT_NEAR(iso.offset()[Plant::kX], 0.0f, 0.01f);
  EXPECT_FALSE(feed(iso, cfg, kTruth).is_predicted(Plant::kX));
}

TEST(ChannelIsolation, ANoiseSpikeIsBridgedOverWithoutLearningAnOffset) {
  Isolator iso;
  const Config cfg;
  // 1.5 bounds once: beyond the bound (predicted), not persistent (not learned).
  const auto spike = feed(iso, cfg, with(kTruth, Plant::kThetaDot, 1.5f * kBound[Plant::kThetaDot]));
  EXPECT_TRUE(spike.is_predicted(Plant::kThetaDot));
  EXPECT_EQ(iso.offset()[Plant::kThetaDot], 0.0f);
  int predicted_after = 0;
  for (int k = 0; k < 5; ++k) predicted_after += feed(iso, cfg, kTruth).predicted_count;
  EXPECT_LE(predicted_after, 1) << "re-admitted as soon as the evidence has decayed";
  EXPECT_EQ(iso.offset()[Plant::kThetaDot], 0.0f);
}

TEST(ChannelIsolation, NoReferenceNoIsolation) {
  Isolator iso;
  const Config cfg;
  const State z = with(kTruth, Plant::kTheta, 0.1f);
  const auto gap = feed(iso, cfg, z, /*consecutive=*/false);
  EXPECT_FALSE(gap.applied);
  EXPECT_EQ(gap.predicted_count, 0);
  EXPECT_FLOAT_EQ(gap.fused[Plant::kTheta], z[Plant::kTheta]) << "passed through for the validator to judge";
  // Every channel off at once: no healthy channel to anchor a prediction.
  const auto all = feed(iso, cfg, State{1.0f, 2.0f, 0.5f, 3.0f});
  EXPECT_FALSE(all.applied);
  Config off;
  off.enabled = false;
  EXPECT_FALSE(feed(iso, off, z).applied);
}

TEST(ChannelIsolation, TheOffsetNeverExceedsTheSensorRange) {
  Isolator iso;
  const Config cfg;
  // 10 m on x, twice what the sensor can report (4.8 m): learned up to the range, not beyond.
  for (int k = 0; k < 300; ++k) feed(iso, cfg, with(kTruth, Plant::kX, 10.0f));
  EXPECT_EQ(iso.offset()[Plant::kX], Plant::kSensorRangeAbs[Plant::kX]);
}

TEST(ChannelIsolation, ANonFiniteChannelIsNoEvidence) {
  Isolator iso;
  const Config cfg;
  State z = kTruth;
  z[Plant::kTheta] = std::numeric_limits<float>::quiet_NaN();
  const auto d = feed(iso, cfg, z);
  EXPECT_EQ(d.predicted_count, 0);
  EXPECT_EQ(iso.offset()[Plant::kTheta], 0.0f) << "the offset never becomes NaN";
}

// Isolation is each plant's choice: the cart-pole opts in, a plant that says
// nothing (the pendulum) refuses whole samples as before, and the config's
// default follows the plant.
TEST(ChannelIsolation, IsAPlantsOptIn) {
  static_assert(isolates_channels<cartpole::Profile>());
  static_assert(!isolates_channels<pendulum::Profile>());
  EXPECT_TRUE(IsolationConfigT<cartpole::Profile>{}.enabled);
  EXPECT_FALSE(IsolationConfigT<pendulum::Profile>{}.enabled);
}

}  // namespace
}  // namespace imbrt
