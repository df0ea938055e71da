#include "tools/experiments/run_folder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/number_parse.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, std::size_t line, const std::string& what) {
  std::ostringstream os;
  os << file.string();
  if (line > 0) os << ':' << line;
  os << ": " << what;
  throw RunFolderError(os.str());
}

// The whole file under the input policy (tools/common/input_file.hpp), its
// refusals as RunFolderError.
std::string read_run_file(const fs::path& file, const InputKind& kind) {
  try {
    return read_input_file(file.string(), kind);
  } catch (const cli::FileError& e) {
    throw RunFolderError(e.what());
  }
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// Parses a whole field as an integer or reports which column is wrong.
template <typename Int>
Int parse_int(const std::string& text, const char* column, const fs::path& file, std::size_t line) {
  try {
    return number::parse_integer<Int>(text, column);
  } catch (const std::invalid_argument&) {
    fail(file, line, std::string("column ") + column + ": not an integer: " + quoted_text(text));
  }
}

double parse_double(const std::string& text, const char* column, const fs::path& file,
                    std::size_t line, bool empty_is_nan = false) {
  if (empty_is_nan && (text.empty() || text == "nan" || text == "NaN" || text == "-nan"))
    return std::numeric_limits<double>::quiet_NaN();
  try {
    return number::parse_real<double>(text, column);
  } catch (const std::invalid_argument&) {
    fail(file, line, std::string("column ") + column + ": not a finite number: " + quoted_text(text));
  }
}

EpisodeRow parse_row(const std::vector<std::string>& f, const fs::path& file, std::size_t line) {
  EpisodeRow r;
  r.episode = parse_int<int>(f[0], "episode", file, line);
  if (f[1] == "real") r.kind = EpisodeKind::real;
  else if (f[1] == "sim") r.kind = EpisodeKind::sim;
  else fail(file, line, "column kind: expected 'real' or 'sim', got '" + f[1] + "'");
  r.real_index = parse_int<int>(f[2], "real_index", file, line);
  r.steps = parse_int<int>(f[3], "steps", file, line);
  r.reward = parse_double(f[4], "reward", file, line);
  r.avg40_real = parse_double(f[5], "avg40_real", file, line);
  r.sr = parse_double(f[6], "sr", file, line);
  if (const auto mode = train::pt_mode_from_string(f[7])) r.pt_mode = *mode;
  else fail(file, line, "column pt_mode: expected off, armed or ve_training, got '" + f[7] + "'");
  r.ve_loss = parse_double(f[8], "ve_loss", file, line, /*empty_is_nan=*/true);
  r.real_steps_total = parse_int<std::int64_t>(f[9], "real_steps_total", file, line);
  r.wall_s = parse_double(f[10], "wall_s", file, line);
  return r;
}

// The invariants the report relies on; a file that breaks them was not written
// by a finished `imb train`, and silently plotting it would mislead.
void check_sequence(const EpisodeRow& r, const EpisodeRow* prev, const fs::path& file, std::size_t line) {
  if (!prev && r.episode != 0 && r.episode != 1)
    fail(file, line, "first episode is " + std::to_string(r.episode) + " (expected 0 or 1)");
  const int want_episode = prev ? prev->episode + 1 : r.episode;
  if (r.episode != want_episode)
    fail(file, line, "episode " + std::to_string(r.episode) + " out of order (expected " +
                         std::to_string(want_episode) + ")");
  const int prev_real = prev ? prev->real_index : 0;
  const int want_real = prev_real + (r.kind == EpisodeKind::real ? 1 : 0);
  if (r.real_index != want_real)
    fail(file, line, "real_index " + std::to_string(r.real_index) + " (expected " +
                         std::to_string(want_real) + ")");
  if (r.steps < 0) fail(file, line, "negative steps");
  const std::int64_t prev_steps = prev ? prev->real_steps_total : 0;
  const std::int64_t want_steps = prev_steps + (r.kind == EpisodeKind::real ? r.steps : 0);
  if (r.real_steps_total != want_steps)
    fail(file, line, "real_steps_total " + std::to_string(r.real_steps_total) + " (expected " +
                         std::to_string(want_steps) + ")");
  if (r.kind == EpisodeKind::real && !std::isfinite(r.avg40_real))
    fail(file, line, "avg40_real of a real episode is not finite");
}

// The framing both run CSVs share: the file read by the input policy, CR-LF
// tolerated, the header checked, blank lines skipped, each row's fields (the
// expected count checked) handed to `row` with its line. Returns the line count.
template <class Row>
std::size_t for_each_csv_row(const fs::path& file, const std::string& header, std::size_t fields_per_row, Row&& row) {
  std::istringstream in(read_run_file(file, input_kind::kCsv));
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (line == 1) {
      if (text != header) fail(file, 1, "unexpected header '" + text + "' (expected '" + header + "')");
      continue;
    }
    if (text.empty()) continue;
    const auto fields = split_commas(text);
    if (fields.size() != fields_per_row)
      fail(file, line,
           "expected " + std::to_string(fields_per_row) + " fields, got " + std::to_string(fields.size()));
    row(fields, line);
  }
  if (line == 0) fail(file, 0, "empty file (no header)");
  return line;
}

}  // namespace

