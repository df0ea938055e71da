// The host-in-the-loop campaign, generic over the plant (PlantSide: the
// plant's HIL and in-process episodes; make_plant_side selects it by the
// blob's plant_id through the plant registry):
// --jobs QEMUs (default one) share the run's episodes, each episode a new session (the device starts a fresh run,
// docs/link-protocol.md); the episodes of a scenario on the campaign's seeds,
// and the same episodes in-process for the comparison. The results are the
// same for any number of QEMUs.
#include <chrono>
#include <cstdio>
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <stdexcept>

#include "core/base/byte_io.hpp"
#include "core/blob/blob_reader.hpp"
#include "core/control/strategy.hpp"
#include "core/nn/fixed16.hpp"
#include "core/plants/plant_runtime.hpp"
#include "targets/hil/deploy_host.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tools/sign/host_image.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/campaign/campaign_run.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/hil/hil.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb::hil_cli {
namespace {

constexpr const char* kStrategyLabel = "ve-bridging";

fault::EpisodeResult as_episode(const hil::HilResult& h) {
  fault::EpisodeResult e;
  e.steps = h.steps;
  e.survived = h.survived;
  e.worst = h.worst;
  e.faults_injected = h.downlink_faulted + h.uplink_faulted + h.commands_lost_at_actuator;
  e.nonfinite_commands = h.nonfinite_commands;
  e.health.fallback_activations = h.device.fallback_activations;
  e.health.safe_stop_activations = h.device.safe_stop_activations;
  e.health.commands_sanitised = h.device.commands_sanitised;
  return e;
}

// The plant's side of the run: its HIL episode, and the in-process one on
// the networks the firmware runs (the Fixed16 twin on the M3), configured as
// fw_link_loop configures them.
struct PlantSide {
  virtual ~PlantSide() = default;
  virtual hil::HilResult run_hil(hil::QemuLink& link, const hil::HilOptions& o) const = 0;
  virtual fault::EpisodeResult run(const fault::Scenario& sc, const fault::EpisodeOptions& eo) const = 0;
  campaign::PlantReport report;
  PlantIdentity identity;
};

template <imbrt::PlantProfile P, class Sim, class S>
struct PlantSideOf final : PlantSide {
  imbrt::PlantNetworks<P, S> nets;
  imbrt::ControlConfigT<P> cfg{};
  hil::HilResult run_hil(hil::QemuLink& link, const hil::HilOptions& o) const override {
    return hil::run_hil_episode<P, Sim>(link, o);
  }
  fault::EpisodeResult run(const fault::Scenario& sc, const fault::EpisodeOptions& eo) const override {
    return fault::run_episode<Sim>(nets, cfg, sc, eo);
  }
};

template <imbrt::PlantProfile P, class Sim, class S>
std::unique_ptr<PlantSide> load_plant_side(const std::filesystem::path& blob) {
  auto p = std::make_unique<PlantSideOf<P, Sim, S>>();
  p->report = campaign::plant_report<P, Sim>();
  p->identity = identity_of<P>();
  const std::vector<std::uint8_t> bytes = sign::read_deployable_blob(blob.string());
  const imbrt::Status st = imbrt::load_plant_networks(std::as_bytes(std::span(bytes)), p->nets);
  if (st != imbrt::Status::ok)
    throw std::runtime_error("cannot load actor + VE + fallback from " + blob.string() + ": " + imbrt::to_string(st));
  p->cfg = imbrt::apply_strategy(imbrt::configure_from_blob(imbrt::ControlConfigT<P>{}, p->nets.metadata),
                                 imbrt::Strategy::ve_bridging);
  return p;
}

template <imbrt::PlantProfile P, class Sim>
std::unique_ptr<PlantSide> load_plant_side(const std::filesystem::path& blob, bool fixed16) {
  return fixed16 ? load_plant_side<P, Sim, imbrt::Fixed16>(blob) : load_plant_side<P, Sim, float>(blob);
}

// The blob's plant (hil_plant_of checked that it is registered).
std::unique_ptr<PlantSide> make_plant_side(const std::string& plant_id, const std::filesystem::path& blob,
                                           bool fixed16) {
  return plants::visit_plant(plant_id, [&]<class Plant>() {
    return load_plant_side<typename Plant::Profile, typename Plant::Sim>(blob, fixed16);
  });
}

// Built per blob: a float blob (the M3 build quantises it). Deployed: the board's own number type.
// A signed blob (deployed with imb deploy) is checked as imb deploy checks it, with the default key.
void require_blob_for(const HilRunOptions& opt, const Board& board) {
  const std::vector<std::uint8_t> bytes = sign::read_deployable_blob(opt.blob_path);
  imbrt::BlobView view;
  const imbrt::Status st = imbrt::parse_blob(std::as_bytes(std::span(bytes)), view);
  if (st != imbrt::Status::ok) throw std::runtime_error(opt.blob_path + ": invalid blob: " + imbrt::to_string(st));
  hil_plant_of(opt.blob_path);  // a registered plant, at its control period
  const bool fixed = view.number_type == imbrt::NumberType::fixed16;
  if (opt.firmware.empty() && fixed)
    throw std::runtime_error(opt.blob_path + ": a float32 blob is needed (the M3 firmware build quantises it itself)");
  if (!opt.firmware.empty() && fixed != (board.number_type == "fixed16"))
    throw std::runtime_error(opt.blob_path + ": the " + board.machine + " firmware runs " + board.number_type +
                             " blobs (--firmware: --blob is the blob deployed to it)");
}

// The running blob, asked of the device at the first episode (deploy_host.hpp).
std::string check_running_blob(hil::QemuLink& link, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx,
                               const std::filesystem::path& blob) {
  const std::vector<std::uint8_t> bytes = sign::read_deployable_blob(blob.string());
  const std::uint32_t want = blob_crc_trailer(bytes);  // the identity the device reports (BLOB_COMMIT): the blob's, signed or not
  hil::DeploySender<hil::QemuLink> sender(link, tx, rx);
  const hil::DeployOutcome q = sender.query_running();
  if (!q.ok) return "cannot ask the device which blob it runs: " + (q.error.empty() ? std::string("no answer") : q.error);
  if (q.running_blob != want) {
    char text[160];
    std::snprintf(text, sizeof text, "the target runs the blob with CRC trailer %08x, not --blob's %08x",
                  q.running_blob, want);
    return std::string(text) + " (deploy it first: imb deploy --flash FILE BLOB)";
  }
  return {};
}

// The uplink carries the scenario's link faults too, but for the delay, which is the sensor path's.
fault::LinkFaults uplink_faults(const fault::Scenario& sc) {
  fault::LinkFaults up = sc.link;
  up.delay_periods = 0;  // a late command misses its period: the delay fault is the sensor path's latency
  return up;
}

// One (scenario, episode) of the run. Its nonce is its place in the run and
// every episode is a session of its own (the device restarts its control
// step), so the results do not depend on how many QEMUs share the episodes.
struct Unit {
  std::size_t scenario = 0;
  int episode = 0;
  std::uint32_t nonce = 0;
};
struct UnitResult {
  hil::HilResult h;
  fault::EpisodeResult in_process;
  std::vector<fault::TracePoint> trace;  // kept only for a survived blackout episode
  std::int64_t device_dropped = 0;       // frames the device's decoder dropped in this episode
};

// QEMU j serves units j, j + jobs, ...; the first error (in any) stops all.
struct Pool {
  const HilRunOptions& opt;
  HilRunResult& r;
  const PlantSide& plant;
  const hil::QemuOptions& q;
  const std::vector<Unit>& units;
  std::vector<UnitResult>& results;
  std::mutex lock{};  // error, r.qemu_argv, the progress lines
  std::atomic<bool> failed{false};
  std::string error{};

