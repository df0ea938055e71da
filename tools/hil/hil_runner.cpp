// The host-in-the-loop campaign: one QEMU for the whole run (each episode a
// new session: the device starts a fresh run, docs/link-protocol.md), the
// episodes of a scenario on the campaign's seeds, and the same episodes
// in-process for the comparison.
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "core/blob/blob_reader.hpp"
#include "core/control/strategy.hpp"
#include "core/nn/fixed16.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/hil/hil.hpp"

namespace imb::hil_cli {
namespace {

constexpr const char* kStrategyLabel = "ve-bridging";

fault::EpisodeResult as_episode(const hil::HilResult& h) {
  fault::EpisodeResult e;
  e.steps = h.steps;
  e.survived = h.survived;
  e.worst_theta = h.worst_theta;
  e.worst_x = h.worst_x;
  e.faults_injected = h.downlink_faulted + h.uplink_faulted + h.commands_lost_at_actuator;
  e.nonfinite_commands = h.nonfinite_commands;
  e.health.fallback_activations = h.device.fallback_activations;
  e.health.safe_stop_activations = h.device.safe_stop_activations;
  e.health.commands_sanitised = h.device.commands_sanitised;
  return e;
}

// The in-process side: the networks the firmware runs (the Fixed16 twin on
// the M3), configured as fw_link_loop configures them.
struct InProcess {
  virtual ~InProcess() = default;
  virtual fault::EpisodeResult run(const fault::Scenario& sc, const fault::EpisodeOptions& eo) const = 0;
};

template <class S>
struct InProcessOf final : InProcess {
  imbrt::CartpoleNetworks<S> nets;
  imbrt::cartpole::ControlConfig cfg{};
  fault::EpisodeResult run(const fault::Scenario& sc, const fault::EpisodeOptions& eo) const override {
    return fault::run_episode(nets, cfg, sc, eo);
  }
};

template <class S>
std::unique_ptr<InProcess> load_in_process(const std::filesystem::path& blob) {
  auto p = std::make_unique<InProcessOf<S>>();
  const std::vector<std::uint8_t> bytes = read_file(blob.string());
  const imbrt::Status st = imbrt::load_cartpole_networks<S>(std::as_bytes(std::span(bytes)), p->nets);
  if (st != imbrt::Status::ok)
    throw std::runtime_error("cannot load actor + VE + fallback from " + blob.string() + ": " + imbrt::to_string(st));
  p->cfg = imbrt::apply_strategy(imbrt::configure_from_blob(imbrt::cartpole::ControlConfig{}, p->nets.metadata),
                                 imbrt::Strategy::ve_bridging);
  return p;
}

void require_float_blob(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_file(path);
  imbrt::BlobView view;
  const imbrt::Status st = imbrt::parse_blob(std::as_bytes(std::span(bytes)), view);
  if (st != imbrt::Status::ok) throw std::runtime_error(path + ": invalid blob: " + imbrt::to_string(st));
  if (view.number_type != imbrt::NumberType::float32)
    throw std::runtime_error(path + ": a float32 blob is needed (the M3 firmware build quantises it itself)");
}

// The uplink carries the scenario's link faults too, but for the delay, which is the sensor path's.
fault::LinkFaults uplink_faults(const fault::Scenario& sc) {
  fault::LinkFaults up = sc.link;
  up.delay_periods = 0;  // a late command misses its period: the delay fault is the sensor path's latency
  return up;
}

}  // namespace

void validate_options(const HilRunOptions& opt) {
  board_for(opt.target);
  if (opt.episodes < 1 || opt.episodes > kMaxEpisodes)
    throw cli::UsageError("--episodes " + std::to_string(opt.episodes) + " is outside [1, " +
                          std::to_string(kMaxEpisodes) + "]");
  if (opt.steps < 1 || opt.steps > kMaxSteps)
    throw cli::UsageError("--steps " + std::to_string(opt.steps) + " is outside [1, " + std::to_string(kMaxSteps) +
                          "]");
  // A missing or refused file is a failure (1), not a usage error (docs/cli.md); found before QEMU starts.
  if (!std::filesystem::is_regular_file(opt.blob_path)) throw std::runtime_error(opt.blob_path + ": no such file (--blob)");
}

HilRunResult run_hil(const HilRunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  HilRunResult r;
  r.board = board_for(opt.target);
  r.table.scenarios = campaign::load_scenarios(opt.scenario_files);
  require_float_blob(opt.blob_path);
  r.firmware = prepare_firmware(opt, r.board);

  const std::unique_ptr<InProcess> in_process = r.board.number_type == "fixed16"
                                                    ? load_in_process<imbrt::Fixed16>(r.firmware.blob_on_target)
                                                    : load_in_process<float>(r.firmware.blob_on_target);
  {
    const std::vector<std::uint8_t> bytes = read_file(r.firmware.blob_on_target.string());
    imbrt::BlobView view;
    imbrt::parse_blob(std::as_bytes(std::span(bytes)), view);
    r.table.blob.number_type = r.board.number_type;
    r.table.blob.bridge_horizon_steps = view.metadata.bridge_horizon_steps;
    r.table.blob.control_period_us = view.metadata.control_period_us;
  }

  hil::QemuOptions q;
  q.machine = r.board.machine;
  q.cpu = hil::cpu_for_machine(q.machine);
  q.firmware = r.firmware.elf;
  std::fprintf(stderr, "imb hil: starting QEMU %s with %s\n", q.machine.c_str(), q.firmware.string().c_str());
  hil::QemuLink link(q);
  r.qemu_argv = link.argv();

  std::uint32_t nonce = 0x1D500000u;
  bool first = true;
  const std::size_t total = r.table.scenarios.size();
  for (std::size_t si = 0; si < total; ++si) {
    const fault::Scenario& sc = r.table.scenarios[si];
    campaign::CellStats cell;
    cell.scenario = sc.name;
    cell.strategy = kStrategyLabel;
    Comparison cmp;
    cmp.scenario = sc.name;
    for (int e = 0; e < opt.episodes; ++e) {
      hil::HilOptions o;
      o.steps = opt.steps;
      o.seed = campaign::episode_seed(opt.seed, e);
      o.session_nonce = ++nonce;
      o.scenario = sc;
      o.uplink = uplink_faults(sc);
      o.announce_timeout_ms = first ? -1 : 0;
      std::vector<fault::TracePoint> trace;
      const bool traced = r.table.plot_trace.empty() && sc.sensor.blackout.length > 0;
      if (traced) o.trace = &trace;
      const hil::HilResult h = hil::run_hil_episode(link, o);
      first = false;
      if (!h.error.empty())
        throw std::runtime_error("scenario " + sc.name + ", episode " + std::to_string(e) + ": " + h.error +
                                 " (QEMU status " + std::to_string(link.exit_status()) + ")");
      cell.add(as_episode(h));
      if (traced && h.survived) {
        r.table.plot_trace = std::move(trace);
        r.table.plot_scenario = sc.name;
        r.table.plot_blackout_first = static_cast<int>(sc.sensor.blackout.first);
        r.table.plot_blackout_length = static_cast<int>(sc.sensor.blackout.length);
      }
      for (std::uint32_t d : h.device.frames_dropped) r.device_frames_dropped += d;
      r.host_frames_dropped += h.host.dropped_total();
      cmp.uplink_faulted += h.uplink_faulted;

      fault::EpisodeOptions eo;
      eo.seed = o.seed;
      eo.steps = opt.steps;
      const fault::EpisodeResult ip = in_process->run(sc, eo);
      ++cmp.episodes;
      cmp.hil_survived += h.survived ? 1 : 0;
      cmp.inprocess_survived += ip.survived ? 1 : 0;
      cmp.outcomes_differ += h.survived != ip.survived ? 1 : 0;
      std::fprintf(stderr, "imb hil: [%zu/%zu] %-18s episode %d/%d: %s at step %d (in-process: %s)\n", si + 1, total,
                   sc.name.c_str(), e + 1, opt.episodes, h.survived ? "survived" : "FELL", h.steps,
                   ip.survived ? "survived" : "fell");
    }
    std::fprintf(stderr, "imb hil: [%zu/%zu] %-18s survival %5.1f %% (in-process %5.1f %%)\n", si + 1, total,
                 sc.name.c_str(), 100.0 * cell.survival(), 100.0 * cmp.inprocess_survived / cmp.episodes);
    r.table.cells.push_back(std::move(cell));
    r.comparisons.push_back(cmp);
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace imb::hil_cli
