#pragma once
// Per-channel fault isolation: decides WHICH channel of a sample is wrong,
// not only that the sample is, so the step can keep measuring the healthy
// channels and predict only the faulty ones (docs/failsafe.md).
//
// Per channel i, against the VE's one-step prediction p from the previous
// (fused) estimate:
//   c_i = z_i − offset_i                      the offset-corrected measurement
//   n_i = (c_i − p_i) / bound_i               the innovation, in residual bounds
//   S⁺_i, S⁻_i                                a two-sided CUSUM of n_i with slack κ
//   suspect_i = S⁺_i > h or S⁻_i > h or |n_i| > 1
// A suspect channel is predicted (its fused value is p_i); once its CUSUM
// shows persistence (S > learn_level) its offset learns the residual:
// offset_i += λ (c_i − p_i). A noise spike is bridged over for a step or two
// and leaves the offset alone; a bias keeps the CUSUM up until the offset
// has absorbed it, after which the channel is re-admitted with the offset
// subtracted (a constant offset is estimated and subtracted,
// never a reason to leave nominal). When the bias goes away, the corrected
// channel jumps by −offset and the same mechanism learns the offset back.
//
// Isolation needs a reference: it runs only on consecutive samples (after a
// gap the prediction is dead-reckoned and its error is not the sensor's) and
// only while at least one channel is not suspect; otherwise every channel is
// passed through (offset-corrected) and the validator's whole-sample residual
// check decides, as without isolation.
//
// Constant time: every channel every call, selects instead of branches.
#include <array>
#include <cmath>
#include <cstdint>

#include "core/base/choose.hpp"
#include "core/base/finite.hpp"

namespace imbrt {

// Whether VE bridging isolates faulty channels (the isolator below) or
// refuses the whole sample on a residual: a plant opts in with
// `kIsolatesChannels = true` once its campaign shows isolation helps. Off by
// default (docs/failsafe.md has each plant's measured reason).
template <class Plant>
constexpr bool isolates_channels() {
  if constexpr (requires { Plant::kIsolatesChannels; }) {
    return Plant::kIsolatesChannels;
  } else {
    return false;
  }
}

template <class Plant>
struct IsolationConfigT {
  using StateVector = typename Plant::State;
  bool enabled = isolates_channels<Plant>();
  // κ, h and the learning level in residual bounds (docs/failsafe.md has the
  // measurements). κ = 1: only the part of an innovation beyond the bound is
  // evidence. With κ < 1 the sustained sub-bound residuals that a wrong θ
  // leaves in θ̇ (the dynamics carry it there) were blamed on θ̇: 0.5 cost
  // the `noise` scenario 14 % of its episodes and a 3° bias with noise 68 %.
  float cusum_slack = 1.0f;
  // Suspect (predicted) while any evidence is left: a channel beyond its
  // bound stays out until its CUSUM has decayed (hysteresis).
  float suspect_level = 0.0f;
  // Persistence: the offset learns only once the evidence exceeds this, so a
  // noise spike (one sample a little beyond the bound) is bridged over but
  // leaves the offset alone, while a bias (beyond the bound step after step)
  // is learned: 1 = one bound of excess, e.g. a 2° step on θ (1.75 bounds)
  // after its second sample, a 3° step (2.6 bounds) at its first.
  float learn_level = 1.0f;
  // S ≤ cap bounds the re-admission delay once consistent: ≤ cap / κ steps.
  float cusum_cap = 4.0f;
  // λ: the offset's step towards the residual per suspect sample; 0.1 learns
  // a 3° bias to within half a bound in ~16 steps (0.9^16 · 2.6 < 0.5).
  // |offset_i| is bounded by the sensor's range (the validator's range_abs:
  // an offset is never larger than what the sensor can report).
  float offset_gain = 0.1f;
};

template <class Plant>
class ChannelIsolatorT {
  static constexpr int kStateDim = Plant::kStateDim;
  static_assert(kStateDim <= 32, "one bit per channel");
  static constexpr std::uint32_t kAllChannels = kStateDim == 32 ? ~0u : (1u << kStateDim) - 1u;
  using StateVector = typename Plant::State;
  using Config = IsolationConfigT<Plant>;

