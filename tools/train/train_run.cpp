#include "tools/train/train_run.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <memory>

#include "tools/blob/blob_codec.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/provenance.hpp"
#include "tools/train/blob_eval.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/run_output.hpp"
#include "tools/train/run_staging.hpp"
#include "tools/train/trainer.hpp"
#include "tools/train/ve_bound.hpp"

namespace imb::train {

namespace {

// User + system time of this process: std::clock is process CPU time on Linux.
double process_cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The blob of a snapshot as `imb train` exports it; `calibrate`: with the
// VE bound measured on the held-out split (when the run keeps one).
std::vector<std::uint8_t> blob_bytes(const Trainer& t, const Snapshot& snap, bool calibrate) {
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
  const PlantFacts plant = plant_facts(c);
  in.obs_norm = t.normaliser();
  in.fallback_weights = fallback_weights(c);
  in.bridge_horizon_steps = c.bridge_horizon_steps;
  in.action_scale = static_cast<float>(plant.action_scale);
  in.provenance = "imb train variant=" + c.variant + " seed=" + std::to_string(c.seed) +
                  " episodes=" + std::to_string(t.real_episodes()) + " commit=" + build_commit();
  HostBlob blob = make_plant_blob(in, plant);
  auto bytes = encode_blob(blob);
  // With a held-out split (ensemble variants), the exported VE's own error on
  // it is the blob's calibrated bound; without one the blob carries none.
  if (calibrate && in.ve != nullptr && t.ve_validation() != nullptr) {
    blob.ve_bound = measure_ve_bound(bytes, *t.ve_validation());
    if (!blob.ve_bound.empty()) bytes = encode_blob(blob);
  }
  return bytes;
}

void write_blob(const Trainer& t, const Snapshot& snap, const std::filesystem::path& file) {
  write_file(file.string(), blob_bytes(t, snap, /*calibrate=*/true));
}

// The end-of-run test's episodes (same count and plant seed) of one blob.
EvalResult evaluate_noise_free(const std::vector<std::uint8_t>& bytes, const TrainConfig& c) {
  EvalOptions o;
  o.plant = c.plant.id;
  o.episodes = c.final_eval.episodes;
  o.seed = 1000003ULL + static_cast<std::uint64_t>(c.seed);  // not the training resets
  o.friction = c.plant.friction;
  return evaluate_blob(bytes, o);
}

// One checkpoints.csv row (kCheckpointsHeader): best() and the learner now.
std::string checkpoint_row(const Trainer& t, const EpisodeRecord& r) {
  const TrainConfig& c = t.config();
  const EvalResult best = evaluate_noise_free(blob_bytes(t, t.best(), false), c);
  const EvalResult learner = evaluate_noise_free(blob_bytes(t, t.snapshot(), false), c);
  char row[256];
  std::snprintf(row, sizeof row, "%d,%lld,%d,%d,%.17g,%d,%.17g", r.real_index,
                static_cast<long long>(r.real_steps_total), c.final_eval.episodes, best.balanced(),
                best.mean_return(), learner.balanced(), learner.mean_return());
  return row;
}

// Runs the exported blob on the plant, noise-free, through core's loader and
// compiled model (imb eval's path); these episodes are not training episodes.
BlobEval evaluate_exported(const std::filesystem::path& file, const TrainConfig& c) {
  BlobEval b;
  b.file = file.filename().string();
  b.episodes = c.final_eval.episodes;
  HostBlob blob;
  const auto bytes = read_file(file.string());
  if (decode_blob(bytes, blob) == imbrt::Status::ok) b.ve_bound = blob.ve_bound;
  if (b.episodes == 0) return b;
  const EvalResult r = evaluate_noise_free(bytes, c);
  b.balanced = r.balanced();
  double sum = 0;
  for (int n : r.lengths) sum += n;
  b.mean_steps = sum / static_cast<double>(r.lengths.size());
  b.mean_return = r.mean_return();
  b.worst_abs_theta = r.worst_abs_theta;
  b.rms_theta = r.rms_theta;
  b.worst_abs_x = r.worst_abs_x;
  b.passed = b.balanced >= static_cast<int>(std::ceil(c.final_eval.pass_fraction * b.episodes - 1e-9));
  return b;
}

void print_progress_header() {
  std::fprintf(stderr, "%7s  %-4s  %9s  %4s  %7s  %5s  %-11s  %6s  %9s\n", "episode", "kind", "real", "len",
               "avg40", "SR", "PT", "deploy", "steps/s");
}

std::string numbers(const std::vector<double>& v) {
  std::string s;
  char cell[32];
  for (double x : v) {
    std::snprintf(cell, sizeof cell, "%s%.3g", s.empty() ? "" : " ", x);
    s += cell;
  }
  return s;
}

void print_calibration(const VeCalibration& c) {
  std::fprintf(stderr,
               "imb train: VE ensemble (%d members) on %d held-out transitions: error <= c x disagreement for "
               "%.0f%% with c = %s (all dims at once %.3g); one-step error p99 %s, p99.9 %s (per channel and step)\n",
               c.members, c.transitions, 100 * c.quantile, numbers(c.factor).c_str(), c.factor_all,
               numbers(c.error_p99).c_str(), numbers(c.error_p999).c_str());
}

}  // namespace

TrainingResult run_training(const ResolvedConfig& resolved, const RunOptions& opt) {
  const TrainConfig& cfg = resolved.config();
  // The folder's lock for the whole run; the files go to a staging folder and
  // replace the previous run's only at the end (run_staging.hpp).
  RunStaging staging(opt.out_dir);
  const std::filesystem::path& dir = staging.path();
  write_file_atomically(dir / kConfigToml, config_to_toml(cfg));
  Trainer trainer(resolved);
  // Refuse unexportable shapes before spending the training time.
  write_blob(trainer, trainer.snapshot(), dir / kFinalBlob);

  // Closed before summary.json is written: summary.json marks a finished run.
  auto csv = std::make_unique<EpisodeCsv>(dir / kEpisodesCsv, kEpisodesHeader);
  const bool with_validation = trainer.ve_validation() != nullptr;
  const std::string gate_header = std::string(kGateHeader) + (with_validation ? kGateValidationColumns : "");
  auto gate_csv = std::make_unique<EpisodeCsv>(dir / kGateCsv, gate_header.c_str());
  const int every = cfg.final_eval.every;
  std::unique_ptr<EpisodeCsv> checkpoints;
  if (every > 0) checkpoints = std::make_unique<EpisodeCsv>(dir / kCheckpointsCsv, kCheckpointsHeader);
  std::vector<EpisodeRecord> rows;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start;
  std::int64_t printed_steps = 0;
  int printed_lines = 0;
  trainer.run([&](const EpisodeRecord& r) {
    csv->write(r);
    if (r.real) gate_csv->write_row(gate_csv_row(r, with_validation));
    if (checkpoints && r.real && r.real_index % every == 0) checkpoints->write_row(checkpoint_row(trainer, r));
    rows.push_back(r);
    if (!opt.progress) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_print).count();
    const bool last = r.real && r.real_index >= cfg.episodes;
    if (since < 1.0 && !last) return;
    if (printed_lines++ % 25 == 0) print_progress_header();
    const std::int64_t steps = trainer.real_steps() + trainer.sim_steps();
    std::fprintf(stderr, "%7d  %-4s  %4d/%-4d  %4d  %7.1f  %5.3f  %-11s  %6d  %9.0f\n", r.episode,
                 r.real ? "real" : "sim", r.real_index, cfg.episodes, r.steps, r.avg40_real, r.sr,
                 to_string(r.pt_mode), trainer.deployments(),
                 static_cast<double>(steps - printed_steps) / std::max(since, 1e-9));
    last_print = now;
    printed_steps = steps;
  });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  csv.reset();
  gate_csv.reset();
  checkpoints.reset();

