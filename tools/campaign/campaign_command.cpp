// imb campaign --blob FILE [--scenario FILE]... --episodes N --out DIR
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "tools/campaign/campaign.hpp"
#include "tools/campaign/strategy_names.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/folder_lock.hpp"
#include "tools/common/number_option.hpp"
#include "tools/imb/commands.hpp"
#include "tools/plants/plant_option.hpp"

namespace imb {

void register_campaign_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<campaign::CampaignOptions>();
  auto strategies = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "campaign", "Fault-injection campaign: scenarios x episodes x strategies on the host target");
  cmd->add_option("--blob", opt->blob_path, "Blob with actor, VE and fallback networks")->required();
  plants::add_blob_plant_option(*cmd, opt->plant);
  cmd->add_option("--scenario", opt->scenario_files,
                  "Scenario TOML file(s) for the plant's channels, or a *_set.toml listing them (default: the "
                  "plant's default set)");
  cli::add_number_option(*cmd, "--episodes", opt->episodes, "Episodes per scenario and strategy", 1,
                         campaign::kMaxEpisodes)
      ->capture_default_str();
  cli::add_number_option(*cmd, "--steps", opt->steps,
                         "Steps per episode (survival = reaching them); at least 300 + the longest swept blackout", 1,
                         campaign::kMaxSteps)
      ->capture_default_str();
  cli::add_number_option(*cmd, "--seed", opt->seed, "Base seed")->capture_default_str();
  cmd->add_option("--strategy", *strategies,
                  "Strategies to compare (ve-bridging, hold-last, zero-action, no-detection; default all)");
  cli::add_number_list_option(*cmd, "--sweep-lengths", opt->sweep_lengths, "Blackout lengths (steps) for the sweep", 1,
                              campaign::kMaxSweepLength);
  cli::add_number_option(*cmd, "--sweep-episodes", opt->sweep_episodes,
                         "Episodes per sweep point (default: --episodes)", 1, campaign::kMaxEpisodes);
  cmd->add_option("--runtime", opt->runtime_path, "TOML overrides of the runtime thresholds (docs/runtime.md)");
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->callback([opt, strategies, &exit_code, &app]() {
    exit_code = cli::run_reported("campaign", [&] {
      if (!strategies->empty()) {
        opt->strategies.clear();
        for (const auto& s : *strategies) {
          imbrt::Strategy st;
          if (!campaign::strategy_from_string(s, st)) throw cli::UsageError("unknown strategy " + quoted_text(s));
          opt->strategies.push_back(st);
        }
      }
      try {
        campaign::validate_options(*opt);  // before anything is created or run
      } catch (const std::runtime_error& e) {
        throw cli::UsageError(e.what());
      }
      std::ostringstream line;
      line << "imb campaign --blob " << opt->blob_path;
      if (!opt->plant.empty()) line << " --plant " << opt->plant;
      for (const auto& s : opt->scenario_files) line << " --scenario " << s;
      line << " --episodes " << opt->episodes << " --steps " << opt->steps << " --seed " << opt->seed;
      if (!opt->runtime_path.empty()) line << " --runtime " << opt->runtime_path;
      for (const auto& s : *strategies) line << " --strategy " << s;
      if (opt->sweep_lengths != campaign::CampaignOptions{}.sweep_lengths) {
        line << " --sweep-lengths";
        for (int l : opt->sweep_lengths) line << ' ' << l;
      }
      if (opt->sweep_episodes > 0) line << " --sweep-episodes " << opt->sweep_episodes;
      line << " --out " << opt->out_dir;
      opt->command_line = line.str();
      (void)app;
      // A blob for another plant and a refused scenario fail here, before the
      // folder exists; a blob path that is no file is the run's to report,
      // after the output checks (a bad --out is found first).
      if (std::filesystem::is_regular_file(opt->blob_path)) {
        const std::string plant = campaign::campaign_plant(*opt);
        campaign::load_scenarios(opt->scenario_files, campaign::plant_channels(plant),
                                 campaign::default_scenario_set(plant));
      }
      const FolderLock lock(opt->out_dir);  // one command at a time writes the folder
      campaign::check_outputs_possible(*opt);
      const campaign::CampaignResult r = campaign::run_campaign(*opt);
      campaign::write_campaign_outputs(*opt, r);
      std::int64_t nonfinite = 0;
      for (const auto& c : r.cells) nonfinite += c.nonfinite_commands;
      for (const auto& p : r.sweep) nonfinite += p.stats.nonfinite_commands;
      std::fprintf(stderr, "imb campaign: wrote %s/campaign.md, campaign.csv, sweep.csv, blackout.png\n",
                   opt->out_dir.c_str());
      if (nonfinite != 0) {
        cli::print_error("campaign", std::to_string(nonfinite) + " non-finite commands reached the actuator");
        return cli::kExitFailure;
      }
      return cli::kExitSuccess;
    });
  });
}

}  // namespace imb
