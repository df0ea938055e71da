#pragma once
// Sample validation: decides whether a sensor sample may be trusted as the
// state. Checks run in a fixed order and all of them run in bounded time
// (a fixed number of components, no data-dependent loops). The first failing
// check names the verdict, so the health record can count rejections by cause.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/base/choose.hpp"
#include "core/base/finite.hpp"
#include "core/control/sample.hpp"
#include "core/base/tick.hpp"

namespace imbrt {

enum class Verdict : std::uint8_t {
  good = 0,
  missing,      // nothing arrived
  stale,        // arrived, but older than max_age (a late sample)
  non_finite,   // NaN or Inf in some component
  out_of_range, // beyond what the physical sensor can report
  rate,         // moved faster than the plant can move since the last good sample
  residual,     // inconsistent with the VE's prediction (one step, or summed over steps)
  frozen,       // bit-identical to the previous samples for too long (stuck sensor)
};
inline constexpr int kVerdictCount = 8;

constexpr const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::good: return "good";
    case Verdict::missing: return "missing";
    case Verdict::stale: return "stale";
    case Verdict::non_finite: return "non_finite";
    case Verdict::out_of_range: return "out_of_range";
    case Verdict::rate: return "rate";
    case Verdict::residual: return "residual";
    case Verdict::frozen: return "frozen";
  }
  return "unknown";
}

template <class Plant>
struct ValidatorConfigT {
  using StateVector = typename Plant::State;
  bool enabled = true;          // false: every sample that arrives is "good" (no detection)
  bool check_residual = true;   // needs a VE prediction
  std::uint32_t max_age_ticks = Plant::kMaxSampleAgeUs;  // > one period of transport delay is late
  StateVector range_abs = Plant::kSensorRangeAbs;  // sensor's physical measuring range
  StateVector max_step = Plant::kMaxStep;          // plausible change per period
  StateVector residual_abs = Plant::kResidualAbs;  // one-step VE residual bound
  float residual_growth = 0.5f;  // bound widens by this fraction per period without a good sample
  // Leaky sum of the signed one-step residuals of accepted samples: a sensor
  // stuck on one channel, or drifting, leaves a small residual of constant
  // sign every step, which the one-step bound misses and the sum does not.
  float drift_decay = 0.9f;
  StateVector drift_abs = Plant::kDriftAbs;
  std::uint16_t frozen_samples = 4;  // this many bit-identical samples in a row = stuck
};

// Remembers the last good sample and the run of identical samples; the
// checks themselves are pure given that memory.
template <class Plant>
class SampleValidatorT {
  static constexpr int kStateDim = Plant::kStateDim;
  using StateVector = typename Plant::State;
  using SensorSample = SensorSampleT<Plant>;
  using ValidatorConfig = ValidatorConfigT<Plant>;

 public:
  struct Result {
    Verdict verdict = Verdict::missing;
    float residual_max = 0;  // max over components of |z - prediction| / bound (0 if not computed)
  };

  // `prediction` is the VE's one-step prediction of the state at this
  // sample; `periods_since_good` is how many control periods ago the last
  // good sample was taken (1 in steady state).
  Result check(const ValidatorConfig& cfg, const SensorSample& s, const StateVector& prediction,
               std::uint32_t periods_since_good, Tick now) {
    return check(cfg, s, s.value, false, prediction, periods_since_good, now);
  }
  // `value` is the sample brought to now (latency compensation, control_step.hpp):
  // the rate, residual and drift checks, and the accepted state, use it; the
  // finite, range and frozen checks use what the sensor reported.
  // `beyond_history`: too old to be brought to now, so stale.
  //
  // Constant time: every check runs on every call, whether a sample arrived,
  // is refused early or validation is off; the verdict and the memory updates
  // are selected afterwards (docs/embedded-cost.md, "Constant time").
  Result check(const ValidatorConfig& cfg, const SensorSample& s, const StateVector& value, bool beyond_history,
               const StateVector& prediction, std::uint32_t periods_since_good, Tick now) {
    return commit(cfg, s, value, evaluate(cfg, s, value, beyond_history, prediction, periods_since_good, now));
  }

