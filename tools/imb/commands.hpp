#pragma once
// Each tool area registers its subcommands on the root `imb` app.
// A registration returns nothing; the subcommand's callback does the work and
// sets the process exit code through the int it is handed.
#include <CLI/CLI.hpp>

namespace imb {
void register_blob_commands(CLI::App& app, int& exit_code);      // imb blob …, imb infer
void register_train_commands(CLI::App& app, int& exit_code);       // imb train
void register_experiment_commands(CLI::App& app, int& exit_code);  // imb eval, sweep, report
void register_campaign_commands(CLI::App& app, int& exit_code);  // imb campaign
void register_hil_commands(CLI::App& app, int& exit_code);       // imb hil
void register_deploy_commands(CLI::App& app, int& exit_code);    // imb deploy
void register_sign_commands(CLI::App& app, int& exit_code);      // imb key new, imb blob sign|verify (after blob)
void register_ve_commands(CLI::App& app, int& exit_code);        // imb ve fit
}  // namespace imb
