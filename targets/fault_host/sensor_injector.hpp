#pragma once
// Sensor-side injectors: dropouts (independent, random bursts, scheduled
// blackouts), stuck-at, bias, noise, NaN/Inf and latency. Seeded; each step
// draws the same number of random numbers whatever happens, so a scenario's
// fault pattern does not depend on the controller under test.
#include <array>
#include <cstdint>
#include <random>

#include "core/plants/cartpole/runtime.hpp"
#include "sim/det_math.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::fault {

struct SensorEmission {
  bool sent = false;
  imbrt::Tick stamp = 0;
  imbrt::cartpole::StateVector value{};
  std::uint32_t faults = 0;  // FaultBit set
};

class SensorInjector {
 public:
  SensorInjector(const SensorFaults& cfg, std::uint64_t seed);
  // `truth` is the plant state at step `k`, sampled at tick `now`.
  SensorEmission emit(std::int64_t k, const imbrt::cartpole::StateVector& truth, imbrt::Tick now);

 private:
  static constexpr int kHistory = 16;
  SensorFaults cfg_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  imb::det::StandardNormal normal_;
  int burst_left_ = 0;
  bool stuck_was_active_ = false;
  imbrt::cartpole::StateVector stuck_value_{};
  std::array<imbrt::cartpole::StateVector, kHistory> history_{};
  std::array<imbrt::Tick, kHistory> history_stamp_{};
};

}  // namespace imb::fault