  // check() in two halves: what it would decide, without touching the memory,
  // and the memory update for one such decision. The control step evaluates
  // a sample against two references and commits the one that applies.
  // `residual_exempt`: this sample is not judged against `prediction` (the
  // control step's hold, failsafe.hpp), as if check_residual were off.
  struct Evaluation {
    Result result;
    StateVector drift{};
    std::uint16_t identical_run = 0;
  };
  Evaluation evaluate(const ValidatorConfig& cfg, const SensorSample& s, const StateVector& value,
                      bool beyond_history, const StateVector& prediction, std::uint32_t periods_since_good,
                      Tick now, bool residual_exempt = false) const {
    const bool present = s.present;
    Evaluation e;
    const bool same_as_previous = have_previous_ & bit_equal(s.value, previous_);
    const std::uint32_t run = choose_bits(same_as_previous, saturating_inc(identical_run_), 1u);
    e.identical_run = static_cast<std::uint16_t>(choose_bits(present, run, identical_run_));
    e.drift = drift_;
    float residual_max = 0;
    const std::uint32_t checks = classify(cfg, s, value, prediction, periods_since_good, now, e.identical_run,
                                          cfg.check_residual & !residual_exempt, residual_max, e.drift);
    // One bit per failed check at the bit of its verdict; the lowest set bit
    // names the verdict (the enumerators are in check order), none = good.
    const std::uint32_t failed = static_cast<std::uint32_t>(!present) << bit(Verdict::missing) |
                                 static_cast<std::uint32_t>(cfg.enabled) * checks |
                                 static_cast<std::uint32_t>(cfg.enabled & beyond_history) << bit(Verdict::stale);
    e.result.verdict = verdict_of(failed);
    // The residual counts only when the checks got that far.
    const bool residual_computed = cfg.enabled & ((failed & kAgeOrFinite) == 0);
    e.result.residual_max = choose(residual_computed, residual_max, 0.0f);
    return e;
  }
  // `value` as given to evaluate(): the state accepted if the verdict is good.
  Result commit(const ValidatorConfig& cfg, const SensorSample& s, const StateVector& value, const Evaluation& e) {
    const bool present = s.present;
    identical_run_ = e.identical_run;
    have_previous_ = have_previous_ | present;
    const bool good = e.result.verdict == Verdict::good;
    const bool refused = present & !good;
    const bool sum_on = good & cfg.enabled;
    for (int i = 0; i < kStateDim; ++i) {
      previous_[i] = choose(present, s.value[i], previous_[i]);
      last_good_[i] = choose(good, value[i], last_good_[i]);
      // A refusal restarts the sum from the next accepted sample.
      drift_[i] = choose(refused, 0.0f, choose(sum_on, e.drift[i], drift_[i]));
    }
    have_good_ = have_good_ | good;
    return e.result;
  }

  bool has_good() const { return have_good_; }
  const StateVector& last_good() const { return last_good_; }
  void reset() { *this = SampleValidatorT{}; }

 private:
  // Verdicts in the order the checks run (the first failure names the verdict).
  static_assert(static_cast<int>(Verdict::good) == 0 && static_cast<int>(Verdict::missing) == 1 &&
                    static_cast<int>(Verdict::stale) == 2 && static_cast<int>(Verdict::non_finite) == 3 &&
                    static_cast<int>(Verdict::out_of_range) == 4 && static_cast<int>(Verdict::rate) == 5 &&
                    static_cast<int>(Verdict::residual) == 6 && static_cast<int>(Verdict::frozen) == 7,
                "verdict_of: enumerators in check order");
  static constexpr int bit(Verdict v) { return static_cast<int>(v); }
  static constexpr std::uint32_t kAgeOrFinite = 1u << bit(Verdict::missing) | 1u << bit(Verdict::stale) |
                                                1u << bit(Verdict::non_finite);
  static Verdict verdict_of(std::uint32_t failed) {
    // Bit 8 stands for "none failed": countr_zero is then 8, and 8 & 7 = good.
    return static_cast<Verdict>(std::countr_zero(failed | 1u << 8) & 7);
  }

