// `imb report DIR...`: run folders → report.md, report.csv and the Fig. 8-style
// learning curves (gnuplot, pngcairo). Aggregation is separate from writing so
// the tests can check the numbers without a plot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "tools/common/atomic_file.hpp"
#include "tools/common/folder_lock.hpp"
#include "tools/common/gnuplot.hpp"
#include "tools/common/provenance.hpp"
#include "tools/common/text_format.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/experiments/report_checkpoints.hpp"
#include "tools/experiments/report_commands.hpp"
#include "tools/experiments/report_head_to_head.hpp"
#include "tools/experiments/report_per_seed.hpp"
#include "tools/experiments/report_plots.hpp"
#include "tools/train/train_config.hpp"
#include "tools/experiments/run_set.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Mean and sample standard deviation (n − 1); the deviation of one value is 0.
std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {0, 0};
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return {mean, 0};
  double sq = 0;
  for (double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / static_cast<double>(v.size() - 1))};
}

CurvePoint curve_point(double x, const std::vector<double>& values) {
  const auto [m, s] = mean_std(values);
  return {x, m, s, static_cast<int>(values.size())};
}

int variant_rank(const std::string& v) {
  const auto& names = train::variant_names();  // the trainer's order; unknown variants rank last
  return static_cast<int>(std::find(names.begin(), names.end(), v) - names.begin());
}

std::vector<const EpisodeRow*> real_rows(const RunFolder& run) {
  std::vector<const EpisodeRow*> rows;
  for (const EpisodeRow& r : run.episodes)
    if (r.kind == EpisodeKind::real) rows.push_back(&r);
  return rows;
}

// avg40 against the real-episode index: every seed that has episode i counts.
std::vector<CurvePoint> curve_by_episode(const std::vector<const RunFolder*>& runs) {
  std::vector<std::vector<double>> at;  // at[i-1]: values of real episode i
  for (const RunFolder* run : runs)
    for (const EpisodeRow* r : real_rows(*run)) {
      if (static_cast<int>(at.size()) < r->real_index) at.resize(r->real_index);
      at[r->real_index - 1].push_back(r->avg40_real);
    }
  std::vector<CurvePoint> curve;
  for (std::size_t i = 0; i < at.size(); ++i) curve.push_back(curve_point(static_cast<double>(i + 1), at[i]));
  return curve;
}

// avg40 against cumulative real steps on a uniform grid up to the end of the
// variant's SHORTEST run, so every point averages all seeds (a tail carried by
// the few longest runs would be biased towards them). A run's value at x is
// the avg40 of its last real episode finished by x, 0 before its first one.
std::vector<CurvePoint> curve_by_steps(const std::vector<const RunFolder*>& runs, int grid) {
  std::int64_t shortest = -1;
  for (const RunFolder* run : runs) {
    const auto rows = real_rows(*run);
    const std::int64_t total = rows.empty() ? 0 : rows.back()->real_steps_total;
    shortest = shortest < 0 ? total : std::min(shortest, total);
  }
  std::vector<CurvePoint> curve;
  if (shortest <= 0 || grid < 1) return curve;
  for (int k = 1; k <= grid; ++k) {
    const double x = static_cast<double>(shortest) * k / grid;
    std::vector<double> values;
    for (const RunFolder* run : runs) {
      double value = 0;
      for (const EpisodeRow* r : real_rows(*run)) {
        if (static_cast<double>(r->real_steps_total) > x) break;
        value = r->avg40_real;
      }
      values.push_back(value);
    }
    curve.push_back(curve_point(x, values));
  }
  return curve;
}

// Median with non-reaching seeds as +infinity; empty when the median is one of them.
std::optional<double> censored_median(std::vector<double> v, std::size_t seeds) {
  v.resize(seeds, std::numeric_limits<double>::infinity());
  const double m = median(v);
  return std::isfinite(m) ? std::optional<double>(m) : std::nullopt;
}

