// A controller for this project's own plant (servo/), through the installed
// imbrt package: train it (imb::train, the IMB-DDPG trainer), test the
// exported blob on the plant, run a fault campaign on it (imb::campaign).
//   own_plant OUT_DIR [TRAIN_TOML [SCENARIO_SET]]
// writes OUT_DIR/train/ (the run folder: deployed.imb when the controller
// passed its test) and OUT_DIR/campaign/ (campaign.md, campaign.csv, ...);
// exits 1 when training gives no controller that passes, or on any error.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "servo/plants.hpp"
#include "tools/campaign/campaign_run.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_run.hpp"
#include "tools/train/trainer_plant_of.hpp"

#ifndef OWN_PLANT_SOURCE_DIR
#error "OWN_PLANT_SOURCE_DIR: this project's folder (CMakeLists.txt sets it)"
#endif

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: own_plant OUT_DIR [TRAIN_TOML [SCENARIO_SET]]\n");
    return 2;
  }
  const fs::path out = argv[1];
  const std::string train_toml = argc > 2 ? argv[2] : OWN_PLANT_SOURCE_DIR "/train.toml";
  const std::string scenarios = argc > 3 ? argv[3] : OWN_PLANT_SOURCE_DIR "/scenarios/default_set.toml";
  try {
    // The one registration: the trainer now knows plant "msd-servo".
    imb::train::add_plants(servo::OwnPlants{});

    imb::train::TrainConfig cfg(servo::Profile::kPlantId);
    imb::train::load_config_file(cfg, train_toml);
    imb::train::RunOptions run;
    run.out_dir = out / "train";
    run.config_file = train_toml;
    run.progress = false;
    std::fprintf(stderr, "own_plant: training %s on %s, %d real episodes\n", cfg.variant.c_str(),
                 cfg.plant.id.c_str(), cfg.episodes);
    const imb::train::TrainingResult t = imb::train::run_training(cfg, run);
    const auto& e = t.eval.deployed == t.eval.best.file ? t.eval.best : t.eval.final;
    std::printf("train: %d real + %d simulated episodes, best avg40 %.1f, %.1f s\n", t.real_episodes, t.sim_episodes,
                t.best_avg40, t.wall_s);
    std::printf("test (%s, %d noise-free episodes): survived %d, mean return %.1f, worst |x| %.3f m (from resets within 0.5 m)\n",
                e.file.c_str(), e.episodes, e.balanced, e.mean_return, e.worst_abs_x);
    if (t.eval.deployed.empty()) {
      std::fprintf(stderr, "own_plant: error: neither best.imb nor final.imb survived every test episode\n");
      return 1;
    }

    imb::campaign::CampaignOptions c;
    c.blob_path = (out / "train" / "deployed.imb").string();
    c.scenario_files = {scenarios};
    c.episodes = 20;
    c.steps = 1000;
    c.sweep_lengths = {10, 25, 50, 100};
    c.out_dir = (out / "campaign").string();
    c.command_line = "own_plant " + out.string();
    imb::campaign::check_outputs_possible(c);
    const imb::campaign::CampaignResult r =
        imb::campaign::run_campaign<servo::Profile, servo::ServoSim>(c, scenarios);
    imb::campaign::write_campaign_outputs(c, r);
    std::printf("campaign (%d episodes x %d steps a cell), survival:\n", c.episodes, c.steps);
    for (const auto& cell : r.cells)
      std::printf("  %-16s %-13s %5.1f %%\n", cell.scenario.c_str(), cell.strategy.c_str(), 100.0 * cell.survival());
    std::printf("longest blackout bridged (>= 95 %%): %d steps\n", r.longest_bridged);
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "own_plant: error: %s\n", ex.what());
    return 1;
  }
}
