#include "tools/campaign/campaign_plot.hpp"

#include <algorithm>
#include <iterator>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "targets/fault_host/fault_flags.hpp"
#include "tools/common/gnuplot.hpp"

namespace imb::campaign {
namespace {

// Line colours of a panel: truth, estimate (and the dark stretch of the estimate).
constexpr const char* kPanelColours[][2] = {{"#1f77b4", "#d62728"}, {"#2ca02c", "#9467bd"}, {"#8c564b", "#e377c2"}};

const std::string& channel_name(const CampaignResult& r, const PlantReport::Plotted& c) {
  return r.plant.channels.at(static_cast<std::size_t>(c.index));
}

// The two traced blackouts and what follows them; the whole trace when that
// window holds no step (a short episode), so the plot is never empty.
std::string blackout_data(const CampaignResult& r) {
  const int first = r.plot_blackout_first, length = r.plot_blackout_length;
  const int from = std::max(0, first - 30), to = first + 200 + length + 60;
  const bool window_has_data = std::any_of(r.plot_trace.begin(), r.plot_trace.end(),
                                           [&](const fault::TracePoint& p) { return p.step >= from && p.step <= to; });
  std::ostringstream d;
  d << "# step time_s";
  for (const auto& c : r.plant.plotted) d << ' ' << channel_name(r, c) << "_true " << channel_name(r, c) << "_estimate";
  d << " sensor_dark mode\n";
  for (const auto& p : r.plot_trace) {
    if (window_has_data && (p.step < from || p.step > to)) continue;
    const bool dark = (p.faults & (fault::kBlackout | fault::kDropout | fault::kBurst)) != 0;
    char line[64];
    std::snprintf(line, sizeof line, "%d %.2f", p.step, p.step * r.plant.period_seconds);
    d << line;
    for (const auto& c : r.plant.plotted) {
      const auto i = static_cast<std::size_t>(c.index);
      std::snprintf(line, sizeof line, " %.6f %.6f", i < p.truth.size() ? p.truth[i] : 0.0,
                    i < p.estimate.size() ? static_cast<double>(p.estimate[i]) : 0.0);
      d << line;
    }
    std::snprintf(line, sizeof line, " %d %d\n", dark ? 1 : 0, static_cast<int>(p.mode));
    d << line;
  }
  return d.str();
}

std::string blackout_script(const CampaignResult& r, const std::string& data, const std::string& png) {
  const int first = r.plot_blackout_first, length = r.plot_blackout_length;
  const std::string title =
      "Bridged blackouts (" + r.plot_scenario + "): truth vs the runtime estimate (VE dead reckoning while dark)";
  const std::size_t panels = r.plant.plotted.size();
  const double period = r.plant.period_seconds;
  std::ostringstream g;
  g << "# gnuplot blackout.gp  (run in this directory)\n"
       "set terminal pngcairo size 1100,750 font 'Sans,10'\n"
       "set output " << gnuplot::quoted(png) << "\n"
       "set termoption noenhanced\n"
       "set multiplot layout " << panels << ",1 title " << gnuplot::quoted(title) << "\n"
       "set grid\n"
       "set key top right\n";
  for (int k = 0; k < 2; ++k) {
    const double a = (first + 200 * k) * period, b = (first + 200 * k + length) * period;
    g << "set object " << k + 1 << " rect from " << a << ", graph 0 to " << b
      << ", graph 1 fc rgb '#f4c2c2' fs solid 0.5 noborder behind\n";
  }
  const std::string d = gnuplot::quoted(data);
  const std::size_t dark_column = 3 + 2 * panels;
  for (std::size_t i = 0; i < panels; ++i) {
    const PlantReport::Plotted& c = r.plant.plotted[i];
    const std::string& name = channel_name(r, c);  // a profile's identifier: nothing gnuplot could misread
    const char* const* colour = kPanelColours[i % std::size(kPanelColours)];
    const std::size_t truth = 3 + 2 * i, estimate = truth + 1;
    if (i + 1 == panels) g << "set xlabel 'time (s)'\n";
    g << "set ylabel '" << name << (c.unit.empty() ? "" : " (" + c.unit + ")") << "'\n"
      << "plot " << d << " using 2:" << truth << " with lines lw 2 lc rgb '" << colour[0] << "' title 'true " << name
      << "', \\\n"
      << "     '' using 2:" << estimate << " with lines lw 1 dt 2 lc rgb '" << colour[1] << "' title 'estimate', \\\n"
      << "     '' using 2:($" << dark_column << " == 1 ? $" << estimate << " : 1/0) with lines lw 3 lc rgb '"
      << colour[1] << "' title 'VE dead reckoning (sensor dark)'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace

void stage_blackout_plot(StagedFiles& out, const std::filesystem::path& dir, const CampaignResult& r) {
  out.write("blackout.dat", blackout_data(r));
  out.write("blackout.gp", blackout_script(r, "blackout.dat", "blackout.png"));
  // Rendered from the staged data into the staged PNG by a throw-away script.
  gnuplot::render_into(out, dir,
                       blackout_script(r, StagedFiles::temporary_name("blackout.dat").string(),
                                       StagedFiles::temporary_name("blackout.png").string()),
                       {"blackout.png"}, " rendering the blackout plot in " + dir.string());
}

}  // namespace imb::campaign
