// What one firmware image costs on the chip, for scripts/cost_report.sh:
// the runtime for the firmware's plant (firmware_plant.hpp) with ONE number type (IMBRT_COST_FIXED selects Fixed16), its
// trained blob in flash, driven through every mode by a scripted sensor
// sequence. The plant is the VE itself (each good sample is the last step's
// prediction), so the image holds what a product would and no simulator.
// Prints, per (mode, verdict) seen,
// the SysTick ticks of one control step (instructions under -icount) and the
// stack high-water marks measured by painting. Fails if a mode is never reached.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "firmware_plant.hpp"
#include "core/plants/plant_runtime.hpp"
#include "core/control/strategy.hpp"
#include "targets/mps2/semihosting.hpp"
#include "targets/mps2/stack_paint.hpp"

#if IMBRT_COST_FIXED
#include "blob_trained_fixed.h"
using Scalar = imbrt::Fixed16;
#define COST_BLOB blob_trained_fixed
#define COST_BLOB_LEN blob_trained_fixed_len
#else
#include "blob_trained_float.h"
using Scalar = float;
#define COST_BLOB blob_trained_float
#define COST_BLOB_LEN blob_trained_float_len
#endif

namespace {

using Plant = imbrt::firmware::Plant;
using State = Plant::State;
using Config = imbrt::ControlConfigT<Plant>;

volatile std::uint32_t* const kSystCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010);
volatile std::uint32_t* const kSystRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014);
volatile std::uint32_t* const kSystCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018);

enum class Feed : std::uint8_t { good, missing, non_finite, out_of_range, stale };

struct Phase {
  Feed feed;
  int steps;  // for `missing`: until safe stop, then this many more
};

// Refused samples first, while the pole is up; then a blackout long enough to
// pass through bridging, fallback and safe stop; then recovery.
constexpr std::array<Phase, 9> kScript{{{Feed::good, 30},
                                        {Feed::non_finite, 1},
                                        {Feed::good, 10},
                                        {Feed::out_of_range, 1},
                                        {Feed::good, 10},
                                        {Feed::stale, 1},
                                        {Feed::good, 10},
                                        {Feed::missing, 3},
                                        {Feed::good, 60}}};
constexpr int kMaxBlackout = 1000;  // bounds the `missing` phase

struct Span {
  std::uint32_t count = 0;
  std::uint32_t min = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t max = 0;
  void add(std::uint32_t t) {
    ++count;
    min = t < min ? t : min;
    max = t > max ? t : max;
  }
};

// Step ticks by (mode, verdict).
std::array<std::array<Span, imbrt::kVerdictCount>, imbrt::kModeCount> spans;

// Bound to the blob in flash: the weights are read in place, only pointers,
// Q-formats and the normalisation are in RAM.
imbrt::PlantNetworks<Plant, Scalar, imbrt::DenseViewT> nets;

// The refused samples: a NaN in the third channel (the last of a smaller
// plant), an out-of-range value in the first.
constexpr int kNonFiniteChannel = Plant::kStateDim > 2 ? 2 : Plant::kStateDim - 1;

// The first state: a small displacement from the operating point, inwards
// on the first channel (+0.02) and on the third (+0.01), so inside the
// recovery box.
constexpr State start_state() {
  State s = Plant::kEquilibrium;
  s[0] += s[0] > 0.0f ? -0.02f : 0.02f;
  if (Plant::kStateDim > 2) s[2] += 0.01f;
  return s;
}

void write_kv(const char* key, long long value) {
  mps2::write(key);
  mps2::write("=");
  mps2::write_int(value);
  mps2::write(" ");
}

imbrt::SensorSampleT<Plant> make_sample(Feed feed, const State& state, int k, imbrt::Tick now, const Config& cfg) {
  imbrt::SensorSampleT<Plant> sample;
  sample.present = feed != Feed::missing;
  sample.sequence = static_cast<std::uint32_t>(k);
  sample.stamp = feed == Feed::stale ? now - 2 * cfg.validator.max_age_ticks : now;
  sample.value = state;
  if (feed == Feed::non_finite) sample.value[kNonFiniteChannel] = std::numeric_limits<float>::quiet_NaN();
  if (feed == Feed::out_of_range) sample.value[0] = 2 * cfg.validator.range_abs[0];
  return sample;
}

