#include "tools/train/train_run.hpp"

#include <chrono>
#include <cstdio>

#include "tools/blob/blob_codec.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/run_output.hpp"
#include "tools/train/trainer.hpp"

#ifndef IMB_GIT_COMMIT
#define IMB_GIT_COMMIT "unknown"
#endif

namespace imb::train {

const char* build_commit() { return IMB_GIT_COMMIT; }

namespace {

void write_blob(const Trainer& t, const Snapshot& snap, const std::filesystem::path& file) {
  Mlp actor = t.agent().actor();
  std::copy(snap.actor.begin(), snap.actor.end(), actor.params());
  ExportInputs in;
  in.actor = &actor;
  std::optional<Mlp> ve;
  if (t.ve() != nullptr) {
    ve.emplace(t.ve()->net());
    std::copy(snap.ve.begin(), snap.ve.end(), ve->params());
    in.ve = &*ve;
    in.ve_params = t.ve()->params();
  }
  const auto& c = t.config();
  in.obs_norm = t.normaliser();
  in.lqr_gains = plant::lqr_gains(c.plant, c.lqr);
  in.bridge_horizon_steps = c.bridge_horizon_steps;
  in.action_scale = static_cast<float>(c.plant.force_mag);
  in.provenance = "imb train variant=" + c.variant + " seed=" + std::to_string(c.seed) +
                  " episodes=" + std::to_string(t.real_episodes()) + " commit=" + build_commit();
  const auto bytes = encode_blob(make_cartpole_blob(in));
  write_file(file.string(), bytes);
}

}  // namespace

RunSummary run_training(const TrainConfig& cfg, const RunOptions& opt) {
  validate_config(cfg);
  std::filesystem::create_directories(opt.out_dir);
  write_text(opt.out_dir / "config.toml", config_to_toml(cfg));
  Trainer trainer(cfg);
  // Refuse unexportable shapes before spending the training time.
  write_blob(trainer, trainer.snapshot(), opt.out_dir / "final.imb");

  EpisodeCsv csv(opt.out_dir / "episodes.csv");
  std::vector<EpisodeRecord> rows;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start;
  std::int64_t printed_steps = 0;
  trainer.run([&](const EpisodeRecord& r) {
    csv.write(r);
    rows.push_back(r);
    if (!opt.progress) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_print).count();
    const bool last = r.real && r.real_index >= cfg.episodes;
    if (since < 1.0 && !last) return;
    const std::int64_t steps = trainer.real_steps() + trainer.sim_steps();
    std::fprintf(stderr,
                 "episode %5d  %-4s  real %4d/%d  len %4d  avg40 %7.1f  SR %.3f  PT %-11s  %7.0f steps/s\n",
                 r.episode, r.real ? "real" : "sim", r.real_index, cfg.episodes, r.steps,
                 r.avg40_real, r.sr, to_string(r.pt_mode),
                 static_cast<double>(steps - printed_steps) / std::max(since, 1e-9));
    last_print = now;
    printed_steps = steps;
  });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  write_blob(trainer, trainer.snapshot(), opt.out_dir / "final.imb");
  write_blob(trainer, trainer.best(), opt.out_dir / "best.imb");
  write_text(opt.out_dir / "summary.json",
             summary_json(trainer, rows, cfg.record_wall_time ? wall : 0.0, opt.config_file,
                          build_commit()));
  RunSummary s;
  s.final_avg40 = trainer.avg40();
  s.best_avg40 = trainer.best_avg40();
  s.real_episodes = trainer.real_episodes();
  s.sim_episodes = trainer.sim_episodes();
  s.wall_s = wall;
  return s;
}

}  // namespace imb::train
