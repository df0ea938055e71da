// The servo's trained controller on the Cortex-M4F (QEMU mps2-an386): the
// blob (embedded at build time) read in place, core's control step with its
// VE, LQR fallback and safe stop, closed around the servo simulated on the
// target (servo/sim.hpp) for one 1000-step episode (20 s) from an offset of
// 0.4 m, with a 25-step (0.5 s) sensor blackout every 4 s. Exits 0 when the
// servo survived (servo/sim.hpp's rule), every command was finite and the
// VE bridged the blackouts; the exit code reaches the shell through QEMU.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "core/control/control_step.hpp"
#include "core/control/strategy.hpp"
#include "core/plants/plant_runtime.hpp"
#include "servo/profile.hpp"
#include "servo/sim.hpp"
#include "targets/mps2/semihosting.hpp"

extern const unsigned char servo_blob[];
extern const unsigned int servo_blob_len;

namespace {

using Profile = servo::Profile;
using Networks = imbrt::PlantNetworks<Profile, float, imbrt::DenseViewT>;
using ControlStep = imbrt::ControlStepT<Profile, decltype(Networks::actor), decltype(Networks::ve),
                                        decltype(Networks::fallback)>;

constexpr int kSteps = 1000;
constexpr int kBlackoutEvery = 200;
constexpr int kBlackoutLength = 25;

Networks nets;  // pointers into the blob in flash

void write_kv(const char* key, long long value) {
  mps2::write(key);
  mps2::write("=");
  mps2::write_int(value);
  mps2::write(" ");
}

}  // namespace

int main() {
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(servo_blob), servo_blob_len};
  if (imbrt::load_plant_networks(bytes, nets) != imbrt::Status::ok) {
    mps2::write("servo: the blob does not load into this firmware's networks\n");
    return 1;
  }
  if (std::strncmp(nets.metadata.plant_id.data(), Profile::kPlantId, nets.metadata.plant_id.size()) != 0 ||
      nets.metadata.control_period_us != Profile::kControlPeriodUs) {
    mps2::write("servo: the blob is for another plant or control period\n");
    return 1;
  }
  const auto cfg = imbrt::apply_strategy(imbrt::configure_from_blob(imbrt::ControlConfigT<Profile>{}, nets.metadata),
                                         imbrt::Strategy::ve_bridging);
  ControlStep control(nets.actor, nets.ve, nets.fallback, cfg);

  servo::ServoSim::Params params;
  params.max_steps = kSteps;
  servo::ServoSim plant(params);
  plant.reset(servo::State{0.4, 0.0});
  servo::ServoMonitor monitor(params);
  imbrt::Tick now = 0xFFF00000u;  // wraps during the episode on purpose
  control.reset(now);

  int steps = 0, non_finite = 0;
  bool failed = false;
  for (; steps < kSteps && !failed; ++steps) {
    imbrt::SensorSampleT<Profile> sample;
    sample.present = steps < kBlackoutEvery || (steps % kBlackoutEvery) >= kBlackoutLength;
    sample.sequence = static_cast<std::uint32_t>(steps);
    sample.stamp = now;
    const auto o = servo::ServoSim::observe(plant.state());
    sample.value = {static_cast<float>(o[0]), static_cast<float>(o[1])};
    const auto out = control.step(sample, now);
    if (!std::isfinite(out.command)) ++non_finite;
    failed = monitor.failed(plant.step(out.command), plant.state());
    now += cfg.period_ticks;
  }
  const auto& h = control.health();
  const auto bridging = h.steps_in_mode[static_cast<int>(imbrt::Mode::bridging)];
  mps2::write("servo: ");
  write_kv("steps", steps);
  write_kv("survived", monitor.survived() ? 1 : 0);
  write_kv("worst_abs_x_mm", static_cast<long long>(1000.0 * monitor.worst()[0]));
  write_kv("bridging_steps", bridging);
  write_kv("fallback_activations", h.fallback_activations);
  write_kv("non_finite_commands", non_finite);
  mps2::write("\n");
  const int blackouts = (kSteps - 1) / kBlackoutEvery;  // the first window is skipped
  const bool ok = steps == kSteps && monitor.survived() && non_finite == 0 &&
                  bridging >= static_cast<unsigned>(blackouts * kBlackoutLength);
  mps2::write(ok ? "servo: ok\n" : "servo: FAILED\n");
  return ok ? 0 : 1;
}