std::vector<EpisodeRow> read_episodes_csv(const fs::path& file) {
  std::vector<EpisodeRow> rows;
  for_each_csv_row(file, train::kEpisodesHeader, 11, [&](const auto& fields, std::size_t line) {
    EpisodeRow row = parse_row(fields, file, line);
    check_sequence(row, rows.empty() ? nullptr : &rows.back(), file, line);
    rows.push_back(row);
  });
  if (rows.empty()) fail(file, 0, "no episodes (only the header)");
  return rows;
}

RunSummary read_summary_json(const fs::path& file) {
  std::istringstream in(read_run_file(file, input_kind::kJson));
  nlohmann::json j;
  try {
    in >> j;  // nlohmann's message names the line and column of a syntax error
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, e.what());
  }
  namespace k = train::summary_key;
  using train::number_or_nan;
  RunSummary s;
  std::string key;  // the key being read, for the message of a wrong type
  try {
    if (!j.is_object()) fail(file, 0, "top level is not a JSON object");
    auto field = [&](const char* name) -> const nlohmann::json& {
      key = name;
      if (!j.contains(name)) fail(file, 0, "missing key '" + key + "'");
      return j.at(name);
    };
    s.variant = field(k::kVariant).get<std::string>();
    s.seed = field(k::kSeed).get<int>();
    s.episodes = field(k::kEpisodes).get<int>();
    s.final_avg40 = number_or_nan(field(k::kFinalAvg40));
    s.best_avg40 = number_or_nan(field(k::kBestAvg40));
    s.real_steps_total = field(k::kRealStepsTotal).get<std::int64_t>();
    s.sim_episodes = field(k::kSimEpisodes).get<int>();
    s.wall_s = number_or_nan(field(k::kWallS));
    key = k::kCpuS;
    if (j.contains(key)) s.cpu_s = number_or_nan(j.at(key));
    s.steps_per_s = number_or_nan(field(k::kStepsPerS));
    s.config_file = field(k::kConfigFile).get<std::string>();
    const nlohmann::json& reach = field(k::kReach);
    for (const int level : kReachLevels) {
      const std::string name = std::to_string(level);
      if (!reach.contains(name)) fail(file, 0, std::string(k::kReach) + ": missing level '" + name + "'");
      key = std::string(k::kReach) + "." + name;
      s.reach[level] = reach.at(name).get<ReachPoint>();
    }
    key = k::kUpdates;
    if (j.contains(key)) s.updates = j.at(key).get<std::int64_t>();
    key = k::kFinalEval;
    if (j.contains(key)) {
      const nlohmann::json& ev = j.at(key);
      auto blob = [&](const char* name) -> std::optional<train::BlobEval> {
        if (!ev.contains(name)) return std::nullopt;
        key = std::string(k::kFinalEval) + "." + name;
        train::BlobEval e = ev.at(name).get<train::BlobEval>();
        e.file = name;
        return e;
      };
      s.eval_best = blob(train::kBestBlob);
      s.eval_final = blob(train::kFinalBlob);
      s.deployed = ev.contains(k::kDeployed) && !ev.at(k::kDeployed).is_null();
    }
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, "key '" + key + "': " + e.what());
  }
  if (s.variant.empty()) fail(file, 0, "key 'variant' is empty");
  return s;
}

std::vector<CheckpointRow> read_checkpoints_csv(const fs::path& file) {
  std::vector<CheckpointRow> rows;
  for_each_csv_row(file, train::kCheckpointsHeader, 7, [&](const auto& f, std::size_t line) {
    CheckpointRow r;
    r.real_index = parse_int<int>(f[0], "real_index", file, line);
    r.real_steps_total = parse_int<std::int64_t>(f[1], "real_steps_total", file, line);
    r.episodes = parse_int<int>(f[2], "episodes", file, line);
    r.best_survived = parse_int<int>(f[3], "best_survived", file, line);
    r.best_mean_return = parse_double(f[4], "best_mean_return", file, line);
    r.learner_survived = parse_int<int>(f[5], "learner_survived", file, line);
    r.learner_mean_return = parse_double(f[6], "learner_mean_return", file, line);
    if (!rows.empty() && r.real_index <= rows.back().real_index)
      fail(file, line, "real_index " + std::to_string(r.real_index) + " does not follow " +
                           std::to_string(rows.back().real_index));
    rows.push_back(r);
  });
  return rows;
}

