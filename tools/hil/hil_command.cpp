// imb hil --target mps2-an386|mps2-an385 --blob FILE [--scenario FILE]... --episodes N --out DIR
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "tools/campaign/campaign.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/folder_lock.hpp"
#include "tools/common/number_option.hpp"
#include "tools/hil/hil.hpp"
#include "tools/imb/commands.hpp"

namespace imb {

void register_hil_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<hil_cli::HilRunOptions>();
  auto no_build = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "hil", "Host-in-the-loop campaign: the firmware under QEMU, the plant here, faults on the link both ways");
  cmd->add_option("--target", opt->target, "Board: mps2-an386 (Cortex-M4F, float) or mps2-an385 (Cortex-M3, Fixed16)")
      ->capture_default_str();
  cmd->add_option("--blob", opt->blob_path, "Float blob with actor, VE and fallback (embedded in the firmware)")
      ->required();
  cmd->add_option("--scenario", opt->scenario_files,
                  "Scenario TOML file(s) or a *_set.toml (default: nominal + hil_default)");
  cli::add_number_option(*cmd, "--episodes", opt->episodes, "Episodes per scenario", 1, hil_cli::kMaxEpisodes)
      ->capture_default_str();
  cli::add_number_option(*cmd, "--steps", opt->steps, "Steps per episode (survival = reaching them)", 1,
                         hil_cli::kMaxSteps)
      ->capture_default_str();
  cli::add_number_option(*cmd, "--jobs", opt->jobs, "QEMUs running episodes at once (the results do not depend on it)",
                         1, hil_cli::kMaxJobs)
      ->capture_default_str();
  cli::add_number_option(*cmd, "--seed", opt->seed, "Base seed")->capture_default_str();
  cmd->add_option("--build-dir", opt->build_dir,
                  "Firmware build folder (default: build/hil-firmware/<cpu>-<blob CRC> in the source tree)");
  cmd->add_flag("--no-build", *no_build, "Do not build the firmware; fail if it is missing");
  cmd->add_option("--firmware", opt->firmware,
                  "A firmware image built once (fw_link_loop.elf): no build; the target must run --blob, deployed "
                  "to its --flash image (imb deploy --flash)");
  cmd->add_option("--flash", opt->flash, "Flash image the target boots from (read-only here; needs --firmware)");
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->callback([opt, no_build, &exit_code]() {
    exit_code = cli::run_reported("hil", [&] {
      opt->build_firmware = !*no_build;
      hil_cli::validate_options(*opt);
      const std::string given_scenarios = [&] {
        std::string s;
        for (const auto& f : opt->scenario_files) s += " --scenario " + f;
        return s;
      }();
      // The blob's plant (its scenario set, its channels), refused here if not registered.
      const hil_cli::HilPlant plant = hil_cli::hil_plant_of(opt->blob_path);
      if (opt->scenario_files.empty())
        opt->scenario_files = {(plant.scenario_dir / "nominal.toml").string(),
                               (plant.scenario_dir / "hil_default.toml").string()};
      // A bad scenario file fails here, before QEMU starts.
      campaign::load_scenarios(opt->scenario_files, plant.channels, (plant.scenario_dir / "default_set.toml").string());
      std::ostringstream line;
      line << "imb hil --target " << opt->target << " --blob " << opt->blob_path
           << (opt->firmware.empty() ? "" : " --firmware " + opt->firmware)
           << (opt->flash.empty() ? "" : " --flash " + opt->flash)
           << (opt->jobs == 1 ? "" : " --jobs " + std::to_string(opt->jobs)) << given_scenarios << " --episodes "
           << opt->episodes << " --steps " << opt->steps << " --seed " << opt->seed << " --out " << opt->out_dir;
      opt->command_line = line.str();
      const FolderLock lock(opt->out_dir);  // one command at a time writes the folder
      hil_cli::check_outputs_possible(*opt);
      const hil_cli::HilRunResult r = hil_cli::run_hil(*opt);
      hil_cli::write_hil_outputs(*opt, r);
      std::fprintf(stderr, "imb hil: wrote %s/hil.md, campaign.csv, comparison.md, comparison.csv%s\n",
                   opt->out_dir.c_str(), r.table.plot_trace.empty() ? "" : ", blackout.png");
      std::int64_t nonfinite = 0;
      for (const auto& c : r.table.cells) nonfinite += c.nonfinite_commands;
      if (nonfinite != 0) {
        cli::print_error("hil", std::to_string(nonfinite) + " non-finite commands reached the actuator");
        return cli::kExitFailure;
      }
      return cli::kExitSuccess;
    });
  });
}

}  // namespace imb
