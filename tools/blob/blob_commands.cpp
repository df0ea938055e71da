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

  auto inspect = std::make_shared<InspectOptions>();
  auto* ins = blob->add_subcommand("inspect", "print a blob's header, networks, weight statistics and CRC status");
  ins->add_option("FILE", inspect->file, "blob file")->required();
  ins->add_flag("--json", inspect->json, "machine-readable output");
  ins->callback([inspect, &exit_code] {
    run_reported("blob inspect", exit_code, [&] { return run_inspect(*inspect); });
  });

  auto quant = std::make_shared<QuantizeOptions>();
  auto* q = blob->add_subcommand("quantize", "float32 blob -> fixed16 blob, reporting the measured output error");
  q->add_option("IN", quant->in, "float32 input blob")->required();
  q->add_option("OUT", quant->out, "fixed16 output blob")->required();
  q->add_option("--calibration", quant->calibration_csv, "CSV of physical network inputs (header optional)");
  q->add_option("--samples", quant->samples, "uniform samples in the normalisation range when no CSV is given")
      ->capture_default_str();
  q->add_option("--seed", quant->seed, "seed for the uniform samples")->capture_default_str();
  q->add_option("--headroom-bits", quant->headroom_bits,
                "bits of range kept above the largest calibration value (inputs, activations)")
      ->capture_default_str()
      ->check(CLI::Range(0, 15));
  q->callback([quant, &exit_code] {
    run_reported("blob quantize", exit_code, [&] { return run_quantize(*quant); });
  });

  auto to_c = std::make_shared<ToCOptions>();
  auto* tc = blob->add_subcommand("to-c", "emit a validated blob as a C/C++ const byte array (+ header)");
  tc->add_option("FILE", to_c->file, "blob file")->required();
  tc->add_option("--name", to_c->name, "array name (default: from the file name)");
  tc->add_option("--out", to_c->out_path, "source file to write (header: same name, .h); default stdout");
  tc->callback([to_c, &exit_code] {
    run_reported("blob to-c", exit_code, [&] { return run_to_c(*to_c); });
  });

  auto example = std::make_shared<ExampleOptions>();
  auto* ex = blob->add_subcommand("example", "write a seeded, untrained example blob (cart-pole shapes)");
  ex->add_option("OUT", example->out, "output blob path")->required();
  ex->add_option("--seed", example->seed, "random seed for the weights")->capture_default_str();
  ex->callback([example, &exit_code] {
    run_reported("blob example", exit_code, [&] { return run_example(*example); });
  });

  auto infer = std::make_shared<InferOptions>();
  auto* inf = app.add_subcommand("infer", "run a blob's network on CSV rows of physical inputs");
  inf->add_option("BLOB", infer->blob, "blob file")->required();
  inf->add_option("--input", infer->input, "CSV file of inputs, or - for stdin")->capture_default_str();
  inf->add_option("--network", infer->network, "actor, ve or fallback")->capture_default_str();
  inf->callback([infer, &exit_code] {
    run_reported("infer", exit_code, [&] { return run_infer(*infer); });
  });
}

}  // namespace imb
