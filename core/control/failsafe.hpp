#pragma once
// Failsafe state machine, in the spirit of PX4's commander failsafe framework:
// modes ordered by severity, one clear condition per escalation, debounces and
// trust restoration as explicit counters, and time passed in as an argument.
// failsafe_update is a pure function (state, inputs, now) -> state, so every
// transition can be tested by stepping simulated time.
//
//   nominal   — the actor runs on validated measurements
//   bridging  — samples are missing/rejected: the actor runs on the VE's
//               dead-reckoned state, for at most bridge_horizon_ticks
//   fallback  — bridging ran out, or the state left the safety envelope
//               (runtime performance guard): a linear state-feedback
//               controller takes over (Simplex)
//   safe_stop — no good data for stop_horizon_ticks, or the state is beyond
//               the plant's limits: brake the cart
#include <array>
#include <cstdint>

#include "core/base/choose.hpp"
#include "core/base/tick.hpp"

namespace imbrt {

enum class Mode : std::uint8_t { nominal = 0, bridging = 1, fallback = 2, safe_stop = 3 };
inline constexpr int kModeCount = 4;

constexpr const char* to_string(Mode m) {
  switch (m) {
    case Mode::nominal: return "nominal";
    case Mode::bridging: return "bridging";
    case Mode::fallback: return "fallback";
    case Mode::safe_stop: return "safe_stop";
  }
  return "unknown";
}

// Default horizons in control periods; failsafe_defaults() turns them into
// ticks for a plant's period (the blob's metadata may override the bridge).
inline constexpr std::uint32_t kDefaultBridgePeriods = 50;
inline constexpr std::uint32_t kDefaultStopPeriods = 150;

struct FailsafeConfig {
  std::uint32_t bridge_horizon_ticks = 0;  // longest dead reckoning without a good sample
  std::uint32_t stop_horizon_ticks = 0;    // no good sample for this long: safe stop
  std::uint16_t bridge_debounce = 1;    // consecutive bad samples before leaving nominal
  std::uint16_t envelope_debounce = 2;  // consecutive steps outside the safety envelope
  std::uint16_t limit_debounce = 1;     // consecutive steps beyond the plant's limits
  std::uint16_t trust_samples = 5;      // consecutive good samples to restore trust
  std::uint16_t settle_steps = 25;      // steps inside the recovery envelope before fallback → nominal
  // Escalate only when it helps (docs/failsafe.md): data lost with the plant
  // at rest and a small last command → hold that command for the outage
  // instead of acting on the dead reckoning; the bridging horizon and the
  // envelope and the plant's limits (all judged on that dead reckoning) do
  // not escalate a hold; the stop horizon still does. The first good sample
  // ends it.
  bool hold_at_rest = false;
};

constexpr FailsafeConfig failsafe_defaults(std::uint32_t period_ticks) {
  FailsafeConfig c;
  c.bridge_horizon_ticks = kDefaultBridgePeriods * period_ticks;
  c.stop_horizon_ticks = kDefaultStopPeriods * period_ticks;
  return c;
}

struct FailsafeInputs {
  bool sample_good = false;        // this period's sample passed validation
  bool outside_envelope = false;   // the estimate left the safety envelope
  bool inside_recovery = false;    // the estimate is well inside (tighter recovery envelope)
  bool beyond_limits = false;      // the estimate is beyond the plant's hard limits
  bool at_rest = false;            // the estimate inside the rest box and the last command small
};

struct FailsafeState {
  Mode mode = Mode::nominal;
  Tick last_good_tick = 0;
  bool had_good = false;            // until the first good sample, "since good" counts from start
  std::uint16_t bad_streak = 0;
  std::uint16_t good_streak = 0;
  std::uint16_t envelope_streak = 0;
  std::uint16_t limit_streak = 0;
  std::uint16_t settle_streak = 0;
  bool stop_latched = false;        // safe stop entered because of the plant's limits
  bool holding = false;             // this outage began at rest: the last command is held
};

namespace failsafe_detail {
// Arithmetic and selects rather than branches: the update does the same work
// in every mode (docs/embedded-cost.md, "Constant time").
constexpr std::uint16_t bump(std::uint16_t v, bool condition) {
  return static_cast<std::uint16_t>((v + (v != 0xFFFFu)) * condition);
}
constexpr Mode more_severe(Mode a, Mode b) {
  const auto ua = static_cast<std::uint8_t>(a), ub = static_cast<std::uint8_t>(b);
  return static_cast<Mode>(choose_bits(ua >= ub, ua, ub));
}
constexpr Mode mode_if(bool condition, Mode m) {
  return static_cast<Mode>(choose_bits(condition, static_cast<std::uint8_t>(m), 0u));
}
}  // namespace failsafe_detail

// `start_tick` seeds last_good_tick so that a runtime that never sees a good
// sample still escalates on time.
constexpr FailsafeState failsafe_initial(Tick start_tick) {
  FailsafeState s;
  s.last_good_tick = start_tick;
  return s;
}

constexpr FailsafeState failsafe_update(const FailsafeConfig& cfg, const FailsafeState& prev,
                                        const FailsafeInputs& in, Tick now) {
  using failsafe_detail::bump;
  using failsafe_detail::more_severe;
  using failsafe_detail::mode_if;
  FailsafeState s = prev;
  s.good_streak = bump(prev.good_streak, in.sample_good);
  s.bad_streak = bump(prev.bad_streak, !in.sample_good);
  s.envelope_streak = bump(prev.envelope_streak, in.outside_envelope);
  // A hold does not judge the limits on its dead reckoning (see below).
  s.limit_streak = bump(prev.limit_streak, in.beyond_limits & !(prev.holding & !in.sample_good));
  s.settle_streak = bump(prev.settle_streak, in.inside_recovery & in.sample_good);
  s.last_good_tick = choose_bits(in.sample_good, now, prev.last_good_tick);
  s.had_good = prev.had_good | in.sample_good;
  const std::uint32_t since_good = elapsed_ticks(now, s.last_good_tick);
  const bool trusted = s.good_streak >= cfg.trust_samples;

  // Escalation: the most severe condition that holds wins; a mode is never
  // lowered by escalation, only by the explicit recovery rules below.
  s.stop_latched = prev.stop_latched | (s.limit_streak >= cfg.limit_debounce);
  // A hold begins where nominal would enter bridging at rest and lasts while
  // no mode beyond bridging is reached.
  const bool entering = (prev.mode == Mode::nominal) & (s.bad_streak >= cfg.bridge_debounce);
  // It ends with the first good sample: the actor acts on measurements again.
  const bool holding = cfg.hold_at_rest & !in.sample_good &
                       ((entering & in.at_rest) | (prev.holding & (prev.mode == Mode::bridging)));
  const Mode target = more_severe(
      more_severe(mode_if(s.bad_streak >= cfg.bridge_debounce, Mode::bridging),
                  mode_if((!holding) & ((since_good > cfg.bridge_horizon_ticks) |
                                      (s.envelope_streak >= cfg.envelope_debounce)),
                          Mode::fallback)),
      mode_if((since_good > cfg.stop_horizon_ticks) | s.stop_latched, Mode::safe_stop));
  Mode next = more_severe(prev.mode, target);

  // Recovery: trust is restored slowly, one level of evidence per mode:
  // bridging → nominal once trusted; fallback → nominal once trusted and
  // settled inside the recovery envelope; safe stop → fallback once trusted
  // (a stop caused by the limits is latched: its target stays safe stop).
  const bool settled = trusted & (s.settle_streak >= cfg.settle_steps);
  const std::array<bool, kModeCount> may_lower{false, trusted, settled, trusted};
  constexpr std::array<Mode, kModeCount> lowered_to{Mode::nominal, Mode::nominal, Mode::nominal, Mode::fallback};
  const int from = static_cast<int>(prev.mode);
  const bool recovering = (next == prev.mode) & (target < prev.mode) & may_lower[from];
  next = static_cast<Mode>(choose_bits(recovering, static_cast<std::uint8_t>(lowered_to[from]),
                                       static_cast<std::uint8_t>(next)));
  s.mode = next;
  s.holding = holding & (next == Mode::bridging);
  return s;
}

}  // namespace imbrt
