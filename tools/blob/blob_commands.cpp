// Registers `imb blob inspect|quantize|to-c|example` and `imb infer`.
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "tools/blob/blob_cli.hpp"
#include "tools/imb/commands.hpp"

namespace imb {
namespace {

// Runs a command body, turning an escaped exception into the contract's
// "imb <cmd>: error: <what>" line and exit code 1.
void run_reported(const std::string& cmd, int& exit_code, const std::function<int()>& body) {
  try {
    exit_code = body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imb %s: error: %s\n", cmd.c_str(), e.what());
    exit_code = 1;
  }
}

}  // namespace

void register_blob_commands(CLI::App& app, int& exit_code) {
  auto* blob = app.add_subcommand("blob", "inspect, quantize, embed and generate weight blobs");
  blob->require_subcommand(1);

  auto example = std::make_shared<ExampleOptions>();
  auto* ex = blob->add_subcommand("example", "write a seeded, untrained example blob (cart-pole shapes)");
  ex->add_option("OUT", example->out, "output blob path")->required();
  ex->add_option("--seed", example->seed, "random seed for the weights")->capture_default_str();
  ex->callback([example, &exit_code] {
    run_reported("blob example", exit_code, [&] { return run_example(*example); });
  });
}

}  // namespace imb
