#include "tools/train/run_output.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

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

EpisodeCsv::EpisodeCsv(const std::filesystem::path& file) {
  f_ = std::fopen(file.string().c_str(), "w");
  if (f_ == nullptr) throw std::runtime_error("cannot write " + file.string());
  std::fprintf(f_, "%s\n", kEpisodesHeader);
}

EpisodeCsv::~EpisodeCsv() {
  if (f_ != nullptr) std::fclose(f_);
}

void EpisodeCsv::write(const EpisodeRecord& r) {
  std::fprintf(f_, "%s\n", episode_csv_row(r).c_str());
}

std::vector<ReachLevel> reach_levels(const std::vector<EpisodeRecord>& rows) {
  std::vector<ReachLevel> out{{500}, {1000}, {1500}, {1900}};
  for (const auto& r : rows) {
    if (!r.real) continue;
    for (auto& l : out)
      if (l.episode < 0 && r.avg40_real >= l.level) {
        l.episode = r.real_index;
        l.real_steps = r.real_steps_total;
      }
  }
  return out;
}

std::string summary_json(const Trainer& t, const std::vector<EpisodeRecord>& rows, double wall_s,
                         const std::string& config_file, const std::string& commit) {
  nlohmann::ordered_json j;
  const auto& c = t.config();
  j["variant"] = c.variant;
  j["seed"] = c.seed;
  j["episodes"] = t.real_episodes();
  j["episodes_requested"] = c.episodes;
  j["final_avg40"] = t.avg40();
  j["best_avg40"] = t.best_avg40() < 0 ? 0.0 : t.best_avg40();
  j["real_steps_total"] = t.real_steps();
  j["sim_episodes"] = t.sim_episodes();
  j["sim_steps_total"] = t.sim_steps();
  j["updates"] = t.updates();
  j["wall_s"] = wall_s;
  j["steps_per_s"] = wall_s > 0 ? static_cast<double>(t.real_steps() + t.sim_steps()) / wall_s : 0.0;
  j["config_file"] = config_file;
  j["commit"] = commit;
  j["stopped_by_time"] = t.stopped_by_time();
  j["pt_entries"] = t.pt().entries();
  if (t.ve() != nullptr) {
    j["ve_trained_samples"] = t.ve()->trained_samples();
    j["ve_trained_simulated_samples"] = t.ve()->trained_simulated_samples();
  }
  nlohmann::ordered_json reach;
  for (const auto& l : reach_levels(rows)) {
    nlohmann::ordered_json p;
    p["episode"] = l.episode < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(l.episode);
    p["real_steps"] =
        l.real_steps < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(l.real_steps);
    reach[std::to_string(l.level)] = p;
  }
  j["reach"] = reach;
  return j.dump(2) + "\n";
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + file.string());
  std::fwrite(text.data(), 1, text.size(), f);
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace imb::train
