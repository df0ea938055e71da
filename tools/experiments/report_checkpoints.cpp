#include "tools/experiments/report_checkpoints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "tools/common/gnuplot.hpp"
#include "tools/common/text_format.hpp"
#include "tools/experiments/report_plots.hpp"

namespace imb {
namespace {

using text::fmt;

const char* blob_name(TestedBlob b) { return b == TestedBlob::best ? "best.imb" : "learner"; }

double mean_return(const CheckpointRow& r, TestedBlob b) {
  return b == TestedBlob::best ? r.best_mean_return : r.learner_mean_return;
}

// The variants in the report's order, each with its runs by seed.
using BySeed = std::map<int, const RunFolder*>;
std::vector<std::pair<std::string, BySeed>> group(const std::vector<RunFolder>& runs,
                                                  const std::vector<std::string>& order) {
  std::vector<std::pair<std::string, BySeed>> groups;
  for (const std::string& v : order) {
    BySeed seeds;
    for (const RunFolder& r : runs)
      if (r.summary.variant == v && !r.checkpoints.empty()) seeds[r.summary.seed] = &r;
    if (!seeds.empty()) groups.emplace_back(v, std::move(seeds));
  }
  return groups;
}

std::vector<std::string> variant_order(const std::vector<RunFolder>& runs, std::vector<std::string> order = {}) {
  for (const RunFolder& r : runs)
    if (std::find(order.begin(), order.end(), r.summary.variant) == order.end()) order.push_back(r.summary.variant);
  return order;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Real steps to the level, +infinity when the run never reached it.
double steps_or_inf(const RunFolder& r, TestedBlob b, double level) {
  const TestReach t = first_test_reach(r.checkpoints, b, level);
  return t.real_steps ? static_cast<double>(*t.real_steps) : std::numeric_limits<double>::infinity();
}

std::string steps_text(double steps, const RunFolder& r) {
  return std::isfinite(steps) ? fmt("%.0f", steps) : "> " + std::to_string(r.checkpoints.back().real_steps_total);
}

std::string median_text(const std::vector<double>& steps, std::int64_t most) {
  const double m = median(steps);
  return std::isfinite(m) ? fmt("%.10g", m) : "> " + std::to_string(most);
}

// A variant's steps over the baseline's on one seed: "0.42"; "< 0.42" when the
// baseline never reached the level (its last checkpoint in the denominator);
// "—" when the variant never did.
struct Ratio {
  double value = std::numeric_limits<double>::quiet_NaN();
  bool upper_bound = false;  // the true ratio is below value
  std::string text() const {
    if (std::isnan(value)) return "—";
    return (upper_bound ? "< " : "") + fmt("%.2f", value);
  }
};
Ratio ratio(const RunFolder& v, const RunFolder& base, TestedBlob b, double level) {
  const double sv = steps_or_inf(v, b, level), sb = steps_or_inf(base, b, level);
  if (!std::isfinite(sv)) return {};
  if (!std::isfinite(sb)) return {sv / static_cast<double>(base.checkpoints.back().real_steps_total), true};
  return {sv / sb, false};
}

void variant_table(std::ostream& out, const std::vector<std::pair<std::string, BySeed>>& groups, double level) {
  out << "| variant | seeds | best.imb: seeds | median real steps | learner: seeds | median real steps | "
         "last checkpoint: best.imb mean return | learner mean return |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [variant, seeds] : groups) {
    std::int64_t most = 0;
    out << "| " << variant << " | " << seeds.size() << " |";
    for (TestedBlob b : {TestedBlob::best, TestedBlob::learner}) {
      std::vector<double> steps;
      for (const auto& [seed, run] : seeds) {
        steps.push_back(steps_or_inf(*run, b, level));
        most = std::max(most, run->checkpoints.back().real_steps_total);
      }
      const auto reached = std::count_if(steps.begin(), steps.end(), [](double s) { return std::isfinite(s); });
      out << ' ' << reached << '/' << seeds.size() << " | " << median_text(steps, most) << " |";
    }
    double best = 0, learner = 0;
    for (const auto& [seed, run] : seeds) {
      best += run->checkpoints.back().best_mean_return;
      learner += run->checkpoints.back().learner_mean_return;
    }
    const double n = static_cast<double>(seeds.size());
    out << ' ' << fmt("%.1f", best / n) << " | " << fmt("%.1f", learner / n) << " |\n";
  }
  out << '\n';
}

std::vector<int> all_seeds(const std::vector<std::pair<std::string, BySeed>>& groups) {
  std::vector<int> seeds;
  for (const auto& g : groups)
    for (const auto& [seed, run] : g.second)
      if (std::find(seeds.begin(), seeds.end(), seed) == seeds.end()) seeds.push_back(seed);
  std::sort(seeds.begin(), seeds.end());
  return seeds;
}

void seed_table(std::ostream& out, const std::vector<std::pair<std::string, BySeed>>& groups, double level) {
  out << "Real steps per seed (best.imb / learner; \"> N\": not reached by the last checkpoint, N real steps):\n\n"
         "| seed |";
  for (const auto& g : groups) out << ' ' << g.first << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < groups.size(); ++i) out << "---|";
  out << '\n';
  for (int seed : all_seeds(groups)) {
    out << "| " << seed << " |";
    for (const auto& g : groups) {
      const auto it = g.second.find(seed);
      if (it == g.second.end()) {
        out << " — |";
        continue;
      }
      out << ' ' << steps_text(steps_or_inf(*it->second, TestedBlob::best, level), *it->second) << " / "
          << steps_text(steps_or_inf(*it->second, TestedBlob::learner, level), *it->second) << " |";
    }
    out << '\n';
  }
  out << '\n';
}

void ratio_table(std::ostream& out, const std::vector<std::pair<std::string, BySeed>>& groups,
                 const std::string& baseline, double level) {
  const auto base = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == baseline; });
  if (base == groups.end()) return;
  const std::vector<int> seeds = all_seeds(groups);
  out << "Real steps against `" << baseline << "`'s on the same seed (variant / " << baseline
      << "; \"< r\": " << baseline << " never reached the level, its last checkpoint in the denominator; "
      << "\"—\": the variant never reached it). Seeds at most 1/3: of the seeds both ran.\n\n| variant | blob |";
  for (int s : seeds) out << " s" << s << " |";
  out << " median | seeds ≤ 1/3 |\n|---|---|";
  for (std::size_t i = 0; i < seeds.size(); ++i) out << "---|";
  out << "---|---|\n";
  for (const auto& [variant, runs] : groups) {
    if (variant == baseline) continue;
    for (TestedBlob b : {TestedBlob::best, TestedBlob::learner}) {
      out << "| " << variant << " | " << blob_name(b) << " |";
      std::vector<double> values;
      int both = 0, third = 0;
      for (int s : seeds) {
        const auto v = runs.find(s), d = base->second.find(s);
        if (v == runs.end() || d == base->second.end()) {
          out << " |";
          continue;
        }
        ++both;
        const Ratio r = ratio(*v->second, *d->second, b, level);
        values.push_back(std::isnan(r.value) ? std::numeric_limits<double>::infinity() : r.value);
        third += !std::isnan(r.value) && r.value <= 1.0 / 3.0 ? 1 : 0;
        out << ' ' << r.text() << " |";
      }
      const double m = values.empty() ? std::nan("") : median(values);
      out << ' ' << (std::isfinite(m) ? fmt("%.2f", m) : "—") << " | " << third << '/' << both << " |\n";
    }
  }
  out << '\n';
}

}  // namespace