void add_window_and_eval_stats(const std::vector<const RunFolder*>& members, VariantStats& v) {
  double mid = 0, late = 0;
  v.mid_min = v.late_min = std::numeric_limits<double>::infinity();
  std::int64_t updates = 0, real_steps = 0;
  double balanced = 0;
  for (const RunFolder* r : members) {
    const double m = window_mean(r->episodes, v.mid_first, v.window_last);
    const double l = window_mean(r->episodes, v.late_first, v.window_last);
    mid += m;
    late += l;
    v.mid_min = std::min(v.mid_min, m);
    v.late_min = std::min(v.late_min, l);
    updates += r->summary.updates;
    real_steps += r->summary.real_steps_total;
    v.max_real_episodes = std::max(v.max_real_episodes, r->summary.episodes);
    if (r->summary.deployed) ++v.deployed_seeds;
    if (const auto& e = r->summary.eval_best; e && e->episodes > 0) {
      ++v.eval_seeds;
      if (e->balanced == e->episodes) ++v.eval_passed;
      balanced += e->balanced;
      v.eval_worst_theta = std::max(v.eval_worst_theta, e->worst_abs_theta);
      v.eval_worst_x = std::max(v.eval_worst_x, e->worst_abs_x);
      v.eval_rms_theta += e->rms_theta;
      v.eval_mean_return += e->mean_return;
    }
  }
  const double n = static_cast<double>(members.size());
  v.mid_mean = mid / n;
  v.late_mean = late / n;
  v.updates_per_real_step = real_steps ? static_cast<double>(updates) / static_cast<double>(real_steps) : 0;
  if (v.eval_seeds) {
    v.eval_balanced_mean = balanced / v.eval_seeds;
    v.eval_rms_theta /= v.eval_seeds;
    v.eval_mean_return /= v.eval_seeds;
  }
  for (const RunFolder* r : members) {
    std::vector<CurvePoint> c;
    for (const EpisodeRow* e : real_rows(*r)) c.push_back({static_cast<double>(e->real_index), e->avg40_real, 0, 1});
    v.per_seed.push_back(std::move(c));
  }
}

using text::fmt;
// A median of whole counts is whole or ends in .5: print it as it is (232662.5, not 232662).
std::string median_text(double m) { return fmt("%.10g", m); }
std::string fmt_opt(const std::optional<double>& v) { return v ? median_text(*v) : ""; }

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string window_name(int first, int last) { return std::to_string(first) + "_" + std::to_string(last); }

void write_csv(std::ostream& out, const ReportPlant& plant, const std::vector<VariantStats>& stats) {
  out << "variant,seeds,final_avg40_mean,final_avg40_std";
  for (int level : plant.levels)
    out << ",reach" << level << "_seeds,reach" << level << "_median_episodes,reach" << level
        << "_median_real_steps,reach" << level << "_median_episodes_all,reach" << level
        << "_median_real_steps_all,reach" << level << "_episode_share";
  const std::string mid = stats.empty() ? "" : window_name(stats[0].mid_first, stats[0].window_last);
  const std::string late = stats.empty() ? "" : window_name(stats[0].late_first, stats[0].window_last);
  out << ",avg40_" << mid << "_mean,avg40_" << mid << "_min,avg40_" << late << "_mean,avg40_" << late
      << "_min,updates_per_real_step,eval_seeds,eval_all_" << plant.survived << "_seeds,eval_" << plant.survived
      << "_mean,eval_worst_abs_theta,eval_rms_theta_mean,eval_worst_abs_x,deployed_seeds"
      << (plant.measures_return ? ",eval_mean_return" : "") << '\n';
  for (const VariantStats& v : stats) {
    out << v.variant << ',' << v.seeds.size() << ',' << fmt("%.6g", v.final_mean) << ','
        << fmt("%.6g", v.final_std);
    for (const LevelStats& l : v.levels)
      out << ',' << l.seeds_reaching << ',' << fmt_opt(l.median_episodes) << ','
          << fmt_opt(l.median_real_steps) << ',' << fmt_opt(l.median_all_episodes) << ','
          << fmt_opt(l.median_all_real_steps) << ',' << fmt("%.4f", l.episode_fraction);
    out << ',' << fmt("%.6g", v.mid_mean) << ',' << fmt("%.6g", v.mid_min) << ',' << fmt("%.6g", v.late_mean)
        << ',' << fmt("%.6g", v.late_min) << ',' << fmt("%.4f", v.updates_per_real_step) << ',' << v.eval_seeds
        << ',' << v.eval_passed << ',' << fmt("%.6g", v.eval_balanced_mean) << ','
        << fmt("%.6g", v.eval_worst_theta) << ',' << fmt("%.6g", v.eval_rms_theta) << ','
        << fmt("%.6g", v.eval_worst_x) << ',' << v.deployed_seeds;
    if (plant.measures_return) out << ',' << fmt("%.6g", v.eval_mean_return);
    out << '\n';
  }
}

