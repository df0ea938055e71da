// imb: the one host CLI of imbrt. Subcommands are registered by their areas;
// exit codes and error lines follow tools/common/cli_error.hpp (docs/cli.md).
#include <exception>
#include <optional>
#include <string>

#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/quoted_text.hpp"
#include "tools/imb/commands.hpp"

namespace {

// "blob inspect" for `imb blob inspect …`: the deepest subcommand the parser
// reached, so a usage error names the command it belongs to.
std::string parsed_command_path(const CLI::App& app) {
  std::string path;
  const CLI::App* at = &app;
  for (;;) {
    const auto parsed = at->get_subcommands();
    if (parsed.empty()) return path;
    at = parsed.front();
    path += (path.empty() ? "" : " ") + at->get_name();
  }
}

// The error for `imb WORD` or `imb blob WORD` when WORD names no subcommand
// (CLI11 itself only says "A subcommand is required"); empty when the words
// before the first flag all name subcommands. `path` gets the command reached.
std::optional<std::string> unknown_subcommand(CLI::App& app, int argc, char** argv, std::string& path) {
  CLI::App* at = &app;
  for (int i = 1; i < argc && argv[i][0] != '-' && at->get_require_subcommand_min() > 0; ++i) {
    const std::string word = argv[i];
    CLI::App* next = nullptr;
    std::string valid;
    for (CLI::App* sub : at->get_subcommands([](CLI::App*) { return true; })) {
      if (sub->check_name(word)) next = sub;
      if (!sub->get_group().empty()) valid += (valid.empty() ? "" : ", ") + sub->get_name();
    }
    if (next == nullptr)
      return "unknown subcommand " + imb::quoted_text(word) + "; the subcommands are " + valid;
    at = next;
    path += (path.empty() ? "" : " ") + at->get_name();
  }
  return std::nullopt;
}

bool is_help_request(const CLI::ParseError& e) {
  return e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success);
}

int parse_and_run(CLI::App& app, int argc, char** argv) {
  app.require_subcommand(1);
  int exit_code = imb::cli::kExitSuccess;
  imb::register_blob_commands(app, exit_code);
  imb::register_train_commands(app, exit_code);
  imb::register_experiment_commands(app, exit_code);
  imb::register_campaign_commands(app, exit_code);
  imb::register_hil_commands(app, exit_code);
  imb::register_deploy_commands(app, exit_code);
  imb::register_sign_commands(app, exit_code);
  imb::register_ve_commands(app, exit_code);
  std::string reached;
  if (const auto unknown = unknown_subcommand(app, argc, argv, reached)) {
    imb::cli::print_error(reached, *unknown);
    std::fprintf(stderr, "Run 'imb%s%s --help' for the usage.\n", reached.empty() ? "" : " ", reached.c_str());
    return imb::cli::kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (is_help_request(e)) return app.exit(e);
    const std::string command = parsed_command_path(app);
    imb::cli::print_error(command, e.what());
    std::fprintf(stderr, "Run 'imb%s%s --help' for the usage.\n", command.empty() ? "" : " ", command.c_str());
    return imb::cli::kExitUsage;
  } catch (const std::exception& e) {
    imb::cli::print_error("", e.what());
    return imb::cli::kExitFailure;
  }
  return exit_code;
}

// Every command's standard output is checked last: a write lost to a full
// disk or /dev/full turns success into exit 1 (docs/cli.md, "Output policy").
int with_standard_output_checked(const CLI::App& app, int exit_code) {
  if (const auto error = imb::close_standard_output()) {
    imb::cli::print_error(parsed_command_path(app), *error);
    if (exit_code == imb::cli::kExitSuccess) return imb::cli::kExitFailure;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"imb - train, package, inspect and fault-test learned controllers"};
  return with_standard_output_checked(app, parse_and_run(app, argc, argv));
}
