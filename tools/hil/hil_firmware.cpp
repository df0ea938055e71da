// The firmware for `imb hil`: one build folder a (board, blob), so a blob's
// firmware is built once and every other blob keeps its own.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/base/byte_io.hpp"
#include "tools/sign/host_image.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/run_program.hpp"
#include "tools/hil/hil.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb::hil_cli {
namespace {

namespace fs = std::filesystem;

// The blob's own CRC trailer, also for a signed blob (not its manifest's last bytes).
std::uint32_t blob_identity_of(const fs::path& p) { return blob_crc_trailer(sign::read_deployable_blob(p.string())); }

std::string hex8(std::uint32_t v) {
  char b[9];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

std::string joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

void run_or_throw(const std::vector<std::string>& argv) {
  const ProgramRun run = run_program(argv, {}, /*capture_output=*/true);
  if (!run.started) throw std::runtime_error("cannot run " + argv[0] + " (needed to build the firmware): install it");
  if (run.exit_status != 0)
    throw std::runtime_error("building the firmware failed (exit " + std::to_string(run.exit_status) + "): " +
                             joined(argv) + "\n" + run.output);
}

}  // namespace

Board board_for(const std::string& machine) {
  if (machine == "mps2-an386") return {machine, "m4", "float32"};
  if (machine == "mps2-an385") return {machine, "m3", "fixed16"};
  throw cli::UsageError("--target " + quoted_text(machine) +
                        " is not a board the firmware is built for (mps2-an386, mps2-an385)");
}

Firmware prepare_firmware(const HilRunOptions& opt, const Board& board, const std::string& plant_id) {
  Firmware fw;
  const fs::path blob = fs::absolute(opt.blob_path);
  fw.blob_crc = blob_identity_of(blob);
  if (!opt.firmware.empty()) {  // built once; --blob is on the target's flash (checked when QEMU runs)
    fw.elf = fs::absolute(opt.firmware);
    if (!fs::is_regular_file(fw.elf))
      throw std::runtime_error(opt.firmware + ": no firmware (--firmware; build it: scripts/hil_firmware.sh " +
                               board.cpu + " DIR imb" +
                               (plant_id == plants::default_plant_id() ? "" : " '' development " + plant_id) + ")");
    fw.deployed = true;
    fw.blob_on_target = blob;
    fw.target_blob_crc = fw.blob_crc;
    return fw;
  }
  const fs::path source = IMBRT_SOURCE_DIR;
  const fs::path build = !opt.build_dir.empty()
                             ? fs::absolute(opt.build_dir)
                             : source / "build" / "hil-firmware" / (board.cpu + "-" + hex8(fw.blob_crc));
  fw.elf = build / "bin" / "fw_link_loop.elf";
  const fs::path generated = build / "targets" / "mps2" / "generated";
  fw.blob_on_target = board.number_type == "fixed16" ? generated / "trained_fixed.imb" : blob;
  const std::vector<std::string> configure = {
      "cmake", "-S", source.string(), "-B", build.string(), "-G", "Ninja",
      "-DCMAKE_TOOLCHAIN_FILE=" + (source / "toolchains" / ("arm-none-eabi-cortex-" + board.cpu + ".cmake")).string(),
      "-DEigen3_DIR=/usr/share/eigen3/cmake", "-DIMBRT_HOST_IMB=" + fs::read_symlink("/proc/self/exe").string(),
      "-DIMBRT_TRAINED_BLOB=" + blob.string(), "-DIMBRT_FIRMWARE_PLANT=" + plant_id};
  const std::vector<std::string> compile = {"cmake", "--build", build.string(), "--target", "fw_link_loop"};
  if (!opt.build_firmware) {
    if (!fs::exists(fw.elf) || !fs::exists(fw.blob_on_target))
      throw std::runtime_error("no firmware for this blob at " + fw.elf.string() + " (--no-build): build it with `" +
                               joined(configure) + " && " + joined(compile) + "`");
  } else {
    std::fprintf(stderr, "imb hil: firmware for %s (blob CRC-32 trailer %s) in %s\n", board.machine.c_str(),
                 hex8(fw.blob_crc).c_str(), build.string().c_str());
    fw.built_now = !fs::exists(fw.elf);
    if (!fs::exists(build / "CMakeCache.txt")) run_or_throw(configure);
    run_or_throw(compile);  // a no-op when the image is up to date
  }
  fw.target_blob_crc = blob_identity_of(fw.blob_on_target);
  return fw;
}

}  // namespace imb::hil_cli