void write_markdown(std::ostream& out, const ReportOptions& o, const ReportPlant& plant,
                    const std::vector<VariantStats>& stats, const std::vector<RunFolder>& runs) {
  out << "# " << o.title << "\n\n";
  std::int64_t most_steps = 0;
  for (const RunFolder& r : runs) most_steps = std::max(most_steps, r.summary.real_steps_total);
  out << runs.size() << " runs. Reach columns, per level of the last-40 average of real episodes"
      << (plant.measures_return ? " (their return)" : "")
      << ": seeds reaching it / median real episodes and median real environment steps to get there over ALL "
         "seeds, a seed that never reached it counting as not reached (\"> N\" when the median seed did "
         "not) / share of all real episodes that "
      << (plant.measures_return ? "returned at least that much" : "lasted at least that many steps") << ".\n\n";
  out << "| variant | seeds | final avg40 (mean ± std) |";
  for (int level : plant.levels) out << " ≥" << level << " seeds | episodes | real steps | share |";
  out << "\n|---|---|---|";
  for (std::size_t i = 0; i < plant.levels.size(); ++i) out << "---|---|---|---|";
  out << '\n';
  for (const VariantStats& v : stats) {
    out << "| " << v.variant << " | " << v.seeds.size() << " | " << fmt("%.1f", v.final_mean) << " ± "
        << fmt("%.1f", v.final_std) << " |";
    for (const LevelStats& l : v.levels)
      out << ' ' << l.seeds_reaching << '/' << v.seeds.size() << " | "
          << (l.median_all_episodes ? median_text(*l.median_all_episodes) : "> " + std::to_string(v.max_real_episodes))
          << " | "
          << (l.median_all_real_steps ? median_text(*l.median_all_real_steps) : "> " + std::to_string(most_steps))
          << " | " << fmt("%.0f", 100.0 * l.episode_fraction) << " % |";
    out << '\n';
  }
  const std::string mid = stats.empty() ? "" : std::to_string(stats[0].mid_first) + "–" + std::to_string(stats[0].window_last);
  const std::string late = stats.empty() ? "" : std::to_string(stats[0].late_first) + "–" + std::to_string(stats[0].window_last);
  const std::string& word = plant.survived;
  out << "\nStability, budget and the end-of-run test. Mean last-40 average over real episodes " << mid << " and "
      << late << " (mean over seeds / the worst seed); gradient updates per real step; `best.imb` of each "
         "seed run on the plant without noise after training (these test episodes are not training "
         "episodes): seeds whose blob " << word << " every test episode, mean " << word << " episodes, worst |θ|"
      << (plant.has_position ? " and |x|" : "") << " over all seeds, mean RMS θ"
      << (plant.measures_return ? ", mean test return (mean over seeds)" : "") << "; seeds with a deployed blob.\n\n"
      << "| variant | avg40 " << mid << " | worst seed | avg40 " << late << " | worst seed | updates / real step | "
      << "test: seeds all " << word << " | " << word << " (mean) | worst \\|θ\\| rad | RMS θ rad | "
      << (plant.has_position ? "worst \\|x\\| m | " : "") << (plant.measures_return ? "mean return | " : "")
      << "deployed |\n|---|---|---|---|---|---|---|---|---|---|" << (plant.has_position ? "---|" : "")
      << (plant.measures_return ? "---|" : "") << "---|\n";
  for (const VariantStats& v : stats) {
    out << "| " << v.variant << " | " << fmt("%.0f", v.mid_mean) << " | " << fmt("%.0f", v.mid_min) << " | "
        << fmt("%.0f", v.late_mean) << " | " << fmt("%.0f", v.late_min) << " | "
        << fmt("%.2f", v.updates_per_real_step) << " | ";
    if (v.eval_seeds) {
      out << v.eval_passed << '/' << v.eval_seeds << " | " << fmt("%.1f", v.eval_balanced_mean) << " | "
          << fmt("%.3f", v.eval_worst_theta) << " | " << fmt("%.4f", v.eval_rms_theta) << " | ";
      if (plant.has_position) out << fmt("%.2f", v.eval_worst_x) << " | ";
      if (plant.measures_return) out << fmt("%.1f", v.eval_mean_return) << " | ";
      out << v.deployed_seeds << '/' << v.seeds.size() << " |\n";
    } else {
      out << "— | — | — | — | " << (plant.has_position ? "— | " : "") << (plant.measures_return ? "— | " : "")
          << "— |\n";
    }
  }
  out << '\n';
  write_head_to_head_markdown(out, head_to_head(runs, kHeadToHeadBaselines, plant.levels), plant.levels);
  if (!plant.reference.empty()) out << plant.reference << "\n\n";
  write_checkpoint_markdown(out, plant, runs, "ddpg", variant_names_of(stats));
  out << "Against real steps, each variant's curve ends where its shortest run ends, so every point "
         "averages all of its seeds.\n\n";
  out << "![learning curves](learning_curves.png)\n\n![one panel per variant](learning_curves_by_variant.png)\n\n"
         "![against real steps](real_steps.png)\n\n";
  out << "## Runs\n\n| run | variant | seed | real episodes | final avg40 | best avg40 |";
  for (int level : plant.levels) out << " ep. to " << level << " |";
  out << " sim episodes | wall s | CPU s |\n|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < plant.levels.size(); ++i) out << "---|";
  out << "---|---|---|\n";
  double cpu_total = 0;
  int cpu_runs = 0;
  for (const RunFolder& r : runs) {
    const auto reals = real_rows(r);
    out << "| " << r.dir.filename().string() << " | " << r.summary.variant << " | " << r.summary.seed
        << " | " << (reals.empty() ? 0 : reals.back()->real_index) << " | "
        << fmt("%.1f", final_avg40(r.episodes)) << " | " << fmt("%.1f", r.summary.best_avg40) << " |";
    for (int level : plant.levels) {
      const ReachPoint p = first_reach(r.episodes, level);
      out << ' ' << (p.episode ? std::to_string(*p.episode) : "—") << " |";
    }
    out << ' ' << r.summary.sim_episodes << " | " << fmt("%.1f", r.summary.wall_s) << " | "
        << (r.summary.cpu_s ? fmt("%.1f", *r.summary.cpu_s) : "—") << " |\n";
    if (r.summary.cpu_s) {
      cpu_total += *r.summary.cpu_s;
      ++cpu_runs;
    }
  }
  if (cpu_runs > 0)
    out << "\nCPU time of the " << cpu_runs << " runs that record it: " << fmt("%.2f", cpu_total / 3600)
        << " h, i.e. at least " << fmt("%.2f", cpu_total / 7200) << " h of wall time on 2 cores.\n";
  out << "\nProduced by `" << o.command << "` at commit `" << build_commit() << "` on " << cpu_model()
      << ".\n";
}