 public:
  struct Decision {
    StateVector fused{};       // what the validator judges and the estimate takes if good
    StateVector corrected{};   // z − offset
    StateVector cusum_pos{}, cusum_neg{};
    std::uint32_t predicted = 0;  // bit i: channel i replaced by its prediction
    int predicted_count = 0;
    bool applied = false;      // isolation ran (consecutive sample, a healthy channel left)
    bool is_predicted(int i) const { return ((predicted >> i) & 1u) != 0; }
  };

  // `value`: the sample (brought to the prediction's period); `bound`: the
  // one-step residual bound per channel; `consecutive`: the last good sample
  // was one period ago.
  Decision evaluate(const Config& cfg, const StateVector& value, const StateVector& prediction,
                    const StateVector& bound, bool consecutive) const {
    Decision d;
    std::uint32_t suspect = 0;
    for (int i = 0; i < kStateDim; ++i) {
      d.corrected[i] = value[i] - offset_[i];
      const float n_raw = (d.corrected[i] - prediction[i]) / bound[i];
      // A non-finite innovation (bad prediction or sample) is no evidence:
      // the validator's own checks handle those samples.
      const float n = choose(is_finite(n_raw), n_raw, 0.0f);
      d.cusum_pos[i] = clamp_cusum(cfg, cusum_pos_[i] + n - cfg.cusum_slack);
      d.cusum_neg[i] = clamp_cusum(cfg, cusum_neg_[i] - n - cfg.cusum_slack);
      const bool s = (std::fabs(n) > 1.0f) | (d.cusum_pos[i] > cfg.suspect_level) | (d.cusum_neg[i] > cfg.suspect_level);
      suspect |= static_cast<std::uint32_t>(s) << i;
    }
    d.applied = cfg.enabled & consecutive & (suspect != kAllChannels);
    d.predicted = suspect & (0u - static_cast<std::uint32_t>(d.applied));
    for (int i = 0; i < kStateDim; ++i) {
      const bool p = d.is_predicted(i);
      d.predicted_count += static_cast<int>(p);
      d.fused[i] = choose(p, prediction[i], d.corrected[i]);
    }
    return d;
  }

  // `accepted`: the validator found the fused sample good. Only then does the
  // evidence count; any other outcome (missing, rejected, a gap) restarts the
  // CUSUMs and keeps the offsets (a bias outlives a dropout). `offset_abs`
  // bounds the offsets (the sensor's range). Returns whether a channel began
  // to be predicted on this sample.
  bool commit(const Config& cfg, const Decision& d, const StateVector& prediction, const StateVector& offset_abs,
              bool accepted) {
    const bool learn = accepted & d.applied;
    const std::uint32_t predicted = d.predicted & (0u - static_cast<std::uint32_t>(learn));
    for (int i = 0; i < kStateDim; ++i) {
      cusum_pos_[i] = choose(learn, d.cusum_pos[i], 0.0f);
      cusum_neg_[i] = choose(learn, d.cusum_neg[i], 0.0f);
      const bool persistent = (d.cusum_pos[i] > cfg.learn_level) | (d.cusum_neg[i] > cfg.learn_level);
      const float step = cfg.offset_gain * (d.corrected[i] - prediction[i]);
      const float moved = offset_[i] + choose(is_finite(step), step, 0.0f);
      const float bounded = choose(moved > offset_abs[i], offset_abs[i],
                                   choose(moved < -offset_abs[i], -offset_abs[i], moved));
      offset_[i] = choose((((predicted >> i) & 1u) != 0) & persistent, bounded, offset_[i]);
    }
    const bool began = (predicted & ~predicted_) != 0;
    predicted_ = predicted;
    return began;
  }

  const StateVector& offset() const { return offset_; }
  bool is_predicted(int i) const { return ((predicted_ >> i) & 1u) != 0; }
  void reset() { *this = ChannelIsolatorT{}; }

 private:
  // One copy for both sides (flash: on the Cortex-M3 each comparison is a libgcc call).
  [[gnu::noinline]] static float clamp_cusum(const Config& cfg, float s) {
    return choose(s < 0.0f, 0.0f, choose(s > cfg.cusum_cap, cfg.cusum_cap, s));
  }

  StateVector offset_{};
  StateVector cusum_pos_{}, cusum_neg_{};
  std::uint32_t predicted_ = 0;  // bit i: channel i predicted on the last accepted sample
};

}  // namespace imbrt
