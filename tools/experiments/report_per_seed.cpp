#include "tools/experiments/report_per_seed.hpp"

#include "tools/common/text_format.hpp"

namespace imb {

void write_per_seed_csv(std::ostream& out, const std::vector<RunFolder>& runs, const ReportPlant& plant,
                        int mid_first, int late_first, int last) {
  using text::fmt;
  out << "variant,seed,real_episodes,final_avg40";
  for (int level : plant.levels) out << ",reach" << level << "_episode,reach" << level << "_real_steps";
  const std::string end = "_" + std::to_string(last);
  out << ",avg40_" << mid_first << end << ",avg40_" << late_first << end << ",updates,real_steps_total,eval_episodes,eval_"
      << plant.survived << ",eval_worst_abs_theta,eval_rms_theta,eval_worst_abs_x,deployed,cpu_s"
      << (plant.measures_return ? ",eval_mean_return" : "") << '\n';
  for (const RunFolder& r : runs) {
    const RunSummary& s = r.summary;
    out << s.variant << ',' << s.seed << ',' << s.episodes << ',' << fmt("%.6g", final_avg40(r.episodes));
    for (int level : plant.levels) {
      const ReachPoint p = first_reach(r.episodes, level);
      out << ',' << (p.episode ? std::to_string(*p.episode) : "") << ','
          << (p.real_steps ? std::to_string(*p.real_steps) : "");
    }
    out << ',' << fmt("%.6g", window_mean(r.episodes, mid_first, last)) << ','
        << fmt("%.6g", window_mean(r.episodes, late_first, last)) << ',' << s.updates << ',' << s.real_steps_total;
    if (s.eval_best)
      out << ',' << s.eval_best->episodes << ',' << s.eval_best->balanced << ','
          << fmt("%.6g", s.eval_best->worst_abs_theta) << ',' << fmt("%.6g", s.eval_best->rms_theta) << ','
          << fmt("%.6g", s.eval_best->worst_abs_x);
    else
      out << ",,,,,";
    out << ',' << (s.deployed ? 1 : 0) << ',' << (s.cpu_s ? fmt("%.1f", *s.cpu_s) : "");
    if (plant.measures_return) out << ',' << (s.eval_best ? fmt("%.6g", s.eval_best->mean_return) : "");
    out << '\n';
  }
}

}  // namespace imb