template <typename Writer>
std::string text_of(Writer&& write) {
  std::ostringstream out;
  write(out);
  return out.str();
}

// The report derives reach points from episodes.csv; the trainer's own copy in
// summary.json should agree, and a mismatch points at a bug on one side.
void warn_if_reach_disagrees(const RunFolder& r) {
  for (const auto& [level, claimed] : r.summary.reach) {
    const ReachPoint derived = first_reach(r.episodes, level);
    if (derived.episode != claimed.episode || derived.real_steps != claimed.real_steps)
      std::fprintf(stderr, "imb report: warning: %s: summary.json reach.%d (episode %s) disagrees with episodes.csv "
                   "(episode %s); the table uses episodes.csv\n", r.dir.c_str(), level,
                   claimed.episode ? std::to_string(*claimed.episode).c_str() : "null",
                   derived.episode ? std::to_string(*derived.episode).c_str() : "null");
  }
}

}  // namespace

std::vector<std::string> variant_names_of(const std::vector<VariantStats>& stats) {
  std::vector<std::string> names;
  for (const VariantStats& v : stats) names.push_back(v.variant);
  return names;
}

std::vector<VariantStats> aggregate_runs(const std::vector<RunFolder>& runs, int step_grid) {
  return aggregate_runs(runs, report_plant(plant_of_runs(runs)), step_grid);
}

