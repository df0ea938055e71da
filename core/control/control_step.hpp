#pragma once
// One control period: sensor sample in, actuator command out.
//
//   bring a late sample to the period before now (VE through the older
//            actions of the history; nothing to do for a one-period history)
//   validate a late sample there, against the previous step's estimate
//   one VE pass with the last APPLIED action, from the late sample if it was
//            accepted, else from the estimate: the prediction and the last
//            step of the latency propagation in one evaluation
//   validate a current sample against that prediction (both validations run
//            every cycle; the one that applies is committed)
//   estimate (the measurement, or per MissingPolicy the prediction / last good)
//   failsafe (pure state machine, time passed in)
//   control  (actor, fallback and brake all evaluated every cycle; the mode selects)
//   shape    (sanitise, clamp, rate-limit)
//
// Every cycle does the same bounded work whatever the mode: no heap, no
// exceptions, no data-dependent loops. The networks are held by reference and
// only need `forward(const std::array<float, kIn>&, std::array<float, kOut>&) const`
// in physical units, so the step is the same for float and fixed-point models.
#include <array>
#include <cmath>
#include <cstdint>

#include "core/base/choose.hpp"
#include "core/base/finite.hpp"
#include "core/control/actuator_stage.hpp"
#include "core/control/channel_isolation.hpp"
#include "core/control/control_config.hpp"
#include "core/control/failsafe.hpp"
#include "core/control/health.hpp"
#include "core/control/sample.hpp"
#include "core/base/tick.hpp"
#include "core/control/validator.hpp"

namespace imbrt {

template <class Plant>
struct StepOutputT {
  float command = 0;  // what to write to the actuator (finite, shaped)
  Mode mode = Mode::nominal;
  Verdict verdict = Verdict::missing;
  typename Plant::State estimate{};
  typename Plant::State prediction{};  // the step's one VE pass: from the previous estimate, or from an accepted late sample
};

// Plant is a plant profile (core/plants/<plant>/profile.hpp).
template <class Plant, class Actor, class Ve, class Fallback>
class ControlStepT {
  static constexpr int kStateDim = Plant::kStateDim;
  using StateVector = typename Plant::State;
  using SensorSample = SensorSampleT<Plant>;
  using ControlConfig = ControlConfigT<Plant>;
  using EnvelopeConfig = EnvelopeConfigT<Plant>;
  using StepOutput = StepOutputT<Plant>;

  static_assert(Actor::kIn == kStateDim && Actor::kOut == 1, "actor: state → action");
  static_assert(Ve::kIn == kStateDim + 1 && Ve::kOut == kStateDim, "VE: (state, action) → state");
  static_assert(Fallback::kIn == kStateDim && Fallback::kOut == 1, "fallback: state → action");
  static_assert(Plant::kMaxLagPeriods >= 0, "latency history: whole periods, ≥ 0");

 public:
  // VE evaluations in every step: the propagation through all but the newest
  // action of the history (always run), then the one pass.
  static constexpr int kLagHistory = Plant::kMaxLagPeriods;
  static constexpr int kVeEvaluationsPerStep = kLagHistory > 1 ? kLagHistory : 1;

  ControlStepT(const Actor& actor, const Ve& ve, const Fallback& fallback, const ControlConfig& cfg)
      : actor_(actor), ve_(ve), fallback_(fallback), cfg_(cfg) {}

  // Starts another run at `now`; the first good sample initialises the estimate.
  // Optional before the first step: a step never reset starts its run at the
  // first step's tick, so a freshly built step is ready (no stale timers).
  void reset(Tick now) {
    started_ = true;
    validator_.reset();
    isolator_.reset();
    failsafe_ = failsafe_initial(now);
    estimate_ = {};
    have_estimate_ = false;
    applied_ = 0;
    applied_before_ = 0;
    applied_history_ = {};
    blend_ = 0;
    health_ = {};
  }

