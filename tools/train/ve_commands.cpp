// Registers `imb ve fit` (tools/train/ve_fit.hpp).
#include <memory>

#include "tools/common/cli_error.hpp"
#include "tools/common/number_option.hpp"
#include "tools/imb/commands.hpp"
#include "tools/train/ve_fit.hpp"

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
  cli::add_number_option(*f, "--heldout", fit->heldout_share, "Share of rows held out", 0.001, 0.999)
      ->capture_default_str();
  cli::add_number_option(*f, "--block-rows", fit->block_rows, "Rows held out together", 1)->capture_default_str();
  cli::add_number_option(*f, "--horizon", fit->horizon, "Steps of the reported k-step error (k)", 1, 10000)
      ->capture_default_str();
  cli::add_number_option(*f, "--seed", fit->seed, "Seed of the initialisation and batches")->capture_default_str();
  cli::report_into(*f, "ve fit", exit_code, [fit] { return train::run_ve_fit(*fit); });
}

}  // namespace imb