std::vector<VariantStats> aggregate_runs(const std::vector<RunFolder>& runs, const ReportPlant& plant,
                                         int step_grid) {
  int budget = 0;  // the longest run's real episodes: the stability windows' end
  for (const RunFolder& r : runs)
    for (const EpisodeRow& e : r.episodes) budget = std::max(budget, e.real_index);
  std::map<std::string, std::vector<const RunFolder*>> groups;
  for (const RunFolder& r : runs) groups[r.summary.variant].push_back(&r);
  std::vector<std::string> order;
  for (const auto& g : groups) order.push_back(g.first);
  std::stable_sort(order.begin(), order.end(),
                   [](const std::string& a, const std::string& b) { return variant_rank(a) < variant_rank(b); });
  std::vector<VariantStats> out;
  for (const std::string& name : order) {
    const auto& members = groups[name];
    VariantStats v;
    v.variant = name;
    v.window_last = budget;
    v.mid_first = budget / 5 + 1;
    v.late_first = 3 * budget / 5 + 1;
    std::vector<double> finals;
    for (const RunFolder* r : members) {
      v.seeds.push_back(r->summary.seed);
      finals.push_back(final_avg40(r->episodes));
    }
    std::tie(v.final_mean, v.final_std) = mean_std(finals);
    for (int level : plant.levels) {
      LevelStats l;
      l.level = level;
      std::vector<double> episodes, steps;
      for (const RunFolder* r : members) {
        const ReachPoint p = first_reach(r->episodes, level);
        if (!p.episode) continue;
        episodes.push_back(*p.episode);
        steps.push_back(static_cast<double>(*p.real_steps));
      }
      l.seeds_reaching = static_cast<int>(episodes.size());
      if (!episodes.empty()) {
        l.median_episodes = median(episodes);
        l.median_real_steps = median(steps);
      }
      l.median_all_episodes = censored_median(episodes, members.size());
      l.median_all_real_steps = censored_median(steps, members.size());
      long at_level = 0, total = 0;
      for (const RunFolder* r : members)
        for (const EpisodeRow* e : real_rows(*r)) {
          ++total;
          at_level += plant.measure(*e) >= level ? 1 : 0;
        }
      l.episode_fraction = total ? static_cast<double>(at_level) / static_cast<double>(total) : 0;
      v.levels.push_back(l);
    }
    add_window_and_eval_stats(members, v);
    v.by_episode = curve_by_episode(members);
    v.by_real_steps = curve_by_steps(members, step_grid);
    out.push_back(std::move(v));
  }
  return out;
}