  StepOutput step(const SensorSample& sample, Tick now) {
    if (!started_) reset(now);
    StepOutput out;
    remember_applied();
    const std::uint32_t lag = lag_periods(sample, now);
    const bool beyond = sample.present & (lag > static_cast<std::uint32_t>(kLagHistory));
    const bool late = sample.present & (lag >= 1) & !beyond;
    const std::uint32_t since_good = elapsed_ticks(now, failsafe_.last_good_tick);
    const std::uint32_t periods =
        (since_good + cfg_.period_ticks / 2) / (cfg_.period_ticks == 0 ? 1 : cfg_.period_ticks);
    const std::uint32_t gap = choose_bits(periods < 1, 1u, periods);

    // A late sample is judged one period before now, against the estimate
    // for that period (the previous step's); the one pass then starts from
    // it if it was accepted. A current sample is judged against the pass
    // from the estimate. Both judgements run every cycle; the one that
    // applies is picked by index, not by a branch.
    // Each judgement first isolates channels against its reference
    // (channel_isolation.hpp): the validator then judges the fused sample,
    // faulty channels replaced by their prediction, offsets subtracted.
    // (No reference before the first estimate: the first sample is taken whole.)
    const bool consecutive = (gap <= 1) & have_estimate_;
    // The sample that ends a hold is not judged against the hold's dead
    // reckoning (failsafe.hpp: nothing acted on it; measured: at 100 steps
    // from rest the returning samples were refused and the stop horizon
    // dropped the pole, 0 % against hold-last's 82 %).
    const bool holding = failsafe_.holding & cfg_.failsafe_enabled;
    const JudgeContext ctx{&sample, gap, now, beyond, consecutive, holding};
    std::array<Judgement, 2> judgements;  // [0] the current sample, [1] the late one (picked by choose_ref)
    const StateVector before_now = bring_to_previous_period(sample, lag);
    judge_sample(judgements[1], ctx, before_now, estimate_);
    const bool from_sample = late & (judgements[1].check.result.verdict == Verdict::good);
    out.prediction = ve_pass(choose_ref(from_sample, judgements[1].iso.fused, estimate_));
    judge_sample(judgements[0], ctx, sample.value, out.prediction);
    const Judgement& judged = choose_ref(late, judgements[1], judgements[0]);
    const StateVector& judged_reference = choose_ref(late, estimate_, out.prediction);
    const auto checked = validator_.commit(cfg_.validator, sample, judged.iso.fused, judged.check);
    out.verdict = checked.verdict;
    const bool good = checked.verdict == Verdict::good;
    const bool began =
        isolator_.commit(cfg_.isolation, judged.iso, judged_reference, cfg_.validator.range_abs, good);
    count_if(health_.channel_isolations, began);
    add_saturating(health_.channel_steps_predicted,
                   static_cast<std::uint32_t>(good) * static_cast<std::uint32_t>(judged.iso.predicted_count));
    health_.last_residual = choose(sample.present, checked.residual_max, health_.last_residual);

    // A late sample enters the estimate brought to now (the pass); should
    // the VE fail on it, as reported.
    const bool pass_finite = all_finite(out.prediction);
    update_estimate(good, choose_ref(late & pass_finite, out.prediction, judgements[0].iso.fused), out.prediction);
    out.estimate = estimate_;

    const Mode before = failsafe_.mode;
    failsafe_ = failsafe_update(cfg_.failsafe, failsafe_, envelope_inputs(good), now);
    out.mode = cfg_.failsafe_enabled ? failsafe_.mode : Mode::nominal;
    const bool changed = cfg_.failsafe_enabled & (out.mode != before);
    count_if(health_.fallback_activations, changed & (out.mode == Mode::fallback));
    count_if(health_.safe_stop_activations, changed & (out.mode == Mode::safe_stop));
    const bool holds_now = failsafe_.holding & cfg_.failsafe_enabled;
    count_if(health_.holds, holds_now & !holding);
    count_if(health_.steps_holding, holds_now);

    const float request = select_request(out.mode, good, holds_now);
    const ActuatorOutput shaped = shape_command(cfg_.actuator, request, applied_);
    count_if(health_.commands_sanitised, shaped.sanitised);
    out.command = shaped.command;
    applied_before_ = applied_;
    applied_ = shaped.command;

    record(out);
    return out;
  }

  // The actuator port's answer to the last command: when it was not
  // acknowledged the actuator still applies the previous one, and that is
  // what the VE must predict with.
  void acknowledge(bool acknowledged) {
    if (acknowledged) return;
    applied_ = applied_before_;
    count_up(health_.commands_unacknowledged);
  }