std::string read_plant_id(const fs::path& config_toml) {
  const auto text = read_input_file_if_present(config_toml.string(), input_kind::kToml);
  std::istringstream in(text.value_or(""));
  std::string section;
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line[0] == '[') section = line.substr(1, line.find(']') - 1);
    const std::string key = "id = \"";
    if (section != "plant" || line.rfind(key, 0) != 0 || line.size() < key.size() + 1 || line.back() != '"') continue;
    std::string id = line.substr(key.size(), line.size() - key.size() - 1);
    // A run of a plant this imb does not have: the file's fact (exit 1), not the command line's.
    try {
      input_plant("run", id, 0, config_toml.string() + ":" + std::to_string(number), {});
    } catch (const std::runtime_error& e) {
      throw RunFolderError(e.what());
    }
    return id;
  }
  return plants::default_plant_id();
}

RunFolder read_run_folder(const fs::path& dir) {
  RunFolder run;
  run.dir = dir;
  run.episodes = read_episodes_csv(dir / train::kEpisodesCsv);
  run.summary = read_summary_json(dir / train::kSummaryJson);
  if (fs::exists(dir / train::kCheckpointsCsv)) run.checkpoints = read_checkpoints_csv(dir / train::kCheckpointsCsv);
  run.plant_id = read_plant_id(dir / train::kConfigToml);
  return run;
}

std::optional<std::string> finished_run_problem(const fs::path& dir) {
  if (const auto missing = train::missing_run_file(dir)) return (dir / *missing).string() + ": missing";
  try {
    read_run_folder(dir);
    std::vector<fs::path> blobs{dir / train::kFinalBlob, dir / train::kBestBlob};
    if (fs::exists(dir / train::kDeployedBlob)) blobs.push_back(dir / train::kDeployedBlob);  // absent: none passed
    for (const fs::path& blob : blobs) decode_named_blob(read_file(blob.string()), blob.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return std::nullopt;
}

bool is_run_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / train::kEpisodesCsv, ec);
}

std::vector<fs::path> find_run_folders(const std::vector<fs::path>& args, std::vector<fs::path>& skipped) {
  std::vector<fs::path> found;
  for (const fs::path& arg : args) {
    std::error_code ec;
    if (!fs::is_directory(arg, ec)) throw RunFolderError(arg.string() + ": not a directory");
    if (is_run_folder(arg)) {
      found.push_back(arg);  // named explicitly: a missing summary.json is the reader's error
      continue;
    }
    std::vector<fs::path> inside;
    for (const auto& entry : fs::directory_iterator(arg)) {
      // Hidden folders are sweep attempts in progress or failed (.partial-*), never results.
      if (entry.path().filename().string().front() == '.') continue;
      if (!entry.is_directory() || !is_run_folder(entry.path())) continue;
      if (fs::exists(entry.path() / train::kSummaryJson)) inside.push_back(entry.path());
      else skipped.push_back(entry.path());
    }
    if (inside.empty())
      throw RunFolderError(arg.string() + ": no finished run folder (episodes.csv + summary.json) in it");
    std::sort(inside.begin(), inside.end());
    found.insert(found.end(), inside.begin(), inside.end());
  }
  return found;
}

ReachPoint first_reach(const std::vector<EpisodeRow>& episodes, double level) {
  for (const EpisodeRow& r : episodes)
    if (r.kind == EpisodeKind::real && r.avg40_real >= level) return {r.real_index, r.real_steps_total};
  return {};
}

double final_avg40(const std::vector<EpisodeRow>& episodes) {
  for (auto it = episodes.rbegin(); it != episodes.rend(); ++it)
    if (it->kind == EpisodeKind::real) return it->avg40_real;
  return 0;
}

double window_mean(const std::vector<EpisodeRow>& episodes, int first, int last) {
  double sum = 0;
  int n = 0;
  for (const EpisodeRow& e : episodes)
    if (e.kind == EpisodeKind::real && e.real_index >= first && e.real_index <= last) {
      sum += e.avg40_real;
      ++n;
    }
  return n ? sum / n : std::nan("");
}

const char* to_string(EpisodeKind k) { return k == EpisodeKind::real ? "real" : "sim"; }

}  // namespace imb
