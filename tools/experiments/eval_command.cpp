// `imb eval BLOB`: runs a blob's actor on its plant (the blob's plant_id;
// `--plant` names the plant it must be for: tools/blob/plant_check.hpp),
// without exploration noise (tools/train/blob_eval.hpp), and reports episode
// lengths, returns and the plant's survival.
#include <cstdio>
#include <memory>
#include <string>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/number_option.hpp"
#include "tools/experiments/report_commands.hpp"
#include "tools/plants/plant_option.hpp"

namespace imb {

void write_trace_csv(const std::filesystem::path& file, const EvalResult& r) {
  std::string csv = "episode,step";
  for (const std::string& c : r.channels) csv += "," + c;
  csv += "," + r.actuator_column + "\n";
  char cell[64];
  // %.17g: every double comes back bit for bit from strtod.
  for (const TraceRow& row : r.trace) {
    std::snprintf(cell, sizeof cell, "%d,%d", row.episode, row.step);
    csv += cell;
    for (double v : row.state) {
      std::snprintf(cell, sizeof cell, ",%.17g", v);
      csv += cell;
    }
    std::snprintf(cell, sizeof cell, ",%.17g\n", row.actuator);
    csv += cell;
  }
  write_file_atomically(file, csv);
}

namespace {

// One line per episode, then the summary lines.
void print_eval_summary(const EvalResult& r, const EvalOptions& o) {
  const int limit = r.max_steps;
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
              "(%s actor, action_scale %g, friction %g, seed %llu)\n",
              r.lengths.size(), static_cast<double>(sum) / static_cast<double>(r.lengths.size()), lo, hi, full,
              r.lengths.size(), limit, r.fixed_point ? "fixed16" : "float32", static_cast<double>(r.action_scale),
              o.friction, static_cast<unsigned long long>(o.seed));
  std::printf("plant %s: %d/%zu episodes survived (docs/trainer.md, \"Survival\"), mean return %.2f\n",
              r.plant.c_str(), r.balanced(), r.lengths.size(), r.mean_return());
  if (r.has_position)
    std::printf("control quality: worst |theta| %.4f rad, RMS theta %.4f rad, worst |x| %.3f m\n", r.worst_abs_theta,
                r.rms_theta, r.worst_abs_x);
  else
    std::printf("control quality: worst |theta| %.4f rad, RMS theta %.4f rad\n", r.worst_abs_theta, r.rms_theta);
}

}  // namespace

void register_eval_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string blob, trace, plant;
    EvalOptions options;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval", "Run a blob's actor on its plant (no exploration noise)");
  cmd->add_option("blob", a->blob, "Blob file (.imb)")->required();
  plants::add_blob_plant_option(*cmd, a->plant);
  cli::add_number_option(*cmd, "--episodes", a->options.episodes, "Episodes to run", 1)
      ->capture_default_str();
  cli::add_number_option(*cmd, "--seed", a->options.seed, "Seed of the reset distribution")->capture_default_str();
  cmd->add_option("--trace", a->trace, "Write every step (the plant's channels, its actuator command) as CSV to FILE");
  cmd->add_flag("--fixed", a->options.fixed, "Require a fixed-point blob (the plant's Actor<Fixed16>)");
  cli::add_number_option(*cmd, "--friction", a->options.friction,
                         "Friction of the plant (>= 0; only a plant that has a friction parameter)", 0.0)
      ->capture_default_str();
  cli::report_into(*cmd, "eval", exit_code, [a] {
      a->options.record_trace = !a->trace.empty();
      // The command line's own mistakes first (exit 2): an unknown --plant, a
      // flag the plant it names does not take.
      check_requested_plant(a->plant);
      if (!a->plant.empty()) {
        EvalOptions named = a->options;
        named.plant = a->plant;
        check_eval_options(named);
      }
      const EvalResult r = cli::naming_file(a->blob, [&] {
        const std::vector<std::uint8_t> bytes = read_file(a->blob);
        a->options.plant = blob_plant(bytes, a->blob, a->plant).plant_id;
        return evaluate_blob(bytes, a->options);
      });
      if (!a->trace.empty()) write_trace_csv(a->trace, r);
      print_eval_summary(r, a->options);
      return cli::kExitSuccess;
  });
}

}  // namespace imb
