#pragma once
// Sensor-side injectors: dropouts (independent, random bursts, scheduled
// blackouts), stuck-at, bias, noise, NaN/Inf and latency, over the channels
// of any plant profile. Seeded; each step draws the same number of random
// numbers whatever happens (dropout, burst, then one normal per channel), so
// a scenario's fault pattern does not depend on the controller under test.
#include <array>
#include <cstdint>
#include <limits>
#include <random>

#include "core/base/tick.hpp"
#include "core/plants/plant_profile.hpp"
#include "sim/det_math.hpp"
#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::fault {

template <imbrt::PlantProfile P>
struct SensorEmission {
  bool sent = false;
  imbrt::Tick stamp = 0;
  typename P::State value{};
  std::uint32_t faults = 0;  // FaultBit set
};

template <imbrt::PlantProfile P>
class SensorInjector {
 public:
  using State = typename P::State;
  static constexpr int kDim = P::kStateDim;

  // Throws std::runtime_error when a per-channel vector of `cfg` is not sized for P.
  SensorInjector(const SensorFaults& cfg, std::uint64_t seed) : cfg_(cfg), rng_(seed) {
    require_sized_for(cfg, static_cast<std::size_t>(kDim));
  }

  // `truth` is the plant state at step `k`, sampled at tick `now`.
  SensorEmission<P> emit(std::int64_t k, const State& truth, imbrt::Tick now) {
    const double u_drop = uniform_(rng_);
    const double u_burst = uniform_(rng_);
    std::array<double, kDim> noise{};
    for (double& n : noise) n = normal_(rng_);

    const int slot = static_cast<int>(k % kHistory);
    history_[slot] = truth;
    history_stamp_[slot] = now;

    SensorEmission<P> e;
    e.stamp = now;
    e.value = truth;

    if (cfg_.late.active(k) && cfg_.late_delay > 0 && k >= cfg_.late_delay) {
      const int old = static_cast<int>((k - cfg_.late_delay) % kHistory);
      e.value = history_[old];
      e.stamp = history_stamp_[old];
      e.faults |= kLate;
    }
    const bool stuck_active = cfg_.stuck.active(k);
    if (stuck_active && !stuck_was_active_) stuck_value_ = e.value;
    stuck_was_active_ = stuck_active;
    if (stuck_active) {
      for (int i = 0; i < kDim; ++i)
        if (touches(cfg_.stuck_channels, i)) e.value[i] = stuck_value_[i];
      e.faults |= kStuck;
    }
    if (cfg_.bias.active(k)) {
      for (int i = 0; i < kDim; ++i) e.value[i] += static_cast<float>(value_at(cfg_.bias_value, i));
      e.faults |= kBias;
    }
    if (cfg_.drift.active(k)) {
      // Steps since the window (this repetition of it) opened, the first one counting 1.
      const std::int64_t since = k - cfg_.drift.first;
      const std::int64_t into = (cfg_.drift.every > 0 ? since % cfg_.drift.every : since) + 1;
      for (int i = 0; i < kDim; ++i)
        e.value[i] += static_cast<float>(value_at(cfg_.drift_rate, i) * static_cast<double>(into));
      e.faults |= kBias;
    }
    if (cfg_.noise.active(k)) {
      for (int i = 0; i < kDim; ++i) e.value[i] += static_cast<float>(value_at(cfg_.noise_sigma, i) * noise[i]);
      e.faults |= kNoise;
    }
    if (cfg_.non_finite.active(k)) {
      const float bad = cfg_.non_finite_inf ? std::numeric_limits<float>::infinity()
                                            : std::numeric_limits<float>::quiet_NaN();
      for (int i = 0; i < kDim; ++i)
        if (touches(cfg_.non_finite_channels, i)) e.value[i] = bad;
      e.faults |= kNonFinite;
    }

    // Dropouts last: a dropped sample carries no other fault to the runtime.
    if (burst_left_ == 0 && cfg_.burst_length > 0 && u_burst < cfg_.burst_rate) burst_left_ = cfg_.burst_length;
    std::uint32_t dropped = 0;
    if (u_drop < cfg_.dropout_probability) dropped |= kDropout;
    if (burst_left_ > 0) {
      dropped |= kBurst;
      --burst_left_;
    }
    if (cfg_.blackout.active(k)) dropped |= kBlackout;
    if (dropped != 0) {
      e.faults = dropped;
      e.sent = false;
      return e;
    }
    e.sent = true;
    return e;
  }

 private:
  static constexpr int kHistory = 16;
  SensorFaults cfg_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  imb::det::StandardNormal normal_;
  int burst_left_ = 0;
  bool stuck_was_active_ = false;
  State stuck_value_{};
  std::array<State, kHistory> history_{};
  std::array<imbrt::Tick, kHistory> history_stamp_{};
};

}  // namespace imb::fault