  void serve(std::size_t first) {
    try {
      hil::QemuLink link(q);
      {
        const std::lock_guard<std::mutex> g(lock);
        if (r.qemu_argv.empty()) r.qemu_argv = link.argv();
      }
      std::int64_t dropped_before = 0;  // the device's counters run over its whole life
      bool traced_one = false;          // this QEMU's first survived blackout episode is its earliest
      for (std::size_t u = first; u < units.size() && !failed; u += static_cast<std::size_t>(opt.jobs)) {
        run_unit(link, u, u == first, traced_one, dropped_before);
      }
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }

  void run_unit(hil::QemuLink& link, std::size_t u, bool first, bool& traced_one, std::int64_t& dropped_before) {
    const Unit& unit = units[u];
    const fault::Scenario& sc = r.table.scenarios[unit.scenario];
    UnitResult& out = results[u];
    hil::HilOptions o;
    o.steps = opt.steps;
    o.seed = campaign::episode_seed(opt.seed, unit.episode);
    o.session_nonce = unit.nonce;
    o.scenario = sc;
    o.uplink = uplink_faults(sc);
    o.announce_timeout_ms = first ? -1 : 0;
    if (first && r.firmware.deployed)
      o.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) {
        return k == 0 ? check_running_blob(link, tx, rx, r.firmware.blob_on_target) : std::string();
      };
    const bool traced = !traced_one && sc.sensor.blackout.length > 0;
    if (traced) o.trace = &out.trace;
    out.h = plant.run_hil(link, o);
    if (out.h.other_plant)
      return fail(firmware_plant_problem(out.h.device_hello, std::string(plant.identity.plant_id), opt.blob_path));
    if (!out.h.error.empty())
      return fail("scenario " + sc.name + ", episode " + std::to_string(unit.episode) + ": " + out.h.error +
                  " (QEMU status " + std::to_string(link.exit_status()) + ")");
    if (traced && out.h.survived) traced_one = true;
    if (!out.h.survived) out.trace.clear();
    std::int64_t dropped = 0;
    for (std::uint32_t d : out.h.device.frames_dropped) dropped += d;
    out.device_dropped = dropped - dropped_before;
    dropped_before = dropped;
    fault::EpisodeOptions eo;
    eo.seed = o.seed;
    eo.steps = opt.steps;
    out.in_process = plant.run(sc, eo);
    const std::lock_guard<std::mutex> g(lock);
    std::fprintf(stderr, "imb hil: [%zu/%zu] %-18s episode %d/%d: %s at step %d (in-process: %s)\n",
                 unit.scenario + 1, r.table.scenarios.size(), sc.name.c_str(), unit.episode + 1, opt.episodes,
                 out.h.survived ? "survived" : "FELL", out.h.steps, out.in_process.survived ? "survived" : "fell");
  }

