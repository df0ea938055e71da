// `imb eval BLOB`: runs a blob's actor on the cart-pole plant, without
// exploration noise, through core's reader, loader and compiled model — the
// same code path the firmware uses — and reports episode lengths.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <span>
#include <stdexcept>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/common/cli_error.hpp"
#include "sim/cartpole.hpp"
#include "tools/train/report_commands.hpp"

namespace imb {
namespace {

[[noreturn]] void refuse(imbrt::Status s, const std::string& what) {
  throw std::runtime_error(std::string(imbrt::to_string(s)) + ": " + what);
}

template <class Scalar>
void run_episodes(const imbrt::BlobView& view, const EvalOptions& o, EvalResult& result) {
  // ~17 KB of weights: on the heap, not the stack.
  auto actor = std::make_unique<imbrt::CartpoleActor<Scalar>>();
  if (const imbrt::Status s = imbrt::load_network(view, imbrt::Role::actor, *actor); s != imbrt::Status::ok)
    refuse(s, "the blob's actor does not load into CartpoleActor");

  plant::CartPoleParams params;
  params.friction = o.friction;
  plant::CartPole plant(params);
  std::mt19937_64 rng(o.seed);
  // The actor's unit action means action_scale newtons; the plant takes
  // force_mag newtons per unit, so convert through newtons.
  const double plant_per_actor = static_cast<double>(result.action_scale) / params.force_mag;
  result.max_steps = params.max_steps;
  double sum_theta2 = 0;
  std::int64_t total_steps = 0;
  for (int episode = 1; episode <= o.episodes; ++episode) {
    plant.reset(rng);
    int steps = 0;
    for (;;) {
      const plant::CartPoleState s = plant.state();
      result.worst_abs_theta = std::max(result.worst_abs_theta, std::abs(s.theta));
      result.worst_abs_x = std::max(result.worst_abs_x, std::abs(s.x));
      sum_theta2 += s.theta * s.theta;
      ++total_steps;
      std::array<float, 4> in{static_cast<float>(s.x), static_cast<float>(s.x_dot),
                              static_cast<float>(s.theta), static_cast<float>(s.theta_dot)};
      std::array<float, 1> out{};
      actor->forward(in, out);
      const double plant_action = plant_per_actor * static_cast<double>(out[0]);
      if (o.record_trace)
        result.trace.push_back({episode, steps, s.x, s.x_dot, s.theta, s.theta_dot,
                                params.force_mag * plant::clamp_action(plant_action)});
      const plant::StepResult r = plant.step(plant_action);
      ++steps;
      if (r.terminated || r.truncated) break;
    }
    result.lengths.push_back(steps);
  }
  result.rms_theta = std::sqrt(sum_theta2 / static_cast<double>(std::max<std::int64_t>(total_steps, 1)));
}

}  // namespace

int EvalResult::balanced() const {
  return static_cast<int>(std::count_if(lengths.begin(), lengths.end(), [&](int n) { return n >= max_steps; }));
}

EvalResult evaluate_blob(const std::vector<std::uint8_t>& blob, const EvalOptions& o) {
  if (o.episodes < 1) throw cli::UsageError("--episodes must be >= 1");
  imbrt::BlobView view;
  const auto bytes = std::as_bytes(std::span<const std::uint8_t>(blob));
  if (const imbrt::Status s = imbrt::parse_blob(bytes, view); s != imbrt::Status::ok)
    refuse(s, "blob refused by the reader");
  EvalResult result;
  result.fixed_point = view.number_type == imbrt::NumberType::fixed16;
  result.action_scale = view.metadata.action_scale;
  if (!std::isfinite(result.action_scale) || result.action_scale <= 0)
    refuse(imbrt::Status::invalid_argument, "metadata action_scale must be finite and > 0");
  if (o.fixed && !result.fixed_point)
    refuse(imbrt::Status::number_type_mismatch,
           "--fixed needs a fixed-point blob; make one with `imb blob quantize IN OUT`");
  if (result.fixed_point) run_episodes<imbrt::Fixed16>(view, o, result);
  else run_episodes<float>(view, o, result);
  return result;
}

void write_trace_csv(const std::filesystem::path& file, const std::vector<TraceRow>& trace) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(file.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + file.string());
  std::fputs("episode,step,x,x_dot,theta,theta_dot,force_n\n", f.get());
  // %.17g: every double comes back bit for bit from strtod.
  for (const TraceRow& r : trace)
    std::fprintf(f.get(), "%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.episode, r.step, r.x, r.x_dot, r.theta,
                 r.theta_dot, r.force_n);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) throw std::runtime_error("write error on " + file.string());
}

namespace {

// One line per episode, then the summary line.
void print_eval_summary(const EvalResult& r, const EvalOptions& o) {
  const int limit = plant::CartPoleParams{}.max_steps;
  long sum = 0;
  int lo = r.lengths.front(), hi = r.lengths.front(), full = 0;
  for (std::size_t i = 0; i < r.lengths.size(); ++i) {
    std::printf("episode %zu: %d steps\n", i + 1, r.lengths[i]);
    sum += r.lengths[i];
    lo = std::min(lo, r.lengths[i]);
    hi = std::max(hi, r.lengths[i]);
    full += r.lengths[i] >= limit ? 1 : 0;
  }
  std::printf("%zu episodes: mean %.1f, min %d, max %d steps, %d/%zu reached the %d-step limit "
              "(%s actor, action_scale %g N, friction %g, seed %llu)\n",
              r.lengths.size(), static_cast<double>(sum) / static_cast<double>(r.lengths.size()), lo, hi, full,
              r.lengths.size(), limit, r.fixed_point ? "fixed16" : "float32", static_cast<double>(r.action_scale),
              o.friction, static_cast<unsigned long long>(o.seed));
}

}  // namespace

void register_eval_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string blob, trace;
    EvalOptions options;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval", "Run a blob's actor on the cart-pole plant (no exploration noise)");
  cmd->add_option("blob", a->blob, "Blob file (.imb)")->required();
  cmd->add_option("--episodes", a->options.episodes, "Episodes to run")->capture_default_str();
  cmd->add_option("--seed", a->options.seed, "Seed of the reset distribution")->capture_default_str();
  cmd->add_option("--trace", a->trace, "Write every step (state, force in N) as CSV to FILE");
  cmd->add_flag("--fixed", a->options.fixed, "Require a fixed-point blob (CartpoleActor<Fixed16>)");
  cmd->add_option("--friction", a->options.friction, "Cart friction b of the plant")->capture_default_str();
  cmd->callback([a, &exit_code] {
    exit_code = cli::run_reported("eval", [&] {
      a->options.record_trace = !a->trace.empty();
      const EvalResult r = cli::naming_file(a->blob, [&] { return evaluate_blob(read_file(a->blob), a->options); });
      if (!a->trace.empty()) write_trace_csv(a->trace, r.trace);
      print_eval_summary(r, a->options);
      return cli::kExitSuccess;
    });
  });
}

}  // namespace imb
