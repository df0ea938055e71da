// imb deploy: sends a blob to the emulated MCU over the link while a
// host-in-the-loop episode runs (targets/hil/hil_episode.hpp, deploy_host.hpp):
// QEMU starts with the firmware, the plant runs in lockstep, the blob goes
// over between two periods, and the episode carries on under the new blob.
// Without --flash the slots are QEMU's memory and end with it, so each run
// starts from the firmware's built-in blob; with --flash FILE they are that
// file (targets/hil/qemu_link.hpp), the target boots from it, and a deploy or
// a rollback lasts to the next run. The blob running at boot and at the end
// is asked of the device and printed. The plant is the blob's (its plant_id,
// through the plant registry; --plant names the plant it must be for, or the
// episode's without a blob), and the firmware's HELLO must name it.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "targets/hil/deploy_host.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/common/number_option.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/hil/hil.hpp"
#include "tools/imb/commands.hpp"
#include "tools/plants/plant_option.hpp"
#include "tools/sign/host_image.hpp"

namespace imb {
namespace {

namespace fs = std::filesystem;

struct DeployCliOptions {
  std::string target;
  std::string blob;
  std::string firmware;  // default: next to the imb binary's build (scripts/hil_firmware.sh)
  std::string flash;     // empty: slots in QEMU's memory only
  std::string key;       // public key a signed BLOB is checked with (default: the default key folder's)
  std::string plant;     // the plant BLOB must be for; without a BLOB (--rollback alone) the episode's, default the default plant
  bool rollback = false;
  int steps = 300;
  int at = -1;  // the period before which the blob goes over; default steps / 3
};

// BUILD/hil-firmware/CPU for the default plant, BUILD/hil-firmware-PLANT/CPU for another.
fs::path default_firmware(const std::string& machine, const std::string& plant) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string cpu = machine == "mps2-an385" ? "m3" : "m4";
  const std::string folder = plant == plants::default_plant_id() ? "hil-firmware" : "hil-firmware-" + plant;
  return exe.parent_path().parent_path() / folder / cpu / "bin" / "fw_link_loop.elf";
}

void print_outcome(const char* what, int period, const hil::DeployOutcome& d, double wall_s) {
  const double seconds = static_cast<double>(d.wire_bytes) * 10.0 / 115200.0;
  std::printf("%s before period %d: %s", what, period,
              d.ok ? "switched" : (d.error.empty() ? "refused" : "failed"));
  if (!d.ok && d.error.empty()) std::printf(" (%s)", imbrt::link::to_string(d.reason));
  if (!d.error.empty()) std::printf(" (%s)", d.error.c_str());
  if (d.ok) std::printf(", running the blob with CRC trailer %08x", d.running_blob);
  std::printf("\n  %d frames, %d retries, %zu bytes down: %.2f s at 115,200 baud (8N1, computed from the bytes;"
              " QEMU's UART is not rate-limited: %.2f s wall)\n",
              d.frames, d.retries, d.wire_bytes, seconds, wall_s);
  std::fflush(stdout);  // before any error line on stderr
}

// What the firmware accepts, from its HELLO (docs/security.md).
void print_firmware_kind(const imbrt::link::HelloMsg& hello) {
  using imbrt::link::HelloMsg;
  const bool development = (hello.deploy_flags & HelloMsg::kDevelopmentFirmware) != 0;
  const bool verifies = (hello.deploy_flags & HelloMsg::kVerifiesSignatures) != 0;
  std::printf("firmware: %s, %s\n",
              development ? "DEVELOPMENT build (accepts unsigned blobs: not for a product)" : "release build",
              verifies ? "verifies signed blobs with its built-in key" : "no key built in (refuses signed blobs)");
  std::fflush(stdout);
}

void print_running(const char* when, const hil::DeployOutcome& q) {
  if (q.ok)
    std::printf("running %s: the blob with CRC trailer %08x\n", when, q.running_blob);
  else
    std::printf("running %s: unknown (%s)\n", when, q.error.empty() ? imbrt::link::to_string(q.reason) : q.error.c_str());
  std::fflush(stdout);
}

int run_deploy(const DeployCliOptions& o) {
  if (o.blob.empty() && !o.rollback) throw cli::UsageError("give a BLOB, --rollback, or both");
  // Periods run 0 .. steps-1: an --at past the last one would send nothing.
  if (o.at >= o.steps)
    throw cli::UsageError("--at " + std::to_string(o.at) + " is not before --steps " + std::to_string(o.steps) +
                          ": the episode ends before period " + std::to_string(o.at) + ", nothing would be sent");
  std::string plant = plants::plant_or_default(o.plant);  // an unknown --plant: exit 2, before any file
  std::vector<std::byte> blob;  // the image sent: the blob, then its manifest if signed
  if (!o.blob.empty()) {
    // The device's signature check, made here first (core/signature/verify_image.hpp).
    const sign::DeployImage image = cli::naming_file(o.blob, [&] { return sign::load_deploy_image(o.blob, o.key); });
    HostBlob check;
    if (const imbrt::Status s = decode_blob(image.blob, check); s != imbrt::Status::ok)
      throw std::runtime_error(o.blob + ": not a valid blob (" + imbrt::to_string(s) + ")");
    plant = hil_cli::hil_plant_of_blob(image.blob, o.blob, o.plant).id;  // the blob's plant, at its control period
    std::printf("blob %s: %s\n", o.blob.c_str(), sign::describe(image).c_str());
    blob.resize(image.bytes.size());
    std::memcpy(blob.data(), image.bytes.data(), image.bytes.size());
  }
  hil::QemuOptions q;
  q.machine = o.target;
  q.cpu = hil::cpu_for_machine(o.target);
  q.firmware = o.firmware.empty() ? default_firmware(o.target, plant) : fs::path(o.firmware);
  if (!fs::exists(q.firmware))
    throw std::runtime_error(q.firmware.string() + ": no firmware (build it: scripts/hil_firmware.sh m4|m3 DIR imb" +
                             (plant == plants::default_plant_id() ? "" : " '' development " + plant) + ")");
  q.flash = o.flash;
  hil::QemuLink link(q);

  const int deploy_at = o.at >= 0 ? o.at : o.steps / 3;
  const int rollback_at = blob.empty() ? deploy_at : deploy_at + (o.steps - deploy_at) / 2;
  hil::DeployOutcome deployed, rolled;
  bool failed = false;
  hil::HilOptions h;
  h.steps = o.steps;
  h.on_device_hello = [](const imbrt::link::HelloMsg& hello) { print_firmware_kind(hello); };
  h.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) -> std::string {
    hil::DeployOptions d;
    int last_tenth = -1;
    d.progress = [&](std::size_t done, std::size_t total) {
      const int tenth = static_cast<int>(done * 10 / total);
      if (tenth == last_tenth) return;
      last_tenth = tenth;
      std::fprintf(stderr, "imb deploy: %3d %% (%zu / %zu bytes)\n", tenth * 10, done, total);
    };
    hil::DeploySender<hil::QemuLink> sender(link, tx, rx, d);
    if (k == 0) print_running("at boot", sender.query_running());
    if (!blob.empty() && k == deploy_at) {
      const auto t0 = std::chrono::steady_clock::now();
      deployed = sender.deploy(blob);
      print_outcome("deploy", k, deployed, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      failed = failed || !deployed.ok;
    }
    if (o.rollback && k == rollback_at) {
      const auto t0 = std::chrono::steady_clock::now();
      rolled = sender.rollback();
      print_outcome("rollback", k, rolled, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      failed = failed || !rolled.ok;
    }
    if (k == o.steps - 1) print_running("at the end", sender.query_running());
    return (deployed.error.empty() && rolled.error.empty()) ? std::string() : "the device stopped answering";
  };
  const hil::HilResult r = hil_cli::run_plant_episode(plant, link, h);
  if (r.other_plant)
    throw std::runtime_error(o.blob.empty() ? q.firmware.string() + ": " + r.error
                                            : hil_cli::firmware_plant_problem(r.device_hello, plant, o.blob));
  std::printf("episode on %s: %d of %d periods, %s, %d commands missing, device control steps %u\n", o.target.c_str(),
              r.steps, o.steps, r.survived ? "pole up" : "pole down", r.commands_missing, r.device.steps);
  if (!r.error.empty()) throw std::runtime_error("host-in-the-loop episode: " + r.error);
  if (failed) {
    cli::print_error("deploy", "the device refused: " +
                                   std::string(imbrt::link::to_string(deployed.ok || blob.empty() ? rolled.reason
                                                                                                   : deployed.reason)) +
                                   "; the running blob keeps controlling");
    return cli::kExitFailure;
  }
  if (r.device.steps != static_cast<std::uint32_t>(r.steps) || r.commands_missing != 0) {
    cli::print_error("deploy", "control periods were missed");
    return cli::kExitFailure;
  }
  return cli::kExitSuccess;
}

}  // namespace

void register_deploy_commands(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<DeployCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "deploy", "Deploy a blob to the emulated MCU over the link, mid-way through a host-in-the-loop episode");
  cmd->add_option("BLOB", o->blob, "Blob to deploy (actor, VE, fallback; the firmware's number type and plant)");
  cmd->add_option("--target", o->target, "Emulated board")
      ->required()
      ->check(CLI::IsMember({"mps2-an386", "mps2-an385"}));
  cmd->add_flag("--rollback", o->rollback, "Return to the previous blob (after BLOB, later in the same episode)");
  cmd->add_option("--firmware", o->firmware, "Firmware image fw_link_loop.elf (default: BUILD/hil-firmware/m4|m3/bin/)");
  plants::add_plant_option(*cmd, o->plant)->description(
      "Plant BLOB must be for (default: its plant_id); with --rollback and no BLOB, the episode's: " +
      plants::plant_id_list() + " (default " + plants::default_plant_id() + ")");
  cmd->add_option("--key", o->key, "Public key a signed BLOB is checked with before sending (default: deploy.pub "
                                   "in $IMB_KEY_DIR or ~/.config/imbrt)");
  cmd->add_option("--flash", o->flash,
                  "Flash image holding the deploy slots across runs (created blank if missing; 16 MiB)");
  cli::add_number_option(*cmd, "--steps", o->steps, "Control periods of the episode", 2, 100000)->capture_default_str();
  cli::add_number_option(*cmd, "--at", o->at, "Deploy before this period (default: a third of the way)", 0, 100000);
  cli::report_into(*cmd, "deploy", exit_code, [o] { return run_deploy(*o); });
}

}  // namespace imb
