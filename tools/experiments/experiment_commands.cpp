// `imb eval`, `imb sweep` and `imb report`: the experiment harness's commands.
#include "tools/experiments/report_commands.hpp"
#include "tools/imb/commands.hpp"

namespace imb {

void register_experiment_commands(CLI::App& app, int& exit_code) {
  register_eval_command(app, exit_code);
  register_sweep_command(app, exit_code);
  register_report_command(app, exit_code);
}

}  // namespace imb