  void fail(const std::string& what) {
    const std::lock_guard<std::mutex> g(lock);
    if (error.empty()) error = what;
    failed = true;
  }
};

}  // namespace

void validate_options(const HilRunOptions& opt) {
  board_for(opt.target);
  if (opt.episodes < 1 || opt.episodes > kMaxEpisodes)
    throw cli::UsageError("--episodes " + std::to_string(opt.episodes) + " is outside [1, " +
                          std::to_string(kMaxEpisodes) + "]");
  if (opt.steps < 1 || opt.steps > kMaxSteps)
    throw cli::UsageError("--steps " + std::to_string(opt.steps) + " is outside [1, " + std::to_string(kMaxSteps) +
                          "]");
  if (opt.jobs < 1 || opt.jobs > kMaxJobs)
    throw cli::UsageError("--jobs " + std::to_string(opt.jobs) + " is outside [1, " + std::to_string(kMaxJobs) + "]");
  if (!opt.flash.empty() && opt.firmware.empty())
    throw cli::UsageError("--flash needs --firmware (a firmware built per blob boots its own blob)");
  if (!opt.firmware.empty() && !opt.build_dir.empty())
    throw cli::UsageError("--firmware and --build-dir exclude each other");
  // A missing or refused file is a failure (1), not a usage error (docs/cli.md); found before QEMU starts.
  if (!std::filesystem::is_regular_file(opt.blob_path)) throw std::runtime_error(opt.blob_path + ": no such file (--blob)");
  if (!opt.flash.empty() && !std::filesystem::is_regular_file(opt.flash))
    throw std::runtime_error(opt.flash + ": no such file (--flash: a flash image `imb deploy --flash` wrote)");
}