  write_blob(trainer, trainer.snapshot(), dir / kFinalBlob);
  write_blob(trainer, trainer.best(), dir / kBestBlob);
  FinalEval eval;
  eval.best = evaluate_exported(dir / kBestBlob, cfg);
  eval.final = evaluate_exported(dir / kFinalBlob, cfg);
  if (eval.best.passed) eval.deployed = eval.best.file;
  else if (eval.final.passed) eval.deployed = eval.final.file;
  const std::filesystem::path deployed = dir / kDeployedBlob;
  if (!eval.deployed.empty()) write_file(deployed.string(), read_file((dir / eval.deployed).string()));
  const std::optional<VeCalibration> calibration = trainer.ve_calibration();
  if (calibration && opt.progress) print_calibration(*calibration);
  write_file_atomically(dir / kSummaryJson,
                        summary_json(trainer, rows, cfg.record_wall_time ? wall : 0.0,
                                     cfg.record_wall_time ? process_cpu_seconds() : 0.0, opt.config_file,
                                     build_commit(), eval, calibration));
  staging.commit();
  TrainingResult s;
  s.final_avg40 = trainer.avg40();
  s.best_avg40 = trainer.best_avg40();
  s.real_episodes = trainer.real_episodes();
  s.sim_episodes = trainer.sim_episodes();
  s.wall_s = wall;
  s.eval = eval;
  return s;
}

}  // namespace imb::train
