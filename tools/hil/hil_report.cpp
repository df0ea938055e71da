// hil.md, campaign.csv (the campaign's own writer), comparison.md/.csv and
// the traced blackout (the campaign's plot), staged and renamed together.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tools/campaign/campaign_plot.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/gnuplot.hpp"
#include "tools/common/provenance.hpp"
#include "tools/common/text_format.hpp"
#include "tools/hil/hil.hpp"

namespace imb::hil_cli {
namespace {

using text::fmt;
using text::pct;
std::string hex8(std::uint32_t v) {
  char b[9];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}
std::string interval_text(int k, int n) {
  const Interval i = wilson(k, n);
  return "[" + fmt("%.1f", 100 * i.low) + ", " + fmt("%.1f", 100 * i.high) + "] %";
}

bool overlap(const Comparison& c) {
  const Interval a = wilson(c.hil_survived, c.episodes), b = wilson(c.inprocess_survived, c.episodes);
  return a.low <= b.high && b.low <= a.high;
}

std::string explanation(const Comparison& c, const std::string& number_type) {
  if (c.outcomes_differ == 0) return "same outcome on every seed";
  std::string why = std::to_string(c.outcomes_differ) + " seed(s) differ";
  if (c.uplink_faulted > 0)
    why += "; the uplink faulted " + std::to_string(c.uplink_faulted) +
           " commands, which the in-process target has no counterpart for (its actuator then holds the last command)";
  else
    why += number_type == "float32"
               ? "; no uplink faults: the M4F's float (libm, FPU rounding) differs from the host's in the last bits, "
                 "and a marginal episode can tip either way"
               : "; no uplink faults: unexpected for Fixed16 (the same integer arithmetic both sides) — investigate";
  return why;
}

std::string comparison_csv(const HilRunResult& r) {
  std::ostringstream f;
  f << "scenario,episodes,hil_survived,hil_survival,hil_wilson_low,hil_wilson_high,inprocess_survived,"
       "inprocess_survival,inprocess_wilson_low,inprocess_wilson_high,seeds_differing,uplink_faulted,"
       "within_sampling_error\n";
  for (const auto& c : r.comparisons) {
    const Interval a = wilson(c.hil_survived, c.episodes), b = wilson(c.inprocess_survived, c.episodes);
    f << c.scenario << ',' << c.episodes << ',' << c.hil_survived << ',' << fmt("%.4f", 1.0 * c.hil_survived / c.episodes)
      << ',' << fmt("%.4f", a.low) << ',' << fmt("%.4f", a.high) << ',' << c.inprocess_survived << ','
      << fmt("%.4f", 1.0 * c.inprocess_survived / c.episodes) << ',' << fmt("%.4f", b.low) << ','
      << fmt("%.4f", b.high) << ',' << c.outcomes_differ << ',' << c.uplink_faulted << ','
      << (overlap(c) ? "yes" : "no") << '\n';
  }
  return f.str();
}

void md_provenance(std::ostream& md, const HilRunOptions& opt, const HilRunResult& r) {
  md << "Command:\n\n```\n" << opt.command_line << "\n```\n\n";
  md << "- commit: `" << build_commit() << "`; CPU: " << cpu_model() << "\n";
  md << "- board: " << r.board.machine << " (" << r.board.cpu << ", networks " << r.board.number_type
     << "), firmware `" << r.firmware.elf.string() << "`\n";
  md << "- blob: `" << opt.blob_path << "`, CRC-32 trailer **0x" << hex8(r.firmware.blob_crc) << "**";
  if (r.firmware.blob_on_target != std::filesystem::absolute(opt.blob_path))
    md << "; on the target its Fixed16 twin `" << r.firmware.blob_on_target.string() << "`, CRC-32 trailer 0x"
       << hex8(r.firmware.target_blob_crc);
  if (r.firmware.deployed)
    md << "; deployed over the link to the firmware's flash image" << (opt.flash.empty() ? "" : " `" + opt.flash + "`")
       << " (`imb deploy --flash`), and the target said it runs it before the first episode\n";
  else
    md << "; embedded in the firmware at build time (`imb hil` builds one firmware a blob)\n";
  md << "- QEMU: `";
  for (std::size_t i = 0; i < r.qemu_argv.size(); ++i) md << (i ? " " : "") << r.qemu_argv[i];
  md << "`\n";
  md << "- " << opt.episodes << " episodes × " << opt.steps << " steps per scenario; seeds " << opt.seed
     << "·1000003 + episode (the campaign's); each scenario's link faults on the sensor frames to the target and "
        "on the command frames back\n";
  md << "- frames dropped by the decoders over the whole run: device " << r.device_frames_dropped << ", host "
     << r.host_frames_dropped << "; wall time " << fmt("%.1f", r.wall_seconds) << " s\n\n";
}

std::string hil_markdown(const HilRunOptions& opt, const HilRunResult& r) {
  std::ostringstream md;
  md << "# Host-in-the-loop campaign\n\n";
  md_provenance(md, opt, r);
  md << "## Survival (the firmware's runtime: VE bridging)\n\n";
  md << "| scenario | survival | 95 % Wilson interval | in-process, same seeds | mean steps to failure"
     << campaign::worst_md_header(r.table) << " | link faults (both ways) | fallback activations | safe stops |\n";
  md << "|---|---|---|---|---|";
  for (std::size_t i = 0; i < r.table.plant.reported.size(); ++i) md << "---|";
  md << "---|---|---|\n";
  for (std::size_t i = 0; i < r.table.cells.size(); ++i) {
    const campaign::CellStats& c = r.table.cells[i];
    const Comparison& k = r.comparisons[i];
    md << "| " << c.scenario << " | " << pct(c.survival()) << " | " << interval_text(c.survived, c.episodes) << " | "
       << pct(1.0 * k.inprocess_survived / k.episodes) << " | "
       << (c.any_failed() ? fmt("%.0f", c.mean_steps_to_failure()) : "—") << campaign::worst_md_cells(r.table, c)
       << " | " << c.injected << " | " << c.fallback_activations << " | "
       << c.safe_stops << " |\n";
  }
  md << "\nPer-cell numbers: `campaign.csv` (the columns of `imb campaign`'s; faults_injected = link periods "
        "faulted both ways + commands the actuator lost; the device does not report detections). The "
        "comparison with the in-process campaign: `comparison.md`.\n\n";
  if (!r.table.plot_trace.empty()) {
    md << "## One bridged blackout\n\nScenario `" << r.table.plot_scenario
       << "`: the true state on the host (the runtime's estimate stays on the device).\n\n![blackout](blackout.png)\n";
  }
  return md.str();
}

std::string comparison_markdown(const HilRunOptions& opt, const HilRunResult& r) {
  std::ostringstream md;
  md << "# Host-in-the-loop vs the in-process campaign\n\n";
  md_provenance(md, opt, r);
  md << "The in-process side runs the networks the firmware runs (" << r.board.number_type
     << ") in `targets/fault_host` with the same scenario, seeds and runtime configuration; its link faults act on "
        "the sensor frames only (it has no command link). Sampling error: 95 % Wilson score intervals; "
        "*seeds differing*: paired episodes (same seed) one side survived and the other not.\n\n";
  md << "| scenario | host-in-the-loop | 95 % interval | in-process | 95 % interval | seeds differing | within the "
        "sampling error | why |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.comparisons) {
    md << "| " << c.scenario << " | " << pct(1.0 * c.hil_survived / c.episodes) << " | "
       << interval_text(c.hil_survived, c.episodes) << " | " << pct(1.0 * c.inprocess_survived / c.episodes) << " | "
       << interval_text(c.inprocess_survived, c.episodes) << " | " << c.outcomes_differ << " | "
       << (overlap(c) ? "yes" : "**no**") << " | " << explanation(c, r.board.number_type) << " |\n";
  }
  return md.str();
}

}  // namespace

Interval wilson(int k, int n) {
  if (n <= 0) return {0, 1};
  const double z = 1.96, p = static_cast<double>(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

void check_outputs_possible(const HilRunOptions& opt) {
  check_folder_writable(opt.out_dir);
  if (!gnuplot::available())
    throw std::runtime_error("cannot run gnuplot (needed for blackout.png): install it or put it on PATH");
}

void write_hil_outputs(const HilRunOptions& opt, const HilRunResult& r) {
  const std::filesystem::path dir(opt.out_dir);
  check_folder_writable(dir);
  StagedFiles out(dir);
  out.write("campaign.csv", campaign::campaign_csv(r.table));
  out.write("comparison.csv", comparison_csv(r));
  out.write("comparison.md", comparison_markdown(opt, r));
  if (!r.table.plot_trace.empty()) campaign::stage_blackout_plot(out, dir, r.table);
  out.write("hil.md", hil_markdown(opt, r));
  out.commit();
}

}  // namespace imb::hil_cli
