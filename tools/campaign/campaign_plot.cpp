#include "tools/campaign/campaign_plot.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "targets/fault_host/fault_flags.hpp"
#include "tools/common/gnuplot.hpp"

namespace imb::campaign {
namespace {

constexpr double kPeriodSeconds = 0.02;

// The two traced blackouts and what follows them; the whole trace when that
// window holds no step (a short episode), so the plot is never empty.
std::string blackout_data(const CampaignResult& r) {
  const int first = r.plot_blackout_first, length = r.plot_blackout_length;
  const int from = std::max(0, first - 30), to = first + 200 + length + 60;
  const bool window_has_data = std::any_of(r.plot_trace.begin(), r.plot_trace.end(),
                                           [&](const fault::TracePoint& p) { return p.step >= from && p.step <= to; });
  std::ostringstream d;
  d << "# step time_s theta_true theta_estimate x_true x_estimate sensor_dark mode\n";
  for (const auto& p : r.plot_trace) {
    if (window_has_data && (p.step < from || p.step > to)) continue;
    const bool dark = (p.faults & (fault::kBlackout | fault::kDropout | fault::kBurst)) != 0;
    char line[200];
    std::snprintf(line, sizeof line, "%d %.2f %.6f %.6f %.6f %.6f %d %d\n", p.step, p.step * kPeriodSeconds,
                  p.theta, p.estimate_theta, p.x, p.estimate_x, dark ? 1 : 0, static_cast<int>(p.mode));
    d << line;
  }
  return d.str();
}

std::string blackout_script(const CampaignResult& r, const std::string& data, const std::string& png) {
  const int first = r.plot_blackout_first, length = r.plot_blackout_length;
  const std::string title =
      "Bridged blackouts (" + r.plot_scenario + "): truth vs the runtime estimate (VE dead reckoning while dark)";
  std::ostringstream g;
  g << "# gnuplot blackout.gp  (run in this directory)\n"
       "set terminal pngcairo size 1100,750 font 'Sans,10'\n"
       "set output " << gnuplot::quoted(png) << "\n"
       "set termoption noenhanced\n"
       "set multiplot layout 2,1 title " << gnuplot::quoted(title) << "\n"
       "set grid\n"
       "set key top right\n";
  for (int k = 0; k < 2; ++k) {
    const double a = (first + 200 * k) * kPeriodSeconds, b = (first + 200 * k + length) * kPeriodSeconds;
    g << "set object " << k + 1 << " rect from " << a << ", graph 0 to " << b
      << ", graph 1 fc rgb '#f4c2c2' fs solid 0.5 noborder behind\n";
  }
  const std::string d = gnuplot::quoted(data);
  g << "set ylabel 'theta (rad)'\n"
       "plot " << d << " using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'true theta', \\\n"
       "     '' using 2:4 with lines lw 1 dt 2 lc rgb '#d62728' title 'estimate', \\\n"
       "     '' using 2:($7 == 1 ? $4 : 1/0) with lines lw 3 lc rgb '#d62728' title 'VE dead reckoning (sensor dark)'\n"
       "set xlabel 'time (s)'\n"
       "set ylabel 'x (m)'\n"
       "plot " << d << " using 2:5 with lines lw 2 lc rgb '#2ca02c' title 'true x', \\\n"
       "     '' using 2:6 with lines lw 1 dt 2 lc rgb '#9467bd' title 'estimate', \\\n"
       "     '' using 2:($7 == 1 ? $6 : 1/0) with lines lw 3 lc rgb '#9467bd' title 'VE dead reckoning (sensor dark)'\n"
       "unset multiplot\n";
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