TestReach first_test_reach(const std::vector<CheckpointRow>& rows, TestedBlob blob, double level) {
  for (const CheckpointRow& r : rows)
    if (mean_return(r, blob) >= level) return {r.real_index, r.real_steps_total};
  return {};
}

bool has_checkpoints(const ReportPlant& plant, const std::vector<RunFolder>& runs) {
  return !plant.test_levels.empty() &&
         std::any_of(runs.begin(), runs.end(), [](const RunFolder& r) { return !r.checkpoints.empty(); });
}

void write_checkpoint_markdown(std::ostream& out, const ReportPlant& plant, const std::vector<RunFolder>& runs,
                               const std::string& baseline, const std::vector<std::string>& order) {
  if (!has_checkpoints(plant, runs)) return;
  const auto groups = group(runs, variant_order(runs, order));
  int episodes = 0;
  for (const RunFolder& r : runs)
    if (!r.checkpoints.empty()) episodes = r.checkpoints.front().episodes;
  for (int level : plant.test_levels) {
    out << "## Checkpoint tests: real steps to a mean test return ≥ " << level << "\n\n"
        << "During each run (`eval.every`), two blobs were exported and run " << episodes
        << " noise-free episodes from the plant's reset distribution (the end-of-run test's episodes): "
           "**best.imb** as it was then (what the run would ship) and the **learner** (final.imb as it was then). "
           "Real environment steps to the first checkpoint whose mean return was ≥ "
        << level << "; a seed that never reached it counts as not reached (median \"> N\").\n\n";
    variant_table(out, groups, level);
    seed_table(out, groups, level);
    ratio_table(out, groups, baseline, level);
  }
  out << "![checkpoint tests](" << kTestReturnsPng << ")\n\n";
}

