#pragma once
// `imb hil`: the firmware (fw_link_loop, with the user's blob embedded) under
// QEMU, the plant on the host, each scenario's faults on the link in both
// directions; the same survival table as `imb campaign`, plus a comparison
// with the in-process campaign on the same scenarios and seeds.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tools/campaign/campaign.hpp"

namespace imb::hil_cli {

inline constexpr int kMaxEpisodes = 100'000;
inline constexpr int kMaxSteps = 1'000'000;
inline constexpr int kMaxJobs = 16;

struct Board {
  std::string machine;  // QEMU machine: mps2-an386 | mps2-an385
  std::string cpu;      // toolchain / build folder suffix: m4 | m3
  std::string number_type;  // the firmware's networks: float32 (M4F) | fixed16 (M3, no FPU)
};
// Throws cli::UsageError naming the known boards for anything else.
Board board_for(const std::string& machine);

struct HilRunOptions {
  std::string target = "mps2-an386";
  std::string blob_path;
  std::vector<std::string> scenario_files;  // empty: nominal + the default host-in-the-loop scenario
  int episodes = 20;
  int steps = 2000;
  std::uint64_t seed = 1;
  int jobs = 1;  // QEMUs sharing the episodes (the results do not depend on it)
  std::string out_dir;
  std::string build_dir;  // empty: <source>/build/hil-firmware/<cpu>-<blob identity>
  bool build_firmware = true;  // false: a missing firmware is an error naming the command that builds it
  // A firmware image built once (fw_link_loop.elf, any built-in blob) instead
  // of one built with --blob: the target must then run --blob (of the board's
  // number type), from its flash image (`imb deploy --flash`); checked over the link.
  std::string firmware;
  std::string flash;  // the flash image it boots from, mapped read-only (copy-on-write)
  std::string command_line;
};

struct Firmware {
  std::filesystem::path elf;
  bool deployed = false;                 // --firmware: the blob came over the link, not in the build
  std::filesystem::path blob_on_target;  // the blob the firmware embeds (the Fixed16 twin on the M3)
  std::uint32_t blob_crc = 0;            // --blob's identity: its CRC-32 trailer
  std::uint32_t target_blob_crc = 0;     // blob_on_target's
  bool built_now = false;
};

// Finds the firmware built for this blob and board, or builds it for the
// blob's plant (IMBRT_FIRMWARE_PLANT; cmake through run_program, never a
// shell); throws std::runtime_error naming the command to run when it cannot.
Firmware prepare_firmware(const HilRunOptions& opt, const Board& board, const std::string& plant_id);

// One scenario on both sides, paired by seed.
struct Comparison {
  std::string scenario;
  int episodes = 0;
  int hil_survived = 0;
  int inprocess_survived = 0;
  int outcomes_differ = 0;  // episodes (same seed) that one side survived and the other not
  std::int64_t uplink_faulted = 0;  // commands the uplink faulted (no in-process counterpart)
};

struct HilRunResult {
  Board board;
  Firmware firmware;
  std::vector<std::string> qemu_argv;
  campaign::CampaignResult table;  // cells of strategy "ve-bridging (hil)", the traced episode
  std::vector<Comparison> comparisons;
  std::int64_t device_frames_dropped = 0, host_frames_dropped = 0;
  double wall_seconds = 0;
};

// The plant a run is for, selected by plant_id through the plant registry
// (tools/plants/plant_dispatch.hpp): its channels (the scenario files' vectors)
// and its scenario folder (nominal.toml, hil_default.toml, ...: the plant's
// own core/plants/<plant>/scenarios/, else the fault host's).
struct HilPlant {
  std::string id;
  fault::ChannelNames channels;
  std::filesystem::path scenario_dir;
};
// Throws plants::UnknownPlant for an id that is not registered.
HilPlant hil_plant_named(const std::string& id);
// The blob's plant; throws std::runtime_error naming the file when it is not
// a blob, its plant is not registered, or its control period is not the plant's.
HilPlant hil_plant_of(const std::string& blob_path);
// The same for a blob already read (and its signature checked) from `blob_path`;
// `requested` (a --plant value): the plant the blob must be for (blob_plant,
// tools/blob/plant_check.hpp).
HilPlant hil_plant_of_blob(const std::vector<std::uint8_t>& blob, const std::string& blob_path,
                           const std::string& requested = {});
// "" when the firmware's HELLO names `plant_id`; else
// "FILE: blob is for plant 'X', the firmware runs 'Y'".
std::string firmware_plant_problem(const imbrt::link::HelloMsg& hello, const std::string& plant_id,
                                   const std::string& file);
// One HIL episode of that plant (`imb deploy`'s).
hil::HilResult run_plant_episode(const std::string& plant_id, hil::QemuLink& link, const hil::HilOptions& o);

void validate_options(const HilRunOptions& opt);  // throws cli::UsageError
HilRunResult run_hil(const HilRunOptions& opt);
void check_outputs_possible(const HilRunOptions& opt);
// hil.md, campaign.csv, comparison.md, comparison.csv, blackout.dat/.gp/.png, all or nothing.
void write_hil_outputs(const HilRunOptions& opt, const HilRunResult& r);

// Wilson score interval of k successes in n at 95 % (z = 1.96).
struct Interval {
  double low = 0, high = 0;
};
Interval wilson(int k, int n);

}  // namespace imb::hil_cli
