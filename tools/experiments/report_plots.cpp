// The learning-curve plots of `imb report`: per-variant (and per-seed) curve
// data and learning_curves.gp, staged with the report's other files.
#include "tools/experiments/report_plots.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>

#include "tools/common/gnuplot.hpp"
#include "tools/common/text_format.hpp"
#include "tools/experiments/report_checkpoints.hpp"

namespace imb {
namespace fs = std::filesystem;

namespace {

using text::fmt;

}  // namespace

std::string report_variant_colour(const std::string& v, std::size_t index) {
  static const std::map<std::string, std::string> fixed{{"ddpg", "#d62728"},   {"mb-const", "#ff7f0e"},
                                                        {"mb-var", "#2ca02c"}, {"mb-var-seb", "#9467bd"},
                                                        {"imb", "#1f77b4"},    {"imb-gated", "#17becf"},
                                                        {"ddpg-gated", "#000000"}, {"ddpg-matched", "#e377c2"},
                                                        {"imb-ens", "#8c564b"}, {"imb-gated-early", "#bcbd22"},
                                                        {"gated-mbpo", "#8c6d31"}, {"gated-mbpo-nogate", "#843c39"},
                                                        {"gated-mbpo-norollout", "#637939"},
                                                        {"gated-mbpo-notd3", "#393b79"}};
  static const char* others[] = {"#7f7f7f", "#393b79", "#637939", "#8c6d31", "#843c39"};
  const auto it = fixed.find(v);
  return it != fixed.end() ? it->second : others[index % 5];
}

std::string report_file_safe(const std::string& s) {
  std::string f;
  for (char c : s) f += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return f;
}

namespace {

std::string variant_colour(const std::string& v, std::size_t index) { return report_variant_colour(v, index); }
std::string file_safe(const std::string& s) { return report_file_safe(s); }

std::string curve_data(const std::vector<CurvePoint>& curve) {
  std::ostringstream out;
  out << "# x mean std n\n";
  for (const CurvePoint& p : curve)
    out << fmt("%.10g", p.x) << ' ' << fmt("%.10g", p.mean) << ' ' << fmt("%.10g", p.stddev) << ' ' << p.n << '\n';
  return out.str();
}

std::string seed_file(const VariantStats& v, std::size_t k) {
  return "curve_seed_" + file_safe(v.variant) + "_" + std::to_string(v.seeds[k]) + ".dat";
}

// The PNG file names a script writes: as given in learning_curves.gp, their
// temporaries when imb renders (gnuplot::render_into).
using PngName = std::string (*)(const std::string&);

std::string final_name(const std::string& png) { return png; }
std::string staged_name(const std::string& png) { return StagedFiles::temporary_name(png).string(); }

const std::vector<std::string> kPngs{"learning_curves.png", "real_steps.png", "learning_curves_by_variant.png"};

// x tics: a fifth of the longest run, in whole episodes.
int episode_tics(const std::vector<VariantStats>& stats) {
  int most = 1;
  for (const VariantStats& v : stats) most = std::max(most, v.max_real_episodes);
  return std::max(1, most / 5);
}

// learning_curves_by_variant.png: one panel per variant (its seeds thin, its
// mean thick, ddpg's mean in grey when it ran, the plant's top level dashed),
// so that many variants stay readable. Uses the data files the overview wrote.
void panel_plot(std::ostringstream& gp, const ReportOptions& o, const ReportPlant& plant,
                const std::vector<VariantStats>& stats, PngName png) {
  const std::size_t cols = std::min<std::size_t>(stats.size(), 4);
  const std::size_t rows = (stats.size() + cols - 1) / cols;
  const bool has_ddpg = std::any_of(stats.begin(), stats.end(), [](const VariantStats& v) { return v.variant == "ddpg"; });
  gp << "\nset terminal pngcairo size " << 330 * cols + 60 << "," << 260 * rows + 80
     << " noenhanced font 'DejaVu Sans,9'\nset output " << gnuplot::quoted(png(kPngs[2])) << "\n"
     << "unset label 1\nunset label 2\nunset key\nset xtics " << episode_tics(stats)
     << "\nset xlabel 'real episode'\nset ylabel 'last-40 average'\n";
  std::string dashed;
  if (!plant.levels.empty()) {
    const std::string top = std::to_string(plant.levels.back());
    gp << "set arrow 1 from graph 0, first " << top << " to graph 1, first " << top
       << " nohead dt 2 lc rgb '#888888'\n";
    dashed = ", dashed: " + top;
  }
  gp << "set multiplot layout " << rows << "," << cols << " title " << gnuplot::quoted(o.title) << ".\"\\n\"."
     << gnuplot::quoted((has_ddpg ? "thin: seeds, thick: mean, grey: ddpg's mean" : "thin: seeds, thick: mean") +
                        dashed)
     << "\n";
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const VariantStats& v = stats[i];
    const std::string colour = variant_colour(v.variant, i);
    gp << "set title " << gnuplot::quoted(v.variant + " (" + std::to_string(v.seeds.size()) + " seeds)") << "\nplot ";
    if (has_ddpg) gp << "'curve_episode_ddpg.dat' using 1:2 with lines lw 2 lc rgb '#bbbbbb', ";
    for (std::size_t k = 0; k < v.per_seed.size(); ++k)
      gp << gnuplot::quoted(seed_file(v, k)) << " using 1:2 with lines lw 0.7 lc rgb '" << colour << "', ";
    gp << gnuplot::quoted("curve_episode_" + file_safe(v.variant) + ".dat") << " using 1:2 with lines lw 2.5 lc rgb '"
       << colour << "'\n";
  }
  gp << "unset multiplot\nunset arrow 1\n";
}

std::string curve_file(const char* axis, const VariantStats& v) {
  return "curve_" + std::string(axis) + "_" + file_safe(v.variant) + ".dat";
}

// The script of the three plots; it names no folder (it runs in the report's).
std::string mark_labels(const ReportPlant& plant) {
  std::ostringstream gp;
  int n = 0;
  for (const ReportPlantMark& m : plant.marks)
    gp << "set label " << ++n << ' ' << gnuplot::quoted(m.label) << " at " << fmt("%g", m.episode) << ','
       << fmt("%g", m.level) << (m.filled ? " point pt 7 ps 1.2 offset 1,-1\n" : " point pt 6 ps 1.2 right offset -1,-1\n");
  return gp.str();
}

std::string learning_curves_script(const ReportOptions& o, const ReportPlant& plant,
                                   const std::vector<VariantStats>& stats, PngName png) {
  std::ostringstream gp;
  gp << "# Re-render in this folder with: gnuplot learning_curves.gp\n"
     << "set terminal pngcairo size 1100,650 noenhanced font 'DejaVu Sans,11'\n"
     << (plant.measures_return ? "set key right bottom" : "set key left top") << "\nset grid\n";
  if (plant.plot_range)
    gp << "set yrange [" << fmt("%g", plant.plot_range->first) << ':' << fmt("%g", plant.plot_range->second) << "]\n";
  gp << "set ylabel 'last-40 average of real episodes (" << (plant.measures_return ? "return" : "steps") << ")'\n"
     << "set style fill transparent solid 0.18 noborder\n";
  for (const char* axis : {"episode", "steps"}) {
    const bool by_episode = std::string(axis) == "episode";
    gp << "\nset output " << gnuplot::quoted(png(by_episode ? kPngs[0] : kPngs[1])) << "\n"
       << "set title " << gnuplot::quoted(o.title) << "\n"
       << "set xlabel '" << (by_episode ? "real episode" : "real environment steps") << "'\n";
    if (by_episode)
      gp << mark_labels(plant);
    else
      gp << "unset label 1\nunset label 2\nset format x '%.0s%c'\n";
    gp << "plot ";
    for (std::size_t i = 0; i < stats.size(); ++i) {
      const std::string colour = variant_colour(stats[i].variant, i);
      gp << (i ? ", \\\n     " : "");
      if (by_episode)
        for (std::size_t k = 0; k < stats[i].per_seed.size(); ++k)
          gp << gnuplot::quoted(seed_file(stats[i], k)) << " using 1:2 with lines lw 0.6 lc rgb '" << colour
             << "' notitle, ";
      gp << gnuplot::quoted(curve_file(axis, stats[i])) << " using 1:($2-$3):($2+$3) with filledcurves lc rgb '"
         << colour << "' notitle, '' using 1:2 with lines lw 2 lc rgb '" << colour << "' title "
         << gnuplot::quoted(stats[i].variant + " (" + std::to_string(stats[i].seeds.size()) + " seeds)");
    }
    gp << "\nset format x '%g'\n";
  }
  panel_plot(gp, o, plant, stats, png);
  return gp.str();
}

}  // namespace

void stage_learning_curves(StagedFiles& files, const ReportOptions& o, const ReportPlant& plant,
                           const std::vector<VariantStats>& stats) {
  for (const VariantStats& v : stats) {
    files.write(curve_file("episode", v), curve_data(v.by_episode));
    files.write(curve_file("steps", v), curve_data(v.by_real_steps));
    for (std::size_t k = 0; k < v.per_seed.size(); ++k) files.write(seed_file(v, k), curve_data(v.per_seed[k]));
  }
  files.write("learning_curves.gp", learning_curves_script(o, plant, stats, final_name));
}

void render_learning_curves(const fs::path& dir, const ReportOptions& o, const ReportPlant& plant,
                            const std::vector<VariantStats>& stats, const std::vector<RunFolder>& runs,
                            const std::string& context) {
  StagedFiles pngs(dir);
  gnuplot::render_into(pngs, dir, learning_curves_script(o, plant, stats, staged_name), kPngs, context);
  if (has_checkpoints(plant, runs))
    gnuplot::render_into(pngs, dir, checkpoint_plot_script(o.title, plant, runs, staged_name(kTestReturnsPng),
                                                            variant_names_of(stats)),
                         {kTestReturnsPng}, context);
  pngs.commit();
}

}  // namespace imb
