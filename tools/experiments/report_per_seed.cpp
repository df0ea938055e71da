#include "tools/experiments/report_per_seed.hpp"

#include "tools/common/text_format.hpp"

namespace imb {

void write_per_seed_csv(std::ostream& out, const std::vector<RunFolder>& runs) {
  using text::fmt;
  out << "variant,seed,real_episodes,final_avg40";
  for (int level : kReachLevels) out << ",reach" << level << "_episode,reach" << level << "_real_steps";
  out << ",avg40_101_500,avg40_301_500,updates,real_steps_total,eval_episodes,eval_balanced,"
         "eval_worst_abs_theta,eval_rms_theta,eval_worst_abs_x,deployed,cpu_s\n";
  for (const RunFolder& r : runs) {
    const RunSummary& s = r.summary;
    out << s.variant << ',' << s.seed << ',' << s.episodes << ',' << fmt("%.6g", final_avg40(r.episodes));
    for (int level : kReachLevels) {
      const ReachPoint p = first_reach(r.episodes, level);
      out << ',' << (p.episode ? std::to_string(*p.episode) : "") << ','
          << (p.real_steps ? std::to_string(*p.real_steps) : "");
    }
    out << ',' << fmt("%.6g", window_mean(r.episodes, 101, 500)) << ','
        << fmt("%.6g", window_mean(r.episodes, 301, 500)) << ',' << s.updates << ',' << s.real_steps_total;
    if (s.eval_best)
      out << ',' << s.eval_best->episodes << ',' << s.eval_best->balanced << ','
          << fmt("%.6g", s.eval_best->worst_abs_theta) << ',' << fmt("%.6g", s.eval_best->rms_theta) << ','
          << fmt("%.6g", s.eval_best->worst_abs_x);
    else
      out << ",,,,,";
    out << ',' << (s.deployed ? 1 : 0) << ',' << (s.cpu_s ? fmt("%.1f", *s.cpu_s) : "") << '\n';
  }
}

}  // namespace imb
