// ns per control step on the host: predict (VE) + validate + estimate +
// failsafe + actor + fallback + actuator shaping, float and Fixed16.
// The networks come from IMBRT_BENCH_BLOB (default: tests/data/trained_cartpole.imb,
// else the synthetic blob of tests/targets); the Fixed16 copy is quantised here
// with the blob tools' calibrated quantizer.
// Samples replay a recorded nominal episode with every 10th sample missing, so
// the step sees realistic states and switches between nominal and bridging.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"
#include "tests/targets/synthetic_blob.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/quantizer.hpp"
#include "sim/cartpole.hpp"

namespace {

imb::HostBlob float_blob() {
  const char* env = std::getenv("IMBRT_BENCH_BLOB");
  const std::string path = env ? env : IMBRT_DEFAULT_BLOB;
  if (!std::filesystem::exists(path)) return imbrt::test::synthetic_cartpole_blob();
  imb::HostBlob b;
  const auto bytes = imb::read_file(path);
  if (imb::decode_blob(bytes, b) != imbrt::Status::ok) throw std::runtime_error("bad blob " + path);
  return b;
}

template <class S>
std::unique_ptr<imbrt::CartpoleNetworks<S>> load() {
  imb::HostBlob b = float_blob();
  if constexpr (!std::is_same_v<S, float>) {
    std::vector<imb::InputRows> calib;
    for (const auto& n : b.networks) calib.push_back(imb::calibration_inputs(n, nullptr, 4000, 7));
    b = imb::quantize_blob(b, calib);
  }
  const auto bytes = imb::encode_blob(b);
  auto nets = std::make_unique<imbrt::CartpoleNetworks<S>>();
  if (imbrt::load_cartpole_networks<S>(std::as_bytes(std::span(bytes)), *nets) != imbrt::Status::ok)
    throw std::runtime_error("cannot load the benchmark blob");
  return nets;
}

std::vector<imbrt::cartpole::SensorSample> recorded_samples() {
  imb::plant::CartPole plant;
  std::mt19937_64 rng(3);
  plant.reset(rng);
  const auto k = imb::plant::lqr_gains(imb::plant::CartPoleParams{});
  std::vector<imbrt::cartpole::SensorSample> out;
  for (int i = 0; i < 1024; ++i) {
    const auto& s = plant.state();
    imbrt::cartpole::SensorSample smp;
    smp.present = i % 10 != 9;
    smp.sequence = static_cast<std::uint32_t>(i);
    smp.value = imbrt::cartpole::to_state(s);
    out.push_back(smp);
    plant.step(imb::plant::lqr_action(k, s));
  }
  return out;
}

template <class S>
void BM_ControlStep(benchmark::State& state) {
  const auto nets = load<S>();
  imbrt::cartpole::ControlConfig cfg = imbrt::configure_from_blob(
      imbrt::apply_strategy(imbrt::cartpole::ControlConfig{}, imbrt::Strategy::ve_bridging), nets->metadata);
  imbrt::CartpoleControlStep<S> step(nets->actor, nets->ve, nets->fallback, cfg);
  const std::vector<imbrt::cartpole::SensorSample> samples = recorded_samples();
  imbrt::Tick now = 0xFFF00000u;
  step.reset(now);
  std::size_t i = 0;
  for (auto _ : state) {
    imbrt::cartpole::SensorSample s = samples[i];
    s.stamp = now;
    const imbrt::cartpole::StepOutput out = step.step(s, now);
    benchmark::DoNotOptimize(out.command);
    now += cfg.period_ticks;
    i = (i + 1) % samples.size();
    if (i == 0) step.reset(now);  // the replay restarts: so does the runtime
  }
}

template <class Net, int In, int Out>
void forward_loop(benchmark::State& state, const Net& net) {
  std::array<float, In> in{};
  in.fill(0.01f);
  std::array<float, Out> out{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(in.data());
    net.forward(in, out);
    benchmark::DoNotOptimize(out.data());
  }
}

template <class S>
void BM_ActorForward(benchmark::State& state) {
  const auto nets = load<S>();
  forward_loop<imbrt::CartpoleActor<S>, 4, 1>(state, nets->actor);
}

template <class S>
void BM_VeForward(benchmark::State& state) {
  const auto nets = load<S>();
  forward_loop<imbrt::CartpoleVe<S>, 5, 4>(state, nets->ve);
}

}  // namespace

BENCHMARK(BM_ControlStep<float>)->Name("control_step/float");
BENCHMARK(BM_ControlStep<imbrt::Fixed16>)->Name("control_step/fixed16");
BENCHMARK(BM_ActorForward<float>)->Name("actor_forward/float");
BENCHMARK(BM_ActorForward<imbrt::Fixed16>)->Name("actor_forward/fixed16");
BENCHMARK(BM_VeForward<float>)->Name("ve_forward/float");
BENCHMARK(BM_VeForward<imbrt::Fixed16>)->Name("ve_forward/fixed16");

BENCHMARK_MAIN();
