#include "tools/experiments/run_set.hpp"

#include <cstdio>
#include <sstream>
#include <set>

#include <nlohmann/json.hpp>

#include "tools/common/input_file.hpp"
#include "tools/experiments/sweep_plan.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

using RunKey = std::pair<std::string, int>;  // variant, seed

std::string key_text(const RunKey& k) { return k.first + " seed " + std::to_string(k.second); }

// summary.json's "commit", or "" when the run does not record one.
std::string commit_of(const RunFolder& r) {
  const std::string text = read_input_file((r.dir / train::kSummaryJson).string(), input_kind::kJson);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  const char* key = train::summary_key::kCommit;
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

// config.toml as "section.key" → value, without the keys that differ by design
// between the runs of one sweep (run.variant, run.seed). Empty when absent.
std::map<std::string, std::string> config_of(const RunFolder& r) {
  std::map<std::string, std::string> values;
  std::istringstream in(
      read_input_file_if_present((r.dir / train::kConfigToml).string(), input_kind::kToml).value_or(""));
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string key = section + "." + line.substr(0, eq);
    if (key != "run.variant" && key != "run.seed") values[key] = line.substr(eq + 3);
  }
  return values;
}

// "key k: v1 in A vs v2 in B" for every key on which run `b` differs from run `a`.
void describe_config_difference(const std::map<std::string, std::string>& a, const std::string& a_name,
                                const std::map<std::string, std::string>& b, const std::string& b_name,
                                std::vector<std::string>& out) {
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  for (const std::string& k : keys) {
    const auto ia = a.find(k), ib = b.find(k);
    const std::string va = ia == a.end() ? "(absent)" : ia->second, vb = ib == b.end() ? "(absent)" : ib->second;
    if (va != vb) out.push_back(k + " = " + va + " in " + a_name + " but " + vb + " in " + b_name);
  }
}

void check_duplicates(const std::vector<RunFolder>& runs) {
  std::map<RunKey, fs::path> seen;
  for (const RunFolder& r : runs) {
    const RunKey k{r.summary.variant, r.summary.seed};
    const auto [it, fresh] = seen.emplace(k, r.dir);
    if (!fresh)
      throw RunSetError(key_text(k) + " appears twice (" + it->second.string() + " and " + r.dir.string() +
                        "): a seed counted twice would skew the statistics; pass only one of them");
  }
}

void check_provenance(const std::vector<RunFolder>& runs, RunSetCheck& check) {
  const RunFolder* first_with_config = nullptr;
  std::map<std::string, std::string> first_config;
  for (const RunFolder& r : runs) {
    const std::string commit = commit_of(r);
    if (!commit.empty()) check.commits[commit].push_back(r.dir.string());
    const auto config = config_of(r);
    if (config.empty()) continue;  // runs without config.toml (hand-made) cannot be compared
    if (!first_with_config) {
      first_with_config = &r;
      first_config = config;
    } else if (config != first_config) {
      describe_config_difference(first_config, first_with_config->dir.string(), config, r.dir.string(),
                                 check.config_differences);
    }
  }
}

std::string mixed_message(const RunSetCheck& check) {
  std::string m;
  if (check.commits.size() > 1) {
    m += "the runs come from " + std::to_string(check.commits.size()) + " commits:";
    for (const auto& [commit, dirs] : check.commits)
      m += " " + commit + " (" + std::to_string(dirs.size()) + " runs, e.g. " + dirs.front() + ")";
    m += "; ";
  }
  if (!check.config_differences.empty())
    m += "the runs have different configurations: " + check.config_differences.front() +
         (check.config_differences.size() > 1
              ? " (and " + std::to_string(check.config_differences.size() - 1) + " more differences)"
              : "") + "; ";
  return m + "pass --allow-mixed to report them together";
}

// Runs named by the sweep manifests among `args`, or in the full grid of every
// variant × seed seen (in a finished run or a manifest), that did not finish.
void find_missing(const std::vector<fs::path>& args, const std::vector<RunFolder>& runs, RunSetCheck& check) {
  std::set<RunKey> have, expected;
  std::set<std::string> variants;
  std::set<int> seeds;
  for (const RunFolder& r : runs) {
    have.insert({r.summary.variant, r.summary.seed});
    variants.insert(r.summary.variant);
    seeds.insert(r.summary.seed);
  }
  for (const fs::path& arg : args) {
    if (!fs::exists(arg / kManifestName)) continue;
    const SweepPlan plan = read_manifest(arg);
    for (const RunStatus& s : status_from_files(plan)) {
      const RunKey k{s.run.variant, s.run.seed};
      expected.insert(k);
      variants.insert(k.first);
      seeds.insert(k.second);
      if (have.count(k)) continue;
      if (s.state == RunState::failed) check.failed.push_back(s.detail);
      else check.missing.push_back(key_text(k) + ": " + to_string(s.state) + " (in " + (plan.out / kManifestName).string() + ")");
    }
  }
  for (const std::string& v : variants)
    for (int seed : seeds) {
      const RunKey k{v, seed};
      if (!have.count(k) && !expected.count(k))
        check.missing.push_back(key_text(k) + ": no run folder (another variant has this seed)");
    }
}

}  // namespace

RunSetCheck check_run_set(const std::vector<fs::path>& args, const std::vector<RunFolder>& runs,
                          const std::vector<fs::path>& unfinished, bool allow_mixed) {
  check_duplicates(runs);
  RunSetCheck check;
  check_provenance(runs, check);
  if (!allow_mixed && (check.commits.size() > 1 || !check.config_differences.empty()))
    throw RunSetError(mixed_message(check));
  find_missing(args, runs, check);
  for (const fs::path& u : unfinished)
    check.missing.push_back(u.string() + ": unfinished (no summary.json), not reported");
  return check;
}

void print_run_set_check(const RunSetCheck& check) {
  for (const std::string& m : check.missing) std::fprintf(stderr, "imb report: missing: %s\n", m.c_str());
  for (const std::string& f : check.failed) std::fprintf(stderr, "imb report: failed: %s\n", f.c_str());
  if (check.commits.size() > 1 || !check.config_differences.empty())
    std::fprintf(stderr, "imb report: warning: %s\n", "mixed commits or configurations, reported together (--allow-mixed)");
}

void write_run_set_section(std::ostream& out, const RunSetCheck& check) {
  out << "\n## Completeness and provenance\n\n";
  if (check.missing.empty() && check.failed.empty()) out << "No run is missing or failed.\n";
  for (const std::string& f : check.failed) out << "- failed: " << f << '\n';
  for (const std::string& m : check.missing) out << "- missing: " << m << '\n';
  out << '\n';
  if (check.commits.size() == 1) out << "All runs with a recorded commit: `" << check.commits.begin()->first << "`.\n";
  if (check.commits.size() > 1) {
    out << "**Mixed commits** (reported together with --allow-mixed):";
    for (const auto& [commit, dirs] : check.commits) out << " `" << commit << "` (" << dirs.size() << " runs)";
    out << ".\n";
  }
  if (!check.config_differences.empty()) {
    out << "**Mixed configurations** (reported together with --allow-mixed):\n";
    for (const std::string& d : check.config_differences) out << "- " << d << '\n';
  }
}

}  // namespace imb
