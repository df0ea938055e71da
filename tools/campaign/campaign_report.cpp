// campaign.md / campaign.csv / sweep.csv / the blackout plot from a
// CampaignResult, staged and renamed together (tools/common/atomic_file.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "tools/campaign/campaign.hpp"
#include "tools/campaign/campaign_plot.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/gnuplot.hpp"
#include "tools/common/provenance.hpp"
#include "tools/common/text_format.hpp"

namespace imb::campaign {
namespace {

using text::fmt;
using text::pct;

const CellStats* find(const CampaignResult& r, const std::string& scenario, const std::string& strategy) {
  for (const auto& c : r.cells)
    if (c.scenario == scenario && c.strategy == strategy) return &c;
  return nullptr;
}

// The worst-case columns of the plant: ",worst_<csv>" each.
std::string worst_header(const CampaignResult& r) {
  std::string h;
  for (const auto& v : r.plant.reported) h += ",worst_" + v.csv;
  return h;
}
std::string worst_cells(const CampaignResult& r, const CellStats& c, bool markdown) {
  std::string out;
  for (std::size_t i = 0; i < r.plant.reported.size(); ++i) {
    const double v = i < c.worst.size() ? c.worst[i] : 0.0;
    if (markdown) out += " | " + fmt(("%." + std::to_string(r.plant.reported[i].md_decimals) + "f").c_str(), v);
    else out += "," + fmt("%.4f", v);
  }
  return out;
}
double first_worst(const CellStats& c) { return c.worst.empty() ? 0.0 : c.worst[0]; }
std::string first_label(const CampaignResult& r) { return r.plant.reported.empty() ? "" : r.plant.reported[0].label; }
// "|θ|" as a markdown table cell: "\|θ\|".
std::string md_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string worst_md_header(const CampaignResult& r) {
  std::string h;
  for (const auto& v : r.plant.reported) h += " | worst " + md_escaped(v.label);
  return h;
}
std::string worst_md_cells(const CampaignResult& r, const CellStats& c) { return worst_cells(r, c, true); }

std::string campaign_csv(const CampaignResult& r) {
  std::ostringstream f;
  f << "scenario,strategy,episodes,survived,survival,mean_steps_to_failure" << worst_header(r)
    << ",faults_injected,faults_detected,false_alarms,fallback_activations,safe_stops,commands_sanitised,"
       "nonfinite_commands\n";
  for (const auto& c : r.cells) {
    f << c.scenario << ',' << c.strategy << ',' << c.episodes << ',' << c.survived << ','
      << fmt("%.4f", c.survival()) << ',' << (c.any_failed() ? fmt("%.1f", c.mean_steps_to_failure()) : "")
      << worst_cells(r, c, false) << ',' << c.injected << ','
      << c.detected << ',' << c.false_alarms << ',' << c.fallback_activations << ',' << c.safe_stops << ','
      << c.sanitised << ',' << c.nonfinite_commands << '\n';
  }
  return f.str();
}

namespace {

std::string sweep_csv(const CampaignResult& r) {
  std::ostringstream f;
  f << "blackout_steps,variant,episodes,survived,survival,mean_steps_to_failure" << worst_header(r)
    << ",fallback_activations,safe_stops\n";
  for (const auto& p : r.sweep) {
    const CellStats& c = p.stats;
    f << p.length << ',' << p.variant << ',' << c.episodes << ',' << c.survived << ','
      << fmt("%.4f", c.survival()) << ',' << (c.any_failed() ? fmt("%.1f", c.mean_steps_to_failure()) : "")
      << worst_cells(r, c, false) << ',' << c.fallback_activations
      << ',' << c.safe_stops << '\n';
  }
  return f.str();
}

// Ours against the two simple baselines, per fault scenario.
std::string comparison(const CampaignResult& r, const std::string& scenario) {
  const CellStats* ours = find(r, scenario, "ve-bridging");
  const CellStats* hold = find(r, scenario, "hold-last");
  const CellStats* zero = find(r, scenario, "zero-action");
  if (!ours || !hold || !zero) return "n/a";
  const double o = ours->survival(), h = hold->survival(), z = zero->survival();
  if (o > h && o > z) return "better";
  if (o >= h && o >= z) {
    if (o == 1.0) {
      const bool smaller = first_worst(*ours) < std::min(first_worst(*hold), first_worst(*zero));
      return smaller ? "tie at 100 %, smaller worst " + first_label(r) : "tie at 100 %";
    }
    return "tie";
  }
  return "**worse**";
}

std::int64_t nonfinite_total(const CampaignResult& r) {
  std::int64_t n = 0;
  for (const auto& c : r.cells) n += c.nonfinite_commands;
  for (const auto& p : r.sweep) n += p.stats.nonfinite_commands;
  return n;
}

void md_header(std::ostream& md, const CampaignOptions& opt, const CampaignResult& r) {
  md << "# Fault campaign\n\n";
  md << "Command:\n\n```\n" << opt.command_line << "\n```\n\n";
  md << "- commit: `" << build_commit() << "`\n";
  md << "- CPU: " << cpu_model() << "\n";
  md << "- blob: `" << opt.blob_path << "` (" << r.blob.number_type << ", bridge horizon "
     << r.blob.bridge_horizon_steps << " steps, period " << r.blob.control_period_us << " µs)";
  if (!r.blob.provenance.empty()) md << ", provenance: `" << r.blob.provenance << "`";
  md << "\n";
  if (!opt.runtime_path.empty()) md << "- runtime overrides: `" << opt.runtime_path << "`\n";
  md << "- " << opt.episodes << " episodes × " << opt.steps << " steps per (scenario, strategy); seeds "
     << opt.seed << "·1000003 + episode, identical for every strategy\n";
  md << "- plant: `" << r.plant.plant_id << "`; survival = the episode reaches " << opt.steps << " steps with "
     << r.plant.survival << "\n\n";
}

void md_goals(std::ostream& md, const CampaignResult& r) {
  const std::int64_t nonfinite = nonfinite_total(r);
  md << "## Goals, measured\n\n";
  auto survival_of = [&](const std::string& s) {
    const CellStats* c = find(r, s, "ve-bridging");
    return c ? pct(c->survival()) + (c->survival() >= 0.99 ? " (met)" : " (**not met**)") : std::string("not run");
  };
  md << "- ≥ 99 % survival with 20 % independent sensor loss: " << survival_of("sensor_loss_20") << "\n";
  md << "- ≥ 99 % survival with 25-step blackouts every 4 s: " << survival_of("blackout_025") << "\n";
  md << "- longest single blackout the VE bridges (bridge-only, ≥ 95 % survival, every shorter swept length too): "
     << (r.longest_bridged > 0
             ? std::to_string(r.longest_bridged) + " steps (" +
                   fmt("%.2f", r.longest_bridged * r.plant.period_seconds) + " s)"
             : std::string("none of the swept lengths"))
     << "\n";
  md << "- NaN/Inf commands reaching the actuator, all runs and strategies: " << nonfinite
     << (nonfinite == 0 ? " (asserted)" : " (**ASSERTION FAILED**)") << "\n";
  md << "- ours vs hold-last and zero-action, per fault scenario (survival; ties broken by worst " << first_label(r)
     << "):\n\n";
  md << "| scenario | ve-bridging | hold-last | zero-action | no-detection | verdict |\n|---|---|---|---|---|---|\n";
  for (const auto& sc : r.scenarios) {
    if (sc.name == "nominal") continue;
    md << "| " << sc.name;
    for (const char* s : {"ve-bridging", "hold-last", "zero-action", "no-detection"}) {
      const CellStats* c = find(r, sc.name, s);
      md << " | " << (c ? pct(c->survival()) : "—");
    }
    md << " | " << comparison(r, sc.name) << " |\n";
  }
}

void md_all_results(std::ostream& md, const CampaignResult& r) {
  md << "\n## All results\n\n";
  md << "Faults are counted per step (a step whose sample path carried any injected fault counts once; each lost "
        "actuator command counts once); *detected* = the runtime flagged that step (sample missing or rejected, "
        "frame CRC failure, duplicate/reordered frame, unacknowledged command). *False alarms* = clean steps "
        "flagged. Bias and noise are counted as injected on every affected step, though only large deviations are "
        "detectable.\n\n";
  md << "| scenario | strategy | survival | mean steps to failure" << worst_md_header(r)
     << " | faults injected | detected | false alarms | fallback activations | safe stops |\n";
  md << "|---|---|---|---|";
  for (std::size_t i = 0; i < r.plant.reported.size(); ++i) md << "---|";
  md << "---|---|---|---|---|\n";
  for (const auto& c : r.cells) {
    md << "| " << c.scenario << " | " << c.strategy << " | " << pct(c.survival()) << " | "
       << (c.any_failed() ? fmt("%.0f", c.mean_steps_to_failure()) : "—") << worst_md_cells(r, c) << " | "
       << c.injected << " | " << c.detected << " | " << c.false_alarms
       << " | " << c.fallback_activations << " | " << c.safe_stops << " |\n";
  }
}

void md_sweep_and_plot(std::ostream& md, const CampaignResult& r) {
  md << "\n## Blackout sweep (one blackout per episode, at step " << kSweepBlackoutFirst << ")\n\n";
  md << "*bridge-only*: the VE dead-reckons through the whole blackout (horizon set beyond it). *ve-bridging*: the "
        "runtime as configured (horizon "
     << r.configured_bridge_steps
     << " steps, then the LQR fallback, then safe stop). *hold-last*: baseline.\n\n";
  md << "| blackout steps | bridge-only | ve-bridging | ve-bridging fallback activations | hold-last |\n|---|---|---|---|---|\n";
  std::map<int, std::map<std::string, const CellStats*>> by_len;
  for (const auto& p : r.sweep) by_len[p.length][p.variant] = &p.stats;
  for (const auto& [len, m] : by_len) {
    auto get = [&](const char* v) { return m.count(v) ? pct(m.at(v)->survival()) : std::string("—"); };
    md << "| " << len << " | " << get("bridge-only") << " | " << get("ve-bridging") << " | "
       << (m.count("ve-bridging") ? std::to_string(m.at("ve-bridging")->fallback_activations) : "—") << " | "
       << get("hold-last") << " |\n";
  }
  md << "\n## One bridged blackout\n\n";
  std::string plotted;
  for (const auto& c : r.plant.plotted) plotted += (plotted.empty() ? "" : " and ") + r.plant.channels.at(c.index);
  md << "Scenario `" << r.plot_scenario << "`, strategy ve-bridging: true " << plotted
     << " against the runtime's estimate (the VE's dead reckoning while the sensor is dark; shaded).\n\n"
        "![blackout](blackout.png)\n\n";
  md << "Data: `blackout.dat`, script: `blackout.gp`; per-cell numbers: `campaign.csv`, sweep: `sweep.csv`.\n";
}

std::string campaign_markdown(const CampaignOptions& opt, const CampaignResult& r) {
  std::ostringstream md;
  md_header(md, opt, r);
  md_goals(md, r);
  md_all_results(md, r);
  md_sweep_and_plot(md, r);
  return md.str();
}

}  // namespace

void check_outputs_possible(const CampaignOptions& opt) {
  check_folder_writable(opt.out_dir);
  if (!gnuplot::available())
    throw std::runtime_error("cannot run gnuplot (needed for blackout.png): install it or put it on PATH");
}

void write_campaign_outputs(const CampaignOptions& opt, const CampaignResult& r) {
  const std::filesystem::path dir(opt.out_dir);
  check_folder_writable(dir);
  StagedFiles out(dir);
  out.write("campaign.csv", campaign_csv(r));
  out.write("sweep.csv", sweep_csv(r));
  stage_blackout_plot(out, dir, r);
  out.write("campaign.md", campaign_markdown(opt, r));
  out.commit();
}

}  // namespace imb::campaign