void write_checkpoint_csv(std::ostream& out, const ReportPlant& plant, const std::vector<RunFolder>& runs,
                          const std::string& baseline, const std::vector<std::string>& order) {
  out << "variant,seed,level,blob,reach_episode,reach_real_steps,last_real_steps,last_mean_return,"
      << "baseline_reach_real_steps,ratio_to_baseline,ratio_is_upper_bound\n";
  const auto groups = group(runs, variant_order(runs, order));
  const auto base = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == baseline; });
  for (int level : plant.test_levels)
    for (const auto& [variant, seeds] : groups)
      for (const auto& [seed, run] : seeds)
        for (TestedBlob b : {TestedBlob::best, TestedBlob::learner}) {
          const TestReach t = first_test_reach(run->checkpoints, b, level);
          out << variant << ',' << seed << ',' << level << ',' << blob_name(b) << ','
              << (t.episode ? std::to_string(*t.episode) : "") << ','
              << (t.real_steps ? std::to_string(*t.real_steps) : "") << ','
              << run->checkpoints.back().real_steps_total << ','
              << fmt("%.6g", mean_return(run->checkpoints.back(), b)) << ',';
          const RunFolder* other = nullptr;
          if (base != groups.end() && base->second.count(seed)) other = base->second.at(seed);
          if (other && variant != baseline) {
            const TestReach tb = first_test_reach(other->checkpoints, b, level);
            const Ratio r = ratio(*run, *other, b, level);
            out << (tb.real_steps ? std::to_string(*tb.real_steps) : "") << ','
                << (std::isnan(r.value) ? "" : fmt("%.6g", r.value)) << ',' << (r.upper_bound ? 1 : 0) << '\n';
          } else {
            out << ",,\n";
          }
        }
}

namespace {

std::string seed_data(const RunFolder& r) {
  std::ostringstream out;
  out << "# real_steps best_mean_return learner_mean_return\n";
  for (const CheckpointRow& c : r.checkpoints)
    out << c.real_steps_total << ' ' << fmt("%.10g", c.best_mean_return) << ' '
        << fmt("%.10g", c.learner_mean_return) << '\n';
  return out.str();
}

// Mean over the seeds that have the checkpoint, by checkpoint position.
std::string mean_data(const BySeed& seeds) {
  std::ostringstream out;
  out << "# real_steps(mean) best_mean_return learner_mean_return n\n";
  for (std::size_t k = 0;; ++k) {
    double steps = 0, best = 0, learner = 0;
    int n = 0;
    for (const auto& [seed, run] : seeds) {
      if (k >= run->checkpoints.size()) continue;
      const CheckpointRow& c = run->checkpoints[k];
      steps += static_cast<double>(c.real_steps_total);
      best += c.best_mean_return;
      learner += c.learner_mean_return;
      ++n;
    }
    if (n == 0) break;
    out << fmt("%.10g", steps / n) << ' ' << fmt("%.10g", best / n) << ' ' << fmt("%.10g", learner / n) << ' ' << n
        << '\n';
  }
  return out.str();
}

std::string seed_file(const std::string& variant, int seed) {
  return "curve_test_" + report_file_safe(variant) + "_" + std::to_string(seed) + ".dat";
}
std::string mean_file(const std::string& variant) { return "curve_test_" + report_file_safe(variant) + ".dat"; }

}  // namespace

void stage_checkpoint_plot(StagedFiles& files, const std::string& title, const ReportPlant& plant,
                           const std::vector<RunFolder>& runs, const std::vector<std::string>& order) {
  for (const auto& [variant, seeds] : group(runs, variant_order(runs, order))) {
    files.write(mean_file(variant), mean_data(seeds));
    for (const auto& [seed, run] : seeds) files.write(seed_file(variant, seed), seed_data(*run));
  }
  files.write("test_returns.gp", checkpoint_plot_script(title, plant, runs, kTestReturnsPng, order));
}

std::string checkpoint_plot_script(const std::string& title, const ReportPlant& plant,
                                   const std::vector<RunFolder>& runs, const std::string& png_name,
                                   const std::vector<std::string>& order) {
  const auto groups = group(runs, variant_order(runs, order));
  std::ostringstream gp;
  gp << "# Re-render in this folder with: gnuplot test_returns.gp\n"
     << "set terminal pngcairo size 1300,560 noenhanced font 'DejaVu Sans,10'\n"
     << "set output " << gnuplot::quoted(png_name) << "\nset grid\nset key right bottom\n"
     << "set xlabel 'real environment steps'\nset ylabel 'mean return, noise-free test episodes'\n"
     << "set multiplot layout 1,2 title " << gnuplot::quoted(title) << "\n";
  int arrow = 0;
  for (int level : plant.test_levels)
    gp << "set arrow " << ++arrow << " from graph 0, first " << level << " to graph 1, first " << level
       << " nohead dt 2 lc rgb '#888888'\n";
  for (int column : {2, 3}) {
    gp << "set title " << gnuplot::quoted(column == 2 ? "best.imb at each checkpoint (thin: seeds, thick: mean)"
                                                      : "learner at each checkpoint (thin: seeds, thick: mean)")
       << "\nplot ";
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const auto& [variant, seeds] = groups[i];
      const std::string colour = report_variant_colour(variant, i);
      gp << (i ? ", \\\n     " : "");
      for (const auto& [seed, run] : seeds)
        gp << gnuplot::quoted(seed_file(variant, seed)) << " using 1:" << column << " with lines lw 0.5 lc rgb '"
           << colour << "' notitle, ";
      gp << gnuplot::quoted(mean_file(variant)) << " using 1:" << column << " with lines lw 2.5 lc rgb '" << colour
         << "' title " << gnuplot::quoted(variant + " (" + std::to_string(seeds.size()) + " seeds)");
    }
    gp << '\n';
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace imb
