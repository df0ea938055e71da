// The whole runtime on the microcontroller: the firmware plant's trained
// blob (imbrt::firmware::Plant; its actor, VE and fallback) inside core/'s
// control step, closed around the plant's simulation (firmware_simulation.hpp)
// for one 2000-step episode with a 25-period sensor blackout every 200
// periods, in float and in fixed point.
// Fails unless the plant survives (its monitor, sim/episode_monitor.hpp),
// every command is finite and the VE bridged every blackout. Also reports
// SysTick ticks of one control step (instructions under -icount).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "blob_trained_fixed.h"
#include "blob_trained_float.h"
#include "core/control/strategy.hpp"
#include "core/plants/plant_runtime.hpp"
#include "firmware_plant.hpp"
#include "firmware_simulation.hpp"
#include "targets/mps2/semihosting.hpp"

namespace {

using Plant = imbrt::firmware::Plant;
using Simulation = imbrt::firmware::Simulation;

constexpr int kSteps = 2000;
constexpr int kBlackoutEvery = 200;  // periods (4 s at 20 ms)
constexpr int kBlackoutLength = 25;  // periods (0.5 s at 20 ms)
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

// The plant's observation (the profile's channels), as the runtime's state.
Plant::State runtime_state(const Simulation::State& s) {
  const auto observed = Simulation::observe(s);
  Plant::State out{};
  for (int k = 0; k < Plant::kStateDim; ++k) out[k] = static_cast<float>(observed[k]);
  return out;
}

template <class S>
int run_episode(const char* name, const unsigned char* blob, unsigned int len,
                imbrt::PlantNetworks<Plant, S, imbrt::DenseViewT>& nets) {
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(blob), len};
  if (imbrt::load_plant_networks(bytes, nets) != imbrt::Status::ok) {
    mps2::write("control: blob failed to load\n");
    return 1;
  }
  const imbrt::ControlConfigT<Plant> cfg = imbrt::apply_strategy(
      imbrt::configure_from_blob(imbrt::ControlConfigT<Plant>{}, nets.metadata), imbrt::Strategy::ve_bridging);
  imbrt::PlantControlStep<Plant, S, imbrt::DenseViewT> control(nets.actor, nets.ve, nets.fallback, cfg);

  Simulation::Params params;
  params.max_steps = kSteps;  // one episode of kSteps periods
  Simulation plant(params);
  Simulation::Monitor monitor(params);
  plant.reset(imbrt::firmware::kSimulationStart);
  imbrt::Tick now = kTickStart;
  control.reset(now);

  int survived = 0;
  int non_finite = 0;
  std::uint32_t step_ticks = 0;
  for (int k = 0; k < kSteps; ++k) {
    imbrt::SensorSampleT<Plant> sample;
    sample.present = (k % kBlackoutEvery) >= kBlackoutLength || k < kBlackoutEvery;
    sample.sequence = static_cast<std::uint32_t>(k);
    sample.stamp = now;
    sample.value = runtime_state(plant.state());

    const std::uint32_t before = *kSystCvr;
    const imbrt::StepOutputT<Plant> out = control.step(sample, now);
    if (k == kBlackoutEvery) step_ticks = (before - *kSystCvr) & 0x00FFFFFFu;  // a bridging step
    if (!std::isfinite(out.command)) ++non_finite;

    const imb::plant::StepResult r = plant.step(out.command);
    now += cfg.period_ticks;
    if (monitor.failed(r, plant.state())) break;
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
  const bool ok = survived == kSteps && monitor.survived() && non_finite == 0 &&
                  bridging >= static_cast<unsigned>(blackouts * kBlackoutLength);
  return ok ? 0 : 1;
}

// Read in place from the blobs in flash.
imbrt::PlantNetworks<Plant, float, imbrt::DenseViewT> nets_float;
imbrt::PlantNetworks<Plant, imbrt::Fixed16, imbrt::DenseViewT> nets_fixed;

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