  // Link-level counters from the link receiver, so one record holds everything.
  void count_frame_bad() { count_up(health_.frames_bad); }
  void count_frame_out_of_order() { count_up(health_.frames_out_of_order); }

  const HealthRecord& health() const { return health_; }
  const FailsafeState& failsafe_state() const { return failsafe_; }
  const StateVector& estimate() const { return estimate_; }
  const ChannelIsolatorT<Plant>& isolator() const { return isolator_; }
  float applied_action() const { return applied_; }
  const ControlConfig& config() const { return cfg_; }

 private:
  // One sample judged against one reference: channels isolated, then the
  // fused sample validated. Nothing is committed.
  struct Judgement {
    typename ChannelIsolatorT<Plant>::Decision iso;
    typename SampleValidatorT<Plant>::Evaluation check;
  };
  // What both judgements of a step share.
  struct JudgeContext {
    const SensorSample* sample;
    std::uint32_t gap;  // periods since the last good sample, ≥ 1
    Tick now;
    bool beyond;          // too old to be brought to now
    bool consecutive;     // the last good sample was one period ago: isolation has a reference
    bool ends_hold;       // not judged against the hold's dead reckoning
  };
  void judge_sample(Judgement& j, const JudgeContext& ctx, const StateVector& value,
                    const StateVector& reference) const {
    j.iso = isolator_.evaluate(cfg_.isolation, value, reference, cfg_.validator.residual_abs, ctx.consecutive);
    j.check = validator_.evaluate(cfg_.validator, *ctx.sample, j.iso.fused, ctx.beyond, reference, ctx.gap,
                                  ctx.now, ctx.ends_hold);
  }

  // The VE one period ahead from `state` with the last applied action.
  StateVector ve_pass(const StateVector& state) const {
    std::array<float, kStateDim + 1> in{};
    for (int i = 0; i < kStateDim; ++i) in[i] = state[i];
    in[kStateDim] = applied_;
    StateVector next{};
    ve_.forward(in, next);
    return next;
  }

  // applied_history_[j] = the action applied j + 1 periods ago (applied_ as
  // acknowledged: the previous step's final word).
  void remember_applied() {
    for (int j = kLagHistory - 1; j > 0; --j) applied_history_[j] = applied_history_[j - 1];
    if constexpr (kLagHistory > 0) applied_history_[0] = applied_;
  }

  // Whole periods between the sample's stamp and now; 0 when latency is not
  // compensated (the baselines have no model), so the sample is taken as current.
  std::uint32_t lag_periods(const SensorSample& s, Tick now) const {
    if (!cfg_.compensate_latency) return 0;
    return elapsed_ticks(now, s.stamp) / (cfg_.period_ticks == 0 ? 1 : cfg_.period_ticks);
  }
  // The sample propagated from its stamp to one period before now: the VE
  // steps it through the actions applied in the `lag` − 1 periods before the
  // last one, oldest first. Always kLagHistory − 1 VE evaluations (only the
  // last `lag` − 1 of them move the state), so the work per step is constant.
  // A non-finite result keeps the raw sample.
  StateVector bring_to_previous_period(const SensorSample& s, std::uint32_t lag) {
    StateVector x = s.value;
    for (int j = kLagHistory - 1; j >= 1; --j) {
      std::array<float, kStateDim + 1> in{};
      for (int i = 0; i < kStateDim; ++i) in[i] = x[i];
      in[kStateDim] = applied_history_[j];
      StateVector next{};
      ve_.forward(in, next);
      const bool moves = static_cast<std::uint32_t>(j) < lag;
      x = choose(moves, next, x);
    }
    if constexpr (kLagHistory <= 1) {
      return x;
    } else {
      const bool finite = all_finite(x);
      count_if(health_.predictions_invalid, !finite & s.present & all_finite(s.value));
      return choose(finite, x, s.value);
    }
  }

  // `&`, not `&&`: no early exit on the first non-finite component.
  static bool all_finite(const StateVector& v) {
    bool finite = true;
    for (float c : v) finite = finite & is_finite(c);
    return finite;
  }

