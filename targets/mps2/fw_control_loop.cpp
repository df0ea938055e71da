// The whole runtime on the microcontroller: the trained blob's actor, VE and
// LQR fallback inside core/'s control step, closed around a simulated
// cart-pole for one 2000-step episode with a 25-step (0.5 s) sensor
// blackout every 4 s, in float and in fixed point. Fails unless the pole
// stays up, every command is finite and the VE bridged every blackout.
// Also reports SysTick ticks of one control step (instructions under -icount).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "blob_trained_fixed.h"
#include "blob_trained_float.h"
#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"
#include "targets/mps2/semihosting.hpp"
#include "sim/cartpole.hpp"

namespace {

constexpr int kSteps = 2000;
constexpr int kBlackoutEvery = 200;  // 4 s at 20 ms
constexpr int kBlackoutLength = 25;  // 0.5 s
constexpr std::uint32_t kTickStart = 0xFFF00000u;  // wraps during the episode on purpose

volatile std::uint32_t* const kSystCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010);
volatile std::uint32_t* const kSystRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014);
volatile std::uint32_t* const kSystCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018);

void write_kv(const char* key, long long value) {
  mps2::write(key);
  mps2::write("=");
  mps2::write_int(value);
  mps2::write(" ");
}

template <class S>
int run_episode(const char* name, const unsigned char* blob, unsigned int len, imbrt::CartpoleNetworksInPlace<S>& nets) {
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(blob), len};
  if (imbrt::load_cartpole_networks(bytes, nets) != imbrt::Status::ok) {
    mps2::write("control: blob failed to load\n");
    return 1;
  }
  const imbrt::cartpole::ControlConfig cfg = imbrt::apply_strategy(
      imbrt::configure_from_blob(imbrt::cartpole::ControlConfig{}, nets.metadata), imbrt::Strategy::ve_bridging);
  imbrt::CartpoleControlStep<S, imbrt::DenseViewT> control(nets.actor, nets.ve, nets.fallback, cfg);

  imb::plant::CartPole plant;
  plant.reset(imb::plant::CartPoleState{0.05, 0.0, 0.03, 0.0});
  imbrt::Tick now = kTickStart;
  control.reset(now);

  int survived = 0;
  int non_finite = 0;
  std::uint32_t step_ticks = 0;
  for (int k = 0; k < kSteps; ++k) {
    const auto& s = plant.state();
    imbrt::cartpole::SensorSample sample;
    sample.present = (k % kBlackoutEvery) >= kBlackoutLength || k < kBlackoutEvery;
    sample.sequence = static_cast<std::uint32_t>(k);
    sample.stamp = now;
    sample.value = imbrt::cartpole::to_state(s);

    const std::uint32_t before = *kSystCvr;
    const imbrt::cartpole::StepOutput out = control.step(sample, now);
    if (k == kBlackoutEvery) step_ticks = (before - *kSystCvr) & 0x00FFFFFFu;  // a bridging step
    if (!std::isfinite(out.command)) ++non_finite;

    const imb::plant::StepResult r = plant.step(out.command);
    now += cfg.period_ticks;
    if (r.terminated) break;
    ++survived;
  }

  const imbrt::HealthRecord& h = control.health();
  const auto bridging = h.steps_in_mode[static_cast<int>(imbrt::Mode::bridging)];
  mps2::write(name);
  mps2::write(": ");
  write_kv("survived_steps", survived);
  write_kv("bridging_steps", bridging);
  write_kv("fallback_activations", h.fallback_activations);
  write_kv("non_finite_commands", non_finite);
  write_kv("step_ticks", step_ticks);
  mps2::write("\n");
  const int blackouts = (kSteps - 1) / kBlackoutEvery;  // the first window is skipped
  const bool ok = survived == kSteps && non_finite == 0 && bridging >= static_cast<unsigned>(blackouts * kBlackoutLength);
  return ok ? 0 : 1;
}

// Read in place from the blobs in flash.
imbrt::CartpoleNetworksInPlace<float> nets_float;
imbrt::CartpoleNetworksInPlace<imbrt::Fixed16> nets_fixed;

}  // namespace

int main() {
  *kSystRvr = 0x00FFFFFF;
  *kSystCvr = 0;
  *kSystCsr = 0x5;  // processor clock, no interrupt
  const int failed_float = run_episode("control_float", blob_trained_float, blob_trained_float_len, nets_float);
  const int failed_fixed = run_episode("control_fixed", blob_trained_fixed, blob_trained_fixed_len, nets_fixed);
  mps2::write(failed_float + failed_fixed == 0 ? "control: ok\n" : "control: FAILED\n");
  return failed_float + failed_fixed;
}