// The product's part of start-up, kept out of main() so that the flash report
// (scripts/cost_report.py) can tell the loader and the runtime's set-up from
// the measurement harness by symbol.
[[gnu::noinline]] imbrt::Status load_networks(std::span<const std::byte> bytes) {
  return imbrt::load_plant_networks(bytes, nets);
}
[[gnu::noinline]] Config configure_runtime() {
  return imbrt::apply_strategy(imbrt::configure_from_blob(Config{}, nets.metadata),
                               imbrt::Strategy::ve_bridging);
}

std::uint32_t measure_baseline() {
  const std::uint32_t before = *kSystCvr;
  const std::uint32_t after = *kSystCvr;
  return (before - after) & 0x00FFFFFFu;
}

int run(const Config& cfg) {
  imbrt::PlantControlStep<Plant, Scalar, imbrt::DenseViewT> control(nets.actor, nets.ve, nets.fallback, cfg);
  State plant = start_state();
  imbrt::Tick now = 1000;
  control.reset(now);
  int k = 0;
  for (const Phase& phase : kScript) {
    int remaining = phase.steps;
    for (int n = 0; n < kMaxBlackout && remaining > 0; ++n, ++k) {
      const imbrt::SensorSampleT<Plant> sample = make_sample(phase.feed, plant, k, now, cfg);
      const std::uint32_t before = *kSystCvr;
      const imbrt::StepOutputT<Plant> out = control.step(sample, now);
      const std::uint32_t ticks = (before - *kSystCvr) & 0x00FFFFFFu;
      spans[static_cast<int>(out.mode)][static_cast<int>(out.verdict)].add(ticks);
      plant = out.prediction;  // the VE's prediction from the previous estimate and action
      now += cfg.period_ticks;
      if (phase.feed != Feed::missing || out.mode == imbrt::Mode::safe_stop) --remaining;
    }
  }
  return k;
}

}  // namespace

int main() {
  *kSystRvr = 0x00FFFFFF;
  *kSystCvr = 0;
  *kSystCsr = 0x5;  // processor clock, no interrupt
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(COST_BLOB), COST_BLOB_LEN};
  if (load_networks(bytes) != imbrt::Status::ok) {
    mps2::write("cost: blob failed to load\n");
    return 1;
  }
  const std::uint32_t stack_load = mps2::stack_high_water();  // painted at reset
  const Config cfg = configure_runtime();

  mps2::paint_stack();
  const int steps = run(cfg);
  const std::uint32_t stack_step = mps2::stack_high_water();

  mps2::write("cost: ");
  write_kv("steps", steps);
  write_kv("baseline_ticks", measure_baseline());
  write_kv("stack_load", stack_load);
  write_kv("stack_step", stack_step);
  mps2::write("\n");
  for (int m = 0; m < imbrt::kModeCount; ++m)
    for (int v = 0; v < imbrt::kVerdictCount; ++v) {
      const Span& s = spans[m][v];
      if (s.count == 0) continue;
      mps2::write("step,");
      mps2::write(imbrt::to_string(static_cast<imbrt::Mode>(m)));
      mps2::write(",");
      mps2::write(imbrt::to_string(static_cast<imbrt::Verdict>(v)));
      mps2::write(",");
      mps2::write_int(s.count);
      mps2::write(",");
      mps2::write_int(s.min);
      mps2::write(",");
      mps2::write_int(s.max);
      mps2::write("\n");
    }
  // Every mode, and a refused sample, must have been measured.
  auto seen = [](imbrt::Mode m, imbrt::Verdict v) { return spans[static_cast<int>(m)][static_cast<int>(v)].count > 0; };
  bool refused = false;
  for (int m = 0; m < imbrt::kModeCount; ++m)
    refused = refused || seen(static_cast<imbrt::Mode>(m), imbrt::Verdict::non_finite);
  const bool ok = seen(imbrt::Mode::nominal, imbrt::Verdict::good) &&
                  seen(imbrt::Mode::bridging, imbrt::Verdict::missing) &&
                  seen(imbrt::Mode::fallback, imbrt::Verdict::missing) &&
                  seen(imbrt::Mode::safe_stop, imbrt::Verdict::missing) && refused;
  // The stack budget (targets/mps2/CMakeLists.txt), checked where it is used.
  const bool within_budget = stack_load <= IMBRT_STACK_BUDGET && stack_step <= IMBRT_STACK_BUDGET;
  if (!within_budget) mps2::write("cost: FAILED (stack above IMBRT_STACK_BUDGET)\n");
  mps2::write(ok ? "cost: modes reached\n" : "cost: FAILED (a mode was not reached)\n");
  if (ok && within_budget) mps2::write("cost: ok\n");
  return ok && within_budget ? 0 : 1;
}