  // A good sample becomes the estimate; otherwise, once there is one, the
  // prediction (or the last good sample, per MissingPolicy) replaces it;
  // before the first good sample the initial state stays. Selects, not
  // branches: the same work whatever the verdict.
  void update_estimate(bool good, const StateVector& measured, const StateVector& prediction) {
    const bool prediction_finite = all_finite(prediction);
    count_if(health_.predictions_invalid, !prediction_finite);
    const bool use_prediction = cfg_.missing == MissingPolicy::predict;
    const bool replace = good | have_estimate_;
    const StateVector& last_good = validator_.last_good();
    for (int i = 0; i < kStateDim; ++i) {
      const float predicted = choose(prediction_finite, prediction[i], estimate_[i]);
      const float bridged = choose(use_prediction, predicted, last_good[i]);
      estimate_[i] = choose(replace, choose(good, measured[i], bridged), estimate_[i]);
    }
    have_estimate_ = replace;
  }

  FailsafeInputs envelope_inputs(bool good) const {
    const EnvelopeConfig& e = cfg_.envelope;
    FailsafeInputs in;
    in.sample_good = good;
    bool outside = false, beyond = false, inside = true, rest = true;
    constexpr StateVector kRest = rest_box<Plant>();
    for (int i = 0; i < kStateDim; ++i) {
      // Boxes around the plant's operating point (for one at the origin,
      // x − 0.0f is x bit for bit).
      const float a = std::fabs(estimate_[i] - Plant::kEquilibrium[i]);
      // `|`, `&`: every component compared, no early exit.
      outside = outside | !(a <= e.guard_abs[i]);  // NaN counts as outside
      beyond = beyond | !(a <= e.limit_abs[i]);
      inside = inside & (a < e.recovery_abs[i]);
      rest = rest & (a <= kRest[i]);
    }
    in.outside_envelope = have_estimate_ & outside;
    in.beyond_limits = have_estimate_ & beyond;
    in.inside_recovery = have_estimate_ & inside;
    in.at_rest = have_estimate_ & rest & (std::fabs(applied_) <= rest_command_of<Plant>());
    return in;
  }

  float select_request(Mode mode, bool good, bool holding) {
    std::array<float, 1> actor_out{}, fallback_out{};
    actor_.forward(estimate_, actor_out);
    fallback_.forward(estimate_, fallback_out);
    const float brake = -cfg_.brake_gain * estimate_[Plant::kBrakeIndex];
    // Weight of the fallback, moved one step towards the active controller.
    const float target = mode == Mode::fallback || mode == Mode::safe_stop ? 1.0f : 0.0f;
    const float rate = 1.0f / static_cast<float>(cfg_.handover_steps < 1 ? 1 : cfg_.handover_steps);
    const float up = choose(blend_ + rate < target, blend_ + rate, target);
    const float down = choose(blend_ - rate > target, blend_ - rate, target);
    blend_ = choose(target > blend_, up, down);
    const float blended = (1.0f - blend_) * actor_out[0] + blend_ * fallback_out[0];
    const float controlled = choose(mode == Mode::safe_stop, brake, blended);
    // A hold (failsafe.hpp) keeps the last applied command.
    const float request = choose(holding, applied_, controlled);
    // Before the first good sample the estimate is a placeholder, not a state:
    // nothing may act on it, whatever the strategy.
    const bool no_state = !have_estimate_;
    return choose(no_state | (!good & (cfg_.missing == MissingPolicy::zero_action)), 0.0f, request);
  }

  void record(const StepOutput& out) {
    health_.mode = out.mode;
    health_.last_verdict = out.verdict;
    count_up(health_.steps);
    count_up(health_.verdicts[static_cast<int>(out.verdict)]);
    count_up(health_.steps_in_mode[static_cast<int>(out.mode)]);
  }

  const Actor& actor_;
  const Ve& ve_;
  const Fallback& fallback_;
  ControlConfig cfg_;
  SampleValidatorT<Plant> validator_{};
  ChannelIsolatorT<Plant> isolator_{};
  FailsafeState failsafe_{};
  StateVector estimate_{};
  bool have_estimate_ = false;
  float applied_ = 0;
  float applied_before_ = 0;
  std::array<float, (kLagHistory > 0 ? kLagHistory : 1)> applied_history_{};
  float blend_ = 0;  // 0 = actor, 1 = fallback
  HealthRecord health_{};
  bool started_ = false;  // reset() has set the run's start tick
};

}  // namespace imbrt
