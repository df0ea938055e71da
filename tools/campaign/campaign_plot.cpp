#include "tools/campaign/campaign_plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "targets/fault_host/fault_flags.hpp"

namespace imb::campaign {

void write_blackout_plot(const std::filesystem::path& dir, const CampaignResult& r) {
  const int first = r.plot_blackout_first, length = r.plot_blackout_length;
  // Two blackouts and what follows them.
  const int from = std::max(0, first - 30), to = first + 200 + length + 60;
  {
    std::ofstream d(dir / "blackout.dat");
    if (!d) throw std::runtime_error("cannot write " + (dir / "blackout.dat").string());
    d << "# step time_s theta_true theta_estimate x_true x_estimate sensor_dark mode\n";
    for (const auto& p : r.plot_trace) {
      if (p.step < from || p.step > to) continue;
      const bool dark = (p.faults & (fault::kBlackout | fault::kDropout | fault::kBurst)) != 0;
      char line[200];
      std::snprintf(line, sizeof line, "%d %.2f %.6f %.6f %.6f %.6f %d %d\n", p.step, p.step * 0.02, p.theta,
                    p.estimate_theta, p.x, p.estimate_x, dark ? 1 : 0, static_cast<int>(p.mode));
      d << line;
    }
  }
  {
    std::ofstream g(dir / "blackout.gp");
    if (!g) throw std::runtime_error("cannot write " + (dir / "blackout.gp").string());
    g << "# gnuplot blackout.gp  (run in this directory)\n"
         "set terminal pngcairo size 1100,750 font 'Sans,10'\n"
         "set output 'blackout.png'\n"
         "set termoption noenhanced\n"
         "set multiplot layout 2,1 title 'Bridged blackouts (" << r.plot_scenario
      << "): truth vs the runtime estimate (VE dead reckoning while dark)'\n"
         "set grid\n"
         "set key top right\n";
    for (int k = 0; k < 2; ++k) {
      const double a = (first + 200 * k) * 0.02, b = (first + 200 * k + length) * 0.02;
      g << "set object " << k + 1 << " rect from " << a << ", graph 0 to " << b
        << ", graph 1 fc rgb '#f4c2c2' fs solid 0.5 noborder behind\n";
    }
    g << "set ylabel 'theta (rad)'\n"
         "plot 'blackout.dat' using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'true theta', \\\n"
         "     '' using 2:4 with lines lw 1 dt 2 lc rgb '#d62728' title 'estimate', \\\n"
         "     '' using 2:($7 == 1 ? $4 : 1/0) with lines lw 3 lc rgb '#d62728' title 'VE dead reckoning (sensor dark)'\n"
         "set xlabel 'time (s)'\n"
         "set ylabel 'x (m)'\n"
         "plot 'blackout.dat' using 2:5 with lines lw 2 lc rgb '#2ca02c' title 'true x', \\\n"
         "     '' using 2:6 with lines lw 1 dt 2 lc rgb '#9467bd' title 'estimate', \\\n"
         "     '' using 2:($7 == 1 ? $6 : 1/0) with lines lw 3 lc rgb '#9467bd' title 'VE dead reckoning (sensor dark)'\n"
         "unset multiplot\n";
  }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot blackout.gp";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("gnuplot failed on " + (dir / "blackout.gp").string());
}

}  // namespace imb::campaign
