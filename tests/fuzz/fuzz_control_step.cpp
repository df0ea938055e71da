// libFuzzer target: the control step (core/control/control_step.hpp) over
// arbitrary sample and timestamp sequences — missing, non-finite, huge,
// stale or future samples, ticks jumping back and forth and wrapping, lost
// acknowledgements — with float and Fixed16 cart-pole networks and a config
// drawn from the input. Invariants on every step: the command is finite,
// within ±limit, and within max_delta of the previously applied action; the
// mode is a valid Mode. UB and crashes are caught by the sanitizers.
#include <fuzzer/FuzzedDataProvider.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace {

using namespace imbrt;
using namespace imbrt::cartpole;

template <class S>
std::unique_ptr<CartpoleNetworks<S>> load(const test::TestBlob& blob) {
  const test::Bytes bytes = test::encode(blob);
  auto nets = std::make_unique<CartpoleNetworks<S>>();
  if (load_cartpole_networks(test::as_span(bytes), *nets) != Status::ok) std::abort();
  return nets;
}

const CartpoleNetworks<float>& float_networks() {
  static const auto nets = load<float>(test::cartpole_float_blob(1));
  return *nets;
}
const CartpoleNetworks<Fixed16>& fixed_networks() {
  static const auto nets = load<Fixed16>(test::cartpole_fixed_blob(1));
  return *nets;
}

ControlConfig config_from(FuzzedDataProvider& in) {
  ControlConfig cfg;
  cfg.period_ticks = in.ConsumeIntegralInRange<std::uint32_t>(blob::kMinControlPeriodUs, blob::kMaxControlPeriodUs);
  cfg.missing = static_cast<MissingPolicy>(in.ConsumeIntegralInRange<int>(0, 2));
  cfg.failsafe_enabled = in.ConsumeBool();
  cfg.validator.enabled = in.ConsumeBool();
  cfg.handover_steps = in.ConsumeIntegral<std::uint16_t>();
  // The actuator stage's contract: a positive, finite range and slew limit.
  cfg.actuator.limit = in.ConsumeFloatingPointInRange(1e-3f, 100.0f);
  cfg.actuator.max_delta = in.ConsumeFloatingPointInRange(1e-3f, 200.0f);
  cfg.brake_gain = in.ConsumeFloatingPointInRange(-10.0f, 10.0f);
  BlobMetadata m;
  m.control_period_us = cfg.period_ticks;
  m.bridge_horizon_steps = in.ConsumeIntegralInRange<std::uint16_t>(0, blob::kMaxBridgeHorizonSteps);
  // A VE bound of any bits (configure_from_blob must not trust it to be valid).
  m.ve_bound_dim = in.ConsumeBool() ? static_cast<std::uint16_t>(kStateDim) : 0;
  for (int k = 0; k < kStateDim; ++k) m.ve_bound[k] = std::bit_cast<float>(in.ConsumeIntegral<std::uint32_t>());
  return configure_from_blob(cfg, m);
}

SensorSample sample_from(FuzzedDataProvider& in, Tick now) {
  SensorSample s;
  s.present = in.ConsumeBool();
  s.sequence = in.ConsumeIntegral<std::uint32_t>();
  s.stamp = in.ConsumeBool() ? now - in.ConsumeIntegralInRange<std::uint32_t>(0, 100000)
                             : in.ConsumeIntegral<std::uint32_t>();
  for (float& v : s.value) v = std::bit_cast<float>(in.ConsumeIntegral<std::uint32_t>());  // any bits, NaN too
  return s;
}

template <class S>
void run(const CartpoleNetworks<S>& nets, const ControlConfig& cfg, FuzzedDataProvider& in) {
  CartpoleControlStep<S> step(nets.actor, nets.ve, nets.fallback, cfg);
  Tick now = in.ConsumeIntegral<std::uint32_t>();
  step.reset(now);
  for (int k = 0; k < 4096 && in.remaining_bytes() > 0; ++k) {
    now += in.ConsumeBool() ? cfg.period_ticks : in.ConsumeIntegral<std::uint32_t>();  // jitter, jumps, wraps
    const SensorSample s = sample_from(in, now);
    const float previous = step.applied_action();
    const StepOutput out = step.step(s, now);
    const float c = out.command;
    if (!std::isfinite(c) || std::fabs(c) > cfg.actuator.limit) std::abort();
    const double slack = 1e-6 * (1.0 + std::fabs(previous) + cfg.actuator.max_delta);
    if (std::fabs(static_cast<double>(c) - previous) > cfg.actuator.max_delta + slack) std::abort();
    if (static_cast<int>(out.mode) < 0 || static_cast<int>(out.mode) >= kModeCount) std::abort();
    step.acknowledge(in.ConsumeBool());
    if (!std::isfinite(step.applied_action())) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const bool fixed = in.ConsumeBool();
  const ControlConfig cfg = config_from(in);
  if (fixed)
    run(fixed_networks(), cfg, in);
  else
    run(float_networks(), cfg, in);
  return 0;
}