void write_report(const ReportOptions& options) {
  if (options.dirs.empty()) throw std::runtime_error("no run folders given");
  std::vector<fs::path> skipped;
  const std::vector<fs::path> folders = find_run_folders(options.dirs, skipped);
  for (const fs::path& s : skipped)
    std::fprintf(stderr, "imb report: skipping %s (no summary.json: unfinished or failed run)\n", s.c_str());
  std::vector<RunFolder> runs;
  for (const fs::path& f : folders) runs.push_back(read_run_folder(f));
  for (const RunFolder& r : runs) warn_if_reach_disagrees(r);
  const ReportPlant plant = report_plant(plant_of_runs(runs));
  ReportOptions o = options;
  if (o.title.empty()) o.title = plant.name + ": last-40 average of real episodes (mean ± std over seeds)";
  const RunSetCheck run_set = check_run_set(o.dirs, runs, skipped, o.allow_mixed);  // run_set.hpp
  print_run_set_check(run_set);
  const std::vector<VariantStats> stats = aggregate_runs(runs, plant);
  const fs::path out = o.out.empty() ? o.dirs.front() : o.out;
  std::optional<FolderLock> lock;  // one command at a time writes `out`
  try {
    if (!o.caller_holds_lock) lock.emplace(out);
  } catch (const FolderBusy& e) {  // typically a sweep still running there: reading it is fine
    throw FolderBusy(std::string(e.what()) + "; write this report elsewhere with --out");
  }
  StagedFiles files(out);  // the tables, report.md and the plot inputs appear together
  const auto h2h = head_to_head(runs, kHeadToHeadBaselines, plant.levels);
  files.write("report.csv", text_of([&](std::ostream& os) { write_csv(os, plant, stats); }));
  files.write("head_to_head.csv", text_of([&](std::ostream& os) { write_head_to_head_csv(os, h2h, plant.levels); }));
  files.write("per_seed.csv", text_of([&](std::ostream& os) {
                write_per_seed_csv(os, runs, plant, stats.empty() ? 0 : stats[0].mid_first,
                                   stats.empty() ? 0 : stats[0].late_first, stats.empty() ? 0 : stats[0].window_last);
              }));
  if (has_checkpoints(plant, runs)) {
    const auto order = variant_names_of(stats);
    files.write("checkpoint_reach.csv",
                text_of([&](std::ostream& os) { write_checkpoint_csv(os, plant, runs, "ddpg", order); }));
    stage_checkpoint_plot(files, o.title, plant, runs, order);
  }
  files.write("report.md", text_of([&](std::ostream& os) {
                write_markdown(os, o, plant, stats, runs);
                write_run_set_section(os, run_set);
              }));
  stage_learning_curves(files, o, plant, stats);
  files.commit();
  if (o.render) {
    render_learning_curves(out, o, plant, stats, runs, "; data and learning_curves.gp are in " + out.string());
  }
  std::fprintf(stderr, "imb report: %zu runs, %zu variants -> %s/report.md\n", runs.size(), stats.size(),
               out.c_str());
}

std::string current_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  for (std::string arg; std::getline(in, arg, '\0');) args.push_back(arg);
  std::string line = "imb";  // argv[0] is wherever the binary happened to be
  for (std::size_t i = 1; i < args.size(); ++i) {
    const bool plain = !args[i].empty() && args[i].find_first_of(" \t'\"$\\*?;&|<>()") == std::string::npos;
    line += " " + (plain ? args[i] : shell_quote(args[i]));
  }
  return line;
}

void register_report_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Turn run folders into report.md/.csv and learning-curve PNGs");
  cmd->add_option("dirs", options->dirs, "Run folders, or folders containing them (one level)")->required();
  cmd->add_option("--out", options->out, "Output folder (default: the first DIR)");
  cmd->add_option("--title", options->title, "Plot and report title");
  cmd->add_flag("--allow-mixed", options->allow_mixed, "Report runs of different commits or configurations together");
  cli::report_into(*cmd, "report", exit_code, [options] {
    options->command = current_command_line();
    write_report(*options);
    return cli::kExitSuccess;
  });
}

}  // namespace imb
