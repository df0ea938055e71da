#include "tools/train/run_output.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "tools/common/atomic_file.hpp"

namespace imb::train {

namespace {
std::string num(double x) {
  if (std::isnan(x)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}
}  // namespace

std::string episode_csv_row(const EpisodeRecord& r) {
  std::string s = std::to_string(r.episode) + (r.real ? ",real," : ",sim,") +
                  std::to_string(r.real_index) + "," + std::to_string(r.steps) + "," +
                  num(r.reward) + "," + num(r.avg40_real) + "," + num(r.sr) + "," +
                  to_string(r.pt_mode) + "," + num(r.ve_loss) + "," +
                  std::to_string(r.real_steps_total) + ",";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", r.wall_s);
  return s + buf;
}

std::string gate_csv_row(const EpisodeRecord& r, bool with_validation) {
  std::string members;
  for (double e : r.ve_val_members) members += (members.empty() ? "" : ";") + num(e);
  const std::string validation =
      with_validation ? "," + num(r.ve_val_error) + "," + (members.empty() ? "nan" : members) : "";
  return std::to_string(r.real_index) + "," + std::to_string(r.deployed_generation) + "," +
         num(r.gate_learner) + "," + num(r.gate_deployed) + "," + (r.deployed_learner ? "1," : "0,") +
         (r.restored_best ? "1," : "0,") + num(r.ve_heldout) + "," + num(r.model_share) + "," +
         std::to_string(r.updates) + validation;
}

EpisodeCsv::EpisodeCsv(const std::filesystem::path& file, const char* header) : file_(file.string()) {
  check_output_target(file);  // the output policy: a regular file, not an input (atomic_file.hpp)
  f_ = std::fopen(file_.c_str(), "w");
  if (f_ == nullptr) throw std::runtime_error("cannot write " + file_ + ": " + std::strerror(errno));
  write_row(header);
}

EpisodeCsv::~EpisodeCsv() {
  if (f_ != nullptr) std::fclose(f_);
}

// Flushed per row: a run in progress can be watched, and a killed one keeps its rows.
void EpisodeCsv::write_row(const std::string& row) {
  if (std::fprintf(f_, "%s\n", row.c_str()) < 0 || std::fflush(f_) != 0)  // a full disk fails the run
    throw std::runtime_error("cannot write " + file_ + ": " + std::strerror(errno));
}

void EpisodeCsv::write(const EpisodeRecord& r) { write_row(episode_csv_row(r)); }

std::map<int, ReachPoint> reach_points(const std::vector<EpisodeRecord>& rows) {
  std::map<int, ReachPoint> out;
  for (const int level : kReachLevels) out[level] = {};
  for (const auto& r : rows) {
    if (!r.real) continue;
    for (auto& [level, p] : out)
      if (!p.episode && r.avg40_real >= level) p = {r.real_index, r.real_steps_total};
  }
  return out;
}

namespace {
nlohmann::ordered_json calibration_json(const std::optional<VeCalibration>& c) {
  if (!c) return nullptr;
  auto finite_or_null = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  auto list = [&](const std::vector<double>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (double x : v) a.push_back(finite_or_null(x));
    return a;
  };
  nlohmann::ordered_json j;
  j["members"] = c->members;
  j["transitions"] = c->transitions;
  j["quantile"] = c->quantile;
  j["factor"] = list(c->factor);
  j["factor_all"] = finite_or_null(c->factor_all);
  j["error_p99"] = list(c->error_p99);
  j["error_p999"] = list(c->error_p999);
  return j;
}
}  // namespace

std::string summary_json(const Trainer& t, const std::vector<EpisodeRecord>& rows, double wall_s, double cpu_s,
                         const std::string& config_file, const std::string& commit,
                         const FinalEval& eval, const std::optional<VeCalibration>& calibration) {
  nlohmann::ordered_json j;
  const auto& c = t.config();
  j[summary_key::kVariant] = c.variant;
  j[summary_key::kSeed] = c.seed;
  j[summary_key::kEpisodes] = t.real_episodes();
  j["episodes_requested"] = c.episodes;
  j[summary_key::kFinalAvg40] = t.avg40();
  j[summary_key::kBestAvg40] = std::isfinite(t.best_avg40()) ? t.best_avg40() : 0.0;  // none before a real episode
  j[summary_key::kRealStepsTotal] = t.real_steps();
  j[summary_key::kSimEpisodes] = t.sim_episodes();
  j["sim_steps_total"] = t.sim_steps();
  j[summary_key::kUpdates] = t.updates();
  j[summary_key::kWallS] = wall_s;
  j[summary_key::kCpuS] = cpu_s;
  j[summary_key::kStepsPerS] = wall_s > 0 ? static_cast<double>(t.real_steps() + t.sim_steps()) / wall_s : 0.0;
  j[summary_key::kConfigFile] = config_file;
  j[summary_key::kCommit] = commit;
  j["stopped_by_time"] = t.stopped_by_time();
  j["pt_entries"] = t.pt().entries();
  if (t.ve() != nullptr) {
    j["ve_members"] = t.ve_ensemble()->size();
    j["ve_trained_samples"] = t.ve_ensemble()->trained_samples();
    j["ve_trained_simulated_samples"] = t.ve_ensemble()->trained_simulated_samples();
    j["disagreement_cuts"] = t.disagreement_cuts();
  }
  j["ve_calibration"] = calibration_json(calibration);
  nlohmann::ordered_json reach;
  for (const auto& [level, point] : reach_points(rows)) reach[std::to_string(level)] = point;
  j[summary_key::kReach] = reach;
  j["deployments"] = t.deployments();
  j["restores"] = t.restores();
  j["best_score"] = t.best_score();
  nlohmann::ordered_json ev;
  for (const BlobEval* b : {&eval.best, &eval.final}) ev[b->file] = *b;
  ev[summary_key::kDeployed] =
      eval.deployed.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(eval.deployed);
  j[summary_key::kFinalEval] = ev;
  return j.dump(2) + "\n";
}

}  // namespace imb::train