HilRunResult run_hil(const HilRunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  HilRunResult r;
  r.board = board_for(opt.target);
  require_blob_for(opt, r.board);
  const HilPlant hp = hil_plant_of(opt.blob_path);
  r.table.scenarios = campaign::load_scenarios(opt.scenario_files, hp.channels,
                                               (hp.scenario_dir / "default_set.toml").string());
  r.firmware = prepare_firmware(opt, r.board, hp.id);

  const std::unique_ptr<PlantSide> plant =
      make_plant_side(hp.id, r.firmware.blob_on_target, r.board.number_type == "fixed16");
  r.table.plant = plant->report;
  {
    const std::vector<std::uint8_t> bytes = sign::read_deployable_blob(r.firmware.blob_on_target.string());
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
  q.flash = opt.flash;
  q.flash_read_only = true;  // the episodes never deploy: the image stays as `imb deploy` left it
  std::fprintf(stderr, "imb hil: starting %d QEMU %s with %s\n", opt.jobs, q.machine.c_str(), q.firmware.string().c_str());

  std::vector<Unit> units;
  std::uint32_t nonce = 0x1D500000u;
  for (std::size_t si = 0; si < r.table.scenarios.size(); ++si)
    for (int e = 0; e < opt.episodes; ++e) units.push_back({si, e, ++nonce});
  std::vector<UnitResult> results(units.size());
  Pool pool{opt, r, *plant, q, units, results};
  std::vector<std::thread> workers;
  for (int j = 1; j < opt.jobs; ++j) workers.emplace_back([&pool, j] { pool.serve(static_cast<std::size_t>(j)); });
  pool.serve(0);
  for (std::thread& t : workers) t.join();
  if (!pool.error.empty()) throw std::runtime_error(pool.error);

  const std::size_t total = r.table.scenarios.size();
  for (std::size_t si = 0; si < total; ++si) {
    const fault::Scenario& sc = r.table.scenarios[si];
    campaign::CellStats cell;
    cell.scenario = sc.name;
    cell.strategy = kStrategyLabel;
    Comparison cmp;
    cmp.scenario = sc.name;
    for (std::size_t u = si * static_cast<std::size_t>(opt.episodes); u < (si + 1) * static_cast<std::size_t>(opt.episodes); ++u) {
      UnitResult& ur = results[u];
      const hil::HilResult& h = ur.h;
      cell.add(as_episode(h));
      if (r.table.plot_trace.empty() && !ur.trace.empty()) {  // the first survived blackout episode, in run order
        r.table.plot_trace = std::move(ur.trace);
        r.table.plot_scenario = sc.name;
        r.table.plot_blackout_first = static_cast<int>(sc.sensor.blackout.first);
        r.table.plot_blackout_length = static_cast<int>(sc.sensor.blackout.length);
      }
      r.device_frames_dropped += ur.device_dropped;
      r.host_frames_dropped += h.host.dropped_total();
      cmp.uplink_faulted += h.uplink_faulted;
      ++cmp.episodes;
      cmp.hil_survived += h.survived ? 1 : 0;
      cmp.inprocess_survived += ur.in_process.survived ? 1 : 0;
      cmp.outcomes_differ += h.survived != ur.in_process.survived ? 1 : 0;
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
