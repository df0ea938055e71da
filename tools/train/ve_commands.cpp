// Registers `imb ve fit` (tools/train/ve_fit.hpp), `imb ve log` (ve_log.hpp) and
// `imb ve linearise` (ve_linearise.hpp), `imb ve choose` (ve_choose.hpp).
#include <memory>

#include "tools/common/cli_error.hpp"
#include "tools/common/number_option.hpp"
#include "tools/imb/commands.hpp"
#include "tools/plants/plant_option.hpp"
#include "tools/train/ve_choose.hpp"
#include "tools/train/ve_fit.hpp"
#include "tools/train/ve_linearise.hpp"
#include "tools/train/ve_log.hpp"

namespace imb {

void register_ve_commands(CLI::App& app, int& exit_code) {
  auto* ve = app.add_subcommand("ve", "Virtual environments from logged data");
  ve->require_subcommand(1);
  auto fit = std::make_shared<train::VeFitOptions>();
  auto* f = ve->add_subcommand("fit", "Fit a VE (ensemble, calibrated bound) from a CSV log of transitions into a blob");
  f->add_option("LOG", fit->log, "CSV log: state, action, next state per row (docs/onnx.md)")->required();
  f->add_option("OUT", fit->out, "Output blob path")->required();
  f->add_option("--base", fit->base, "Blob whose actor and fallback are kept (imported or trained)")->required();
  cli::add_number_option(*f, "--members", fit->members, "Ensemble members", 1, 32)->capture_default_str();
  cli::add_number_option(*f, "--steps", fit->steps, "Adam steps per member", 1)->capture_default_str();
  cli::add_number_option(*f, "--batch", fit->batch, "Transitions per Adam step", 1)->capture_default_str();
  cli::add_number_option(*f, "--heldout", fit->heldout_share, "Share of rows held out (half validation, half calibration)", 0.001, 0.999)
      ->capture_default_str();
  cli::add_number_option(*f, "--block-rows", fit->block_rows, "Rows held out together", 1)->capture_default_str();
  plants::add_blob_plant_option(*f, fit->plant);
  f->add_option("--compare", fit->compare, "Blob whose VE is also reported on the held-out rows (e.g. one trained in the loop)");
  cli::add_number_option(*f, "--lr-min", fit->lr_min, "Final Adam step size (cosine from 1e-3)", 1e-9, 1e-3)
      ->capture_default_str();
  cli::add_number_option(*f, "--check-every", fit->check_every, "Adam steps between validation checks", 1)
      ->capture_default_str();
  cli::add_number_option(*f, "--select-horizon", fit->select_horizon,
                         "Steps (k) of the validation k-step error that picks the checkpoint and member", 1, 10000)
      ->capture_default_str();
  cli::add_number_list_option(*f, "--horizon", fit->horizons, "Steps of the reported k-step errors (k, one or more)", 1,
                              10000)
      ->capture_default_str();
  cli::add_number_option(*f, "--seed", fit->seed, "Seed of the initialisation and batches")->capture_default_str();
  cli::report_into(*f, "ve fit", exit_code, [fit] { return train::run_ve_fit(*fit); });

  auto log = std::make_shared<train::VeLogOptions>();
  auto* l = ve->add_subcommand("log", "Log the simulated plant under a blob's controller plus exploration noise, for ve fit");
  l->add_option("BLOB", log->blob, "Blob whose controller acts (the one you will deploy)")->required();
  l->add_option("OUT", log->out, "Output CSV log: state, action, next state per row")->required();
  plants::add_blob_plant_option(*l, log->plant);
  l->add_option("--policy", log->policy, "The blob's network that acts: actor or fallback")->capture_default_str();
  cli::add_number_option(*l, "--rows", log->rows, "Transitions logged", 1)->capture_default_str();
  cli::add_number_option(*l, "--action-noise", log->action_noise, "σ of the noise added to each action", 0.0, 10.0)
      ->capture_default_str();
  cli::add_number_option(*l, "--noise-steps", log->noise_steps,
                         "Time constant of the action noise in steps (Ornstein-Uhlenbeck, 0: white)", 0.0, 1e6)
      ->capture_default_str();
  cli::add_number_option(*l, "--sensor-noise", log->sensor_noise, "σ of the Gaussian on each logged state channel", 0.0,
                         1e6)
      ->capture_default_str();
  cli::add_number_option(*l, "--drop", log->drop_share, "Share of samples dropped (gaps)", 0.0, 0.99)
      ->capture_default_str();
  cli::add_number_option(*l, "--episode-steps", log->episode_steps, "Restart after this many steps", 1)
      ->capture_default_str();
  cli::add_number_option(*l, "--seed", log->seed, "Seed of the plant's resets and the noise")->capture_default_str();
  cli::report_into(*l, "ve log", exit_code, [log] { return train::run_ve_log(*log); });

  auto lin = std::make_shared<train::VeLineariseOptions>();
  auto* z = ve->add_subcommand("linearise",
                               "Write BLOB with its VE replaced by the plant's linearisation (the LQR's model), same "
                               "shape and format");
  z->add_option("BLOB", lin->blob, "Float blob with a VE (its actor, fallback and metadata are kept)")->required();
  z->add_option("--out", lin->out, "Output blob path")->required();
  plants::add_blob_plant_option(*z, lin->plant);
  cli::report_into(*z, "ve linearise", exit_code, [lin] { return train::run_ve_linearise(*lin); });

  auto choose = std::make_shared<train::VeChooseOptions>();
  auto* c = ve->add_subcommand("choose",
                               "Write BLOB with the better bridging predictor: its VE or the plant's linearisation, "
                               "by the k-step error at its bridging horizon on held-out rollouts");
  c->add_option("BLOB", choose->blob, "Float blob with a VE")->required();
  c->add_option("--out", choose->out, "Output blob path (BLOB's bytes when its VE wins)")->required();
  plants::add_blob_plant_option(*c, choose->plant);
  cli::add_number_option(*c, "--horizon", choose->horizon, "Steps (k) of the compared k-step error (0: the blob's bridging horizon)",
                         0, 10000)
      ->capture_default_str();
  cli::add_number_option(*c, "--rows", choose->rows, "Held-out rollout transitions", 1)->capture_default_str();
  c->add_flag("--fixed16", choose->fixed16, "Compare the candidates as Fixed16 (each quantised as `imb blob quantize` does)");
  cli::add_number_option(*c, "--seed", choose->seed, "Seed of the rollouts")->capture_default_str();
  cli::report_into(*c, "ve choose", exit_code, [choose] { return train::run_ve_choose(*choose); });
}

}  // namespace imb
