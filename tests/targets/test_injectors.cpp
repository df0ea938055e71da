// Injector statistics: measured rates and burst lengths agree with the
// configuration within tolerances several standard errors wide; the
// deterministic injectors do exactly what they are told.
#include <gtest/gtest.h>

#include <cmath>

#include "core/plants/cartpole/runtime.hpp"
#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/host_ports.hpp"
#include "targets/fault_host/link_injector.hpp"
#include "targets/fault_host/sensor_injector.hpp"
#include "targets/fault_host/wire_frame.hpp"

namespace imb::fault {
namespace {

using Cart = imbrt::cartpole::Profile;
constexpr int kSteps = 100000;
const imbrt::cartpole::StateVector kTruth{0.1f, 0.2f, 0.03f, -0.4f};

// Lengths of the runs of `true` in a sequence.
struct Runs {
  long count = 0, total = 0;
  bool in_run = false;
  void push(bool v) {
    if (v) {
      ++total;
      if (!in_run) ++count;
    }
    in_run = v;
  }
  double mean() const { return count ? static_cast<double>(total) / count : 0.0; }
};

TEST(SensorInjector, IndependentDropoutRateMatches) {
  for (double p : {0.05, 0.2, 0.3}) {
    SensorFaults f;
    f.dropout_probability = p;
    SensorInjector<Cart> inj(f, 42);
    long dropped = 0;
    for (int k = 0; k < kSteps; ++k) dropped += inj.emit(k, kTruth, 0).sent ? 0 : 1;
    EXPECT_NEAR(static_cast<double>(dropped) / kSteps, p, 0.01) << p;
  }
}

TEST(SensorInjector, BurstsHaveTheConfiguredLength) {
  SensorFaults f;
  f.burst_rate = 0.01;
  f.burst_length = 12;
  SensorInjector<Cart> inj(f, 7);
  Runs runs;
  for (int k = 0; k < kSteps; ++k) runs.push(!inj.emit(k, kTruth, 0).sent);
  // Back-to-back bursts merge, so every run is a whole number of bursts.
  const double expected_fraction = 12.0 / (12.0 + (1 - 0.01) / 0.01);
  EXPECT_NEAR(static_cast<double>(runs.total) / kSteps, expected_fraction, 0.02);
  EXPECT_EQ(runs.total % 12, 0);
  EXPECT_NEAR(runs.mean(), 12.0, 1.0);
}

TEST(SensorInjector, BlackoutsFollowTheSchedule) {
  SensorFaults f;
  f.blackout = {100, 25, 200};
  SensorInjector<Cart> inj(f, 1);
  for (int k = 0; k < 1000; ++k) {
    const bool expect_dark = k >= 100 && (k - 100) % 200 < 25;
    const SensorEmission<Cart> e = inj.emit(k, kTruth, 0);
    EXPECT_EQ(!e.sent, expect_dark) << k;
    if (expect_dark) {
      EXPECT_TRUE(e.faults & kBlackout);
    }
  }
}

TEST(SensorInjector, StuckRepeatsTheValueAtOnset) {
  SensorFaults f;
  f.stuck = {10, 5, 0};
  SensorInjector<Cart> inj(f, 1);
  imbrt::cartpole::StateVector at_onset{};
  for (int k = 0; k < 20; ++k) {
    imbrt::cartpole::StateVector truth = kTruth;
    truth[0] = static_cast<float>(k);
    const SensorEmission<Cart> e = inj.emit(k, truth, 0);
    if (k == 10) at_onset = e.value;
    if (k >= 10 && k < 15) {
      EXPECT_EQ(e.value, at_onset) << k;
    }
    if (k >= 15) {
      EXPECT_EQ(e.value[0], static_cast<float>(k));
    }
  }
  EXPECT_EQ(at_onset[0], 10.0f);
}

TEST(SensorInjector, NoiseHasTheConfiguredSigma) {
  SensorFaults f;
  f.noise = {0, -1, 0};
  f.noise_sigma = {0.01, 0.0, 0.002, 0.0};
  SensorInjector<Cart> inj(f, 3);
  double sum = 0, sum2 = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double d = inj.emit(k, kTruth, 0).value[2] - kTruth[2];
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / kSteps;
  EXPECT_NEAR(mean, 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(sum2 / kSteps - mean * mean), 0.002, 0.0001);
}

TEST(SensorInjector, LateSamplesCarryTheirOriginalStamp) {
  SensorFaults f;
  f.late = {50, 10, 0};
  f.late_delay = 3;
  SensorInjector<Cart> inj(f, 1);
  for (int k = 0; k < 70; ++k) {
    const imbrt::Tick now = static_cast<imbrt::Tick>(k) * 20000u;
    const SensorEmission<Cart> e = inj.emit(k, kTruth, now);
    const bool late = k >= 50 && k < 60;
    EXPECT_EQ(e.stamp, late ? now - 3 * 20000u : now) << k;
  }
}

TEST(SensorInjector, SameSeedSameFaultsOtherSeedOtherFaults) {
  SensorFaults f;
  f.dropout_probability = 0.3;
  SensorInjector<Cart> a(f, 5), b(f, 5), c(f, 6);
  int same = 0, differ = 0;
  for (int k = 0; k < 1000; ++k) {
    const bool ea = a.emit(k, kTruth, 0).sent, eb = b.emit(k, kTruth, 0).sent, ec = c.emit(k, kTruth, 0).sent;
    same += ea == eb;
    differ += ea != ec;
  }
  EXPECT_EQ(same, 1000);
  EXPECT_GT(differ, 100);
}

WireFrame sample_frame(imbrt::link::LinkSender& tx, std::uint32_t stamp) {
  imbrt::link::SensorSampleMsg m;
  m.stamp = stamp;
  m.value = wire_sample<Cart>(kTruth);
  return encode_wire_frame(tx, m);
}

// A sample frame told apart by its stamp (the injector statistics need no session).
WireFrame frame(int k) {
  imbrt::link::LinkSender tx;
  tx.start(kSensorSession);
  return sample_frame(tx, static_cast<std::uint32_t>(k));
}

// The in-process target's sensor link: a session opened on the port, then numbered samples.
struct ConnectedSensor {
  LinkSensorPort<Cart> port;
  imbrt::link::LinkSender tx;
  ConnectedSensor() {
    tx.start(kSensorSession);
    EXPECT_TRUE(port.connect(encode_wire_frame(tx, imbrt::link::HelloMsg{})));
  }
  WireFrame next(int k) { return sample_frame(tx, static_cast<std::uint32_t>(k)); }
};

TEST(LinkInjector, BernoulliLossRateMatches) {
  LinkFaults f;
  f.loss_probability = 0.1;
  LinkInjector link(f, 11);
  long lost = 0;
  for (int k = 0; k < kSteps; ++k) lost += link.transmit(frame(k)).frames.empty();
  EXPECT_NEAR(static_cast<double>(lost) / kSteps, 0.1, 0.005);
}

// A constant delay of k periods: nothing for the first k, then each period
// the frame sent k periods before, in order; not counted as a fault.
TEST(LinkInjector, DelayDeliversEachFrameKPeriodsLate) {
  LinkFaults f;
  f.delay_periods = 3;
  LinkInjector link(f, 11);
  for (int k = 0; k < 50; ++k) {
    const LinkDelivery d = link.transmit(frame(k));
    EXPECT_EQ(d.faults, 0u);
    if (k < 3) {
      EXPECT_TRUE(d.frames.empty()) << k;
    } else {
      ASSERT_EQ(d.frames.size(), 1u) << k;
      EXPECT_EQ(d.frames[0], frame(static_cast<std::uint32_t>(k - 3))) << k;
    }
  }
}

// The delay keeps the injector's draws: loss on top of a delay loses the
// same frames as without it, k periods later.
TEST(LinkInjector, DelayKeepsTheOtherFaultsDraws) {
  LinkFaults f;
  f.loss_probability = 0.3;
  LinkInjector plain(f, 5);
  f.delay_periods = 2;
  LinkInjector delayed(f, 5);
  std::vector<std::size_t> sizes;
  for (int k = 0; k < 200; ++k) {
    sizes.push_back(plain.transmit(frame(k)).frames.size());
    const LinkDelivery d = delayed.transmit(frame(k));
    if (k >= 2) {
      EXPECT_EQ(d.frames.size(), sizes[k - 2]) << k;
    }
  }
}

TEST(LinkInjector, GilbertElliottLossRateAndBurstLengthMatch) {
  LinkFaults f;
  f.gilbert_elliott = true;
  f.ge_p_good_to_bad = 0.02;
  f.ge_p_bad_to_good = 0.25;
  f.ge_loss_good = 0.0;
  f.ge_loss_bad = 1.0;
  LinkInjector link(f, 13);
  Runs runs;
  for (int k = 0; k < kSteps; ++k) runs.push(link.transmit(frame(k)).frames.empty());
  const double stationary_bad = 0.02 / (0.02 + 0.25);
  EXPECT_NEAR(static_cast<double>(runs.total) / kSteps, stationary_bad, 0.01);
  EXPECT_NEAR(runs.mean(), 1.0 / 0.25, 0.3);  // sojourn in the bad state
}

TEST(LinkInjector, BitFlipsAreCaughtByTheReceiver) {
  LinkFaults f;
  f.bit_flip_probability = 0.2;
  f.bit_flips = 3;
  LinkInjector link(f, 17);
  ConnectedSensor sensor;
  long flipped = 0, flipped_with_bad = 0, accepted_flipped = 0;
  for (int k = 0; k < 20000; ++k) {
    LinkDelivery d = link.transmit(sensor.next(k));
    const bool flip = (d.faults & kBitFlip) != 0;
    flipped += flip;
    sensor.port.deliver(std::move(d.frames));
    imbrt::cartpole::SensorSample s;
    sensor.port.read(s);
    if (flip) {
      flipped_with_bad += sensor.port.frames_bad() > 0;  // ≥ 1: a flip into a delimiter cuts a frame in two
      accepted_flipped += s.present;
    } else {  // the damage of a flip never spills into the next period
      EXPECT_EQ(sensor.port.frames_bad(), 0) << k;
      EXPECT_TRUE(s.present && s.stamp == static_cast<std::uint32_t>(k)) << k;
    }
  }
  EXPECT_NEAR(flipped / 20000.0, 0.2, 0.015);
  // 3 flips could in principle cancel (the same bit twice) into a valid frame; practically never.
  EXPECT_NEAR(static_cast<double>(flipped_with_bad), static_cast<double>(flipped), flipped * 0.01);
  EXPECT_LE(accepted_flipped, flipped / 100);
}

TEST(LinkInjector, DuplicatesAndReorderingAreCaughtBySequence) {
  LinkFaults f;
  f.duplicate_probability = 0.1;
  f.reorder_probability = 0.1;
  LinkInjector link(f, 19);
  ConnectedSensor sensor;
  long dup = 0, reordered = 0, out_of_order = 0;
  std::uint32_t last_stamp = 0;
  for (int k = 0; k < 20000; ++k) {
    LinkDelivery d = link.transmit(sensor.next(k));
    dup += (d.faults & kDuplicate) != 0;
    reordered += (d.faults & kReorder) != 0;
    sensor.port.deliver(std::move(d.frames));
    imbrt::cartpole::SensorSample s;
    sensor.port.read(s);
    out_of_order += sensor.port.frames_out_of_order();
    EXPECT_EQ(sensor.port.frames_bad(), 0) << k;
    if (s.present) {
      EXPECT_TRUE(k == 0 || s.stamp > last_stamp) << k;  // only ever a newer sample
      last_stamp = s.stamp;
    }
  }
  EXPECT_NEAR(reordered / 20000.0, 0.1 * 0.9, 0.01);  // a held frame blocks the next reorder
  EXPECT_GT(dup, 1000);
  EXPECT_EQ(out_of_order, dup + reordered);  // every extra or late frame is dropped
}

TEST(LossyActuatorPort, LossRateMatchesAndHoldsThePreviousCommand) {
  LossyActuatorPort port(0.1, 23);
  long lost = 0;
  for (int k = 0; k < kSteps; ++k) {
    const float before = port.applied();
    const bool ack = port.write(static_cast<float>(k % 3) * 0.1f);
    if (!ack) {
      ++lost;
      EXPECT_EQ(port.applied(), before);
    }
  }
  EXPECT_NEAR(static_cast<double>(lost) / kSteps, 0.1, 0.005);
}

TEST(SensorInjector, DriftGrowsByItsRateEveryStepOfItsWindowAndRestarts) {
  SensorFaults f;
  f.drift = {10, 5, 20};  // steps 10..14, 30..34, ...
  f.drift_rate = {0.0, 0.0, 0.001, 0.0};
  SensorInjector<Cart> inj(f, 3);
  for (int k = 0; k < 40; ++k) {
    const SensorEmission e = inj.emit(k, kTruth, 0);
    const std::int64_t into = k >= 30 ? k - 30 + 1 : k - 10 + 1;
    const bool active = (k >= 10 && k < 15) || (k >= 30 && k < 35);
    const float expected = active ? static_cast<float>(kTruth[2] + static_cast<float>(0.001 * into)) : kTruth[2];
    EXPECT_FLOAT_EQ(e.value[2], expected) << k;
    EXPECT_EQ(e.value[0], kTruth[0]) << k;
    EXPECT_EQ((e.faults & kBias) != 0, active) << k;
  }
}

}  // namespace
}  // namespace imb::fault