  // Every check on every component, no early exit (`&` on bools: no
  // short-circuit to branch on). Returns bit(v) set for each failed check v.
  std::uint32_t classify(const ValidatorConfig& cfg, const SensorSample& s, const StateVector& value,
                         const StateVector& prediction, std::uint32_t periods_since_good, Tick now,
                         std::uint16_t identical_run, bool check_residual, float& residual_max,
                         StateVector& drift) const {
    const bool fresh = elapsed_ticks(now, s.stamp) <= cfg.max_age_ticks;
    bool finite = true, in_range = true, rate_ok = true, residual_ok = true;
    // Clamp the gap so that the widening factor stays bounded.
    const float gap = static_cast<float>(periods_since_good < 1000u ? periods_since_good : 1000u);
    const float widen = 1.0f + cfg.residual_growth * (gap > 1.0f ? gap - 1.0f : 0.0f);
    const bool consecutive = periods_since_good <= 1;
    for (int i = 0; i < kStateDim; ++i) {
      finite = finite & is_finite(s.value[i]);
      in_range = in_range & (std::fabs(s.value[i]) <= cfg.range_abs[i]);
      const float z = value[i];
      rate_ok = rate_ok & (!have_good_ | (std::fabs(z - last_good_[i]) <= cfg.max_step[i] * gap));
      const float bound = cfg.residual_abs[i] * widen;
      const float ratio = std::fabs(z - prediction[i]) / bound;
      // NaN compares false: an unusable prediction does not reject a sample.
      residual_max = choose(ratio > residual_max, ratio, residual_max);
      residual_ok = residual_ok & !(ratio > 1.0f);
      // The sum only runs over consecutive samples: after a gap the
      // prediction has been dead-reckoned and its error is not the sensor's.
      const float d = choose(have_good_ & consecutive, cfg.drift_decay * drift[i] + (z - prediction[i]), 0.0f);
      drift[i] = choose(is_finite(d), d, 0.0f);
      residual_ok = residual_ok & !(std::fabs(drift[i]) > cfg.drift_abs[i]);
    }
    return static_cast<std::uint32_t>(!fresh) << bit(Verdict::stale) |
           static_cast<std::uint32_t>(!finite) << bit(Verdict::non_finite) |
           static_cast<std::uint32_t>(!in_range) << bit(Verdict::out_of_range) |
           static_cast<std::uint32_t>(!rate_ok) << bit(Verdict::rate) |
           static_cast<std::uint32_t>(check_residual & have_good_ & !residual_ok) << bit(Verdict::residual) |
           static_cast<std::uint32_t>(identical_run >= cfg.frozen_samples) << bit(Verdict::frozen);
  }

  // Compares all the bits of every component (memcmp stops at the first difference).
  static bool bit_equal(const StateVector& a, const StateVector& b) {
    std::uint32_t differ = 0;
    for (int i = 0; i < kStateDim; ++i) differ |= std::bit_cast<std::uint32_t>(a[i]) ^ std::bit_cast<std::uint32_t>(b[i]);
    return differ == 0;
  }
  static std::uint32_t saturating_inc(std::uint16_t v) { return v + static_cast<std::uint32_t>(v != 0xFFFFu); }

  StateVector last_good_{};
  StateVector previous_{};
  StateVector drift_{};
  bool have_good_ = false;
  bool have_previous_ = false;
  std::uint16_t identical_run_ = 0;
};

}  // namespace imbrt
