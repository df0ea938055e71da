// A plant the registry does not list, added at run time as a program with its
// own plant does (examples/own-plant/, tools/train/trainer_plants.hpp): it
// takes its task's defaults, its facts and its LQR fallback, trains for a few
// episodes, and its exported blob is tested on its own simulation. Its own
// executable: the added plant changes the process-wide table the other
// trainer tests read (their "known plants" messages).
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/plants/pendulum/profile.hpp"
#include "sim/pendulum.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/train/train_run.hpp"
#include "tools/train/trainer_plant_of.hpp"

namespace imb::train {
namespace {

// The pendulum under another plant_id: a plant no registry line names.
struct CopyProfile : imbrt::pendulum::Profile {
  static constexpr const char* kPlantId = "pendulum-copy";
};
using Copy = plants::Plant<CopyProfile, plant::PendulumTask>;

TEST(ExternalPlant, UnknownUntilAddedThenKnownOnce) {
  EXPECT_FALSE(is_trainer_plant("pendulum-copy"));
  EXPECT_THROW(TrainConfig("pendulum-copy"), plants::UnknownPlant);
  add_plants(plants::PlantList<Copy>{});
  EXPECT_TRUE(is_trainer_plant("pendulum-copy"));
  EXPECT_EQ(trainer_plant_ids().back(), "pendulum-copy");
  EXPECT_THROW(add_plants(plants::PlantList<Copy>{}), std::invalid_argument);  // one id, one plant
  try {
    (void)trainer_plant("acrobot");
    FAIL() << "an unknown plant must be refused";
  } catch (const plants::UnknownPlant& e) {
    EXPECT_STREQ(e.what(), "unknown plant 'acrobot' (known plants: cartpole, pendulum, pendulum-copy)");
  }
}

TEST(ExternalPlant, TrainsExportsAndIsTestedAsItself) {
  if (!is_trainer_plant("pendulum-copy")) add_plants(plants::PlantList<Copy>{});
  TrainConfig c("pendulum-copy");
  EXPECT_EQ(c.plant.id, "pendulum-copy");
  EXPECT_EQ(c.obs_scale.size(), 3u);  // the task's defaults
  EXPECT_EQ(c.lqr.q.size(), 2u);
  EXPECT_EQ(plant_facts(c).runtime.identity.control_period_us, CopyProfile::kControlPeriodUs);
  EXPECT_EQ(fallback_weights(c).size(), 3u);
  c.variant = "ddpg";
  c.episodes = 2;
  c.learning_starts = 100;
  c.final_eval.episodes = 2;
  c.record_wall_time = false;
  RunOptions opt;
  opt.out_dir = std::filesystem::temp_directory_path() / "imbrt_external_plant_run";
  opt.progress = false;
  const TrainingResult r = run_training(c, opt);
  EXPECT_EQ(r.real_episodes, 2);
  EXPECT_EQ(r.eval.final.episodes, 2);
  HostBlob blob;
  ASSERT_EQ(decode_blob(read_file((opt.out_dir / "final.imb").string()), blob), imbrt::Status::ok);
  EXPECT_EQ(blob.plant_id, "pendulum-copy");
  EvalOptions eo;
  eo.plant = "pendulum-copy";
  eo.episodes = 1;
  EXPECT_EQ(evaluate_blob(read_file((opt.out_dir / "final.imb").string()), eo).plant, "pendulum-copy");
  std::filesystem::remove_all(opt.out_dir);
}

}  // namespace
}  // namespace imb::train
