// `imb train`: command-line front end of the trainer.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tools/common/cli_error.hpp"
#include "tools/common/number_option.hpp"
#include "tools/imb/commands.hpp"
#include "tools/plants/plant_option.hpp"
#include "tools/train/config_request.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_run.hpp"

namespace imb {

namespace {

struct TrainArgs {
  std::string variant, out, config, plant;
  std::int64_t seed = 0;
  int episodes = 0;
  double max_minutes = 0;
  int threads = 0;
  std::vector<std::string> sets;
  bool quiet = false;
  bool require_pass = false;
};

train::ResolvedConfig resolve_config(CLI::App& cmd, const TrainArgs& a) {
  train::ConfigRequest r{a.config, a.sets, {}, {}, {}, {}, {}, {}};
  if (cmd.count("--plant")) r.plant = a.plant;
  if (cmd.count("--variant")) r.variant = a.variant;
  if (cmd.count("--seed")) r.seed = a.seed;
  if (cmd.count("--episodes")) r.episodes = a.episodes;
  if (cmd.count("--max-minutes")) r.max_minutes = a.max_minutes;
  if (cmd.count("--threads")) r.threads = a.threads;
  return train::resolve_request(r);
}

int run_train(CLI::App& cmd, const TrainArgs& a) {
  const train::ResolvedConfig resolved = resolve_config(cmd, a);
  const train::TrainConfig& cfg = resolved.config();
  train::RunOptions opt;
  opt.out_dir = a.out.empty() ? "runs/" + cfg.variant + "-s" + std::to_string(cfg.seed) : a.out;
  opt.config_file = a.config;
  opt.progress = !a.quiet;
  const auto s = train::run_training(resolved, opt);
  std::fprintf(stderr,
               "imb train: %s seed %lld: %d real + %d simulated episodes, final avg40 %.1f, best "
               "%.1f, %.1f s -> %s\n",
               cfg.variant.c_str(), static_cast<long long>(cfg.seed), s.real_episodes, s.sim_episodes,
               s.final_avg40, s.best_avg40, s.wall_s, opt.out_dir.string().c_str());
  for (const train::BlobEval* b : {&s.eval.best, &s.eval.final})
    if (b->episodes > 0)
      std::fprintf(stderr,
                   "imb train: %s on the plant (%s), noise-free: %d/%d episodes survived (mean %.0f steps, "
                   "mean return %.1f, worst |theta| %.3f rad, worst |x| %.2f m)%s\n",
                   b->file.c_str(), cfg.plant.id.c_str(), b->balanced, b->episodes, b->mean_steps, b->mean_return,
                   b->worst_abs_theta, b->worst_abs_x, b->passed ? ": passed" : "");
  if (!s.eval.deployed.empty()) {
    std::fprintf(stderr, "imb train: deployed.imb = %s (passed the end-of-run evaluation)\n",
                 s.eval.deployed.c_str());
  } else if (cfg.final_eval.episodes > 0) {
    std::fprintf(stderr,
                 "imb train: NO blob passed the end-of-run evaluation (eval.pass_fraction %.2f); no "
                 "deployed.imb written. Try more episodes (--episodes), another seed, or the "
                 "gated-mbpo variant.\n",
                 cfg.final_eval.pass_fraction);
    if (a.require_pass) return cli::kExitFailure;
  }
  return cli::kExitSuccess;
}

}  // namespace

void register_train_commands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train", "Train a controller for a plant (DDPG / IMB-DDPG variants)");
  plants::add_plant_option(*cmd, args->plant);
  std::string variants;
  for (const std::string& name : train::variant_names()) variants += (variants.empty() ? "" : ", ") + name;
  cmd->add_option("--variant", args->variant, "Variant (docs/trainer.md): " + variants + " (default imb, the paper's)");
  cli::add_number_option(*cmd, "--seed", args->seed, "Random seed (default 10)", 0, train::kMaxSeed);
  cli::add_number_option(*cmd, "--episodes", args->episodes, "Real episodes (default 500)", 1);
  cmd->add_option("--out", args->out, "Run folder (default runs/<variant>-s<seed>)");
  cmd->add_option("--config", args->config, "TOML configuration file");
  cmd->add_option("--set", args->sets, "Override a config key: --set ddpg.batch=128 (repeatable)");
  cmd->add_flag("--quiet", args->quiet, "No live progress");
  cmd->add_flag("--require-pass", args->require_pass,
                "Exit 1 when no exported blob passes the end-of-run evaluation");
  cli::add_number_option(*cmd, "--max-minutes", args->max_minutes, "Stop after this many minutes of training", 0.0);
  cli::add_number_option(*cmd, "--threads", args->threads,
                         "Threads that train (run.threads; 0 = automatic: one per CPU, at most 2). "
                         "The results are the same bits for every count",
                         0, train::kMaxThreads);
  cli::report_into(*cmd, "train", exit_code, [cmd, args] { return run_train(*cmd, *args); });
}

}  // namespace imb
