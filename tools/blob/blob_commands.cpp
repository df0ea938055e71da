// Registers `imb blob inspect|quantize|to-c|upgrade|replace|example` and `imb infer`.
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "core/blob/format.hpp"
#include "tools/blob/blob_cli.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/number_option.hpp"
#include "tools/imb/commands.hpp"
#include "tools/plants/plant_option.hpp"

namespace imb {
void register_blob_commands(CLI::App& app, int& exit_code) {
  auto* blob = app.add_subcommand("blob", "Inspect, quantize, embed and generate weight blobs");
  blob->require_subcommand(1);

  auto inspect = std::make_shared<InspectOptions>();
  auto* ins = blob->add_subcommand("inspect", "Print a blob's header, networks, weight statistics and CRC status");
  ins->add_option("FILE", inspect->file, "Blob file")->required();
  ins->add_flag("--json", inspect->json, "Machine-readable output");
  cli::report_into(*ins, "blob inspect", exit_code, [inspect] { return run_inspect(*inspect); });

  auto quant = std::make_shared<QuantizeOptions>();
  auto* q = blob->add_subcommand("quantize", "Float32 blob -> fixed16 blob, reporting the measured output error");
  q->add_option("IN", quant->in, "Float32 input blob")->required();
  q->add_option("OUT", quant->out, "Fixed16 output blob")->required();
  q->add_option("--calibration", quant->calibration_csv, "CSV of physical network inputs (header optional)");
  cli::add_number_option(*q, "--samples", quant->samples,
                         "Uniform samples in the normalisation range when no CSV is given", 1)
      ->capture_default_str();
  cli::add_number_option(*q, "--seed", quant->seed, "Seed for the uniform samples")->capture_default_str();
  cli::add_number_option(*q, "--headroom-bits", quant->headroom_bits,
                         "Bits of range kept above the largest calibration value (inputs, activations)", 0, 15)
      ->capture_default_str();
  plants::add_blob_plant_option(*q, quant->plant);
  cli::report_into(*q, "blob quantize", exit_code, [quant] { return run_quantize(*quant); });

  auto to_c = std::make_shared<ToCOptions>();
  auto* tc = blob->add_subcommand("to-c", "Emit a validated blob as a C/C++ const byte array (+ header)");
  tc->add_option("FILE", to_c->file, "Blob file")->required();
  tc->add_option("--name", to_c->name, "Array name (default: from the file name)");
  tc->add_option("--out", to_c->out_path, "Source file to write (header: same name, .h); default stdout");
  plants::add_blob_plant_option(*tc, to_c->plant);
  cli::report_into(*tc, "blob to-c", exit_code, [to_c] { return run_to_c(*to_c); });

  auto upgrade = std::make_shared<UpgradeOptions>();
  auto* up = blob->add_subcommand("upgrade", "Rewrite a blob in the current format version (same values, bit for bit)");
  up->add_option("IN", upgrade->in, "Blob file (any readable version)")->required();
  up->add_option("OUT", upgrade->out, "Output blob path (may equal IN)")->required();
  cli::add_number_option(*up, "--format-version", upgrade->format_version,
                         "Version to write (1 only for readers that predate v2: no in-place weights)",
                         static_cast<int>(imbrt::blob::kOldestFormatVersion),
                         static_cast<int>(imbrt::blob::kFormatVersion))
      ->capture_default_str();
  cli::report_into(*up, "blob upgrade", exit_code, [upgrade] { return run_upgrade(*upgrade); });

  auto replace = std::make_shared<ReplaceOptions>();
  auto* rp = blob->add_subcommand("replace", "BASE with one network taken from DONOR (same shape), e.g. another run's VE");
  rp->add_option("BASE", replace->base, "Blob whose other networks and metadata are kept")->required();
  rp->add_option("OUT", replace->out, "Output blob path")->required();
  rp->add_option("--from", replace->donor, "Blob the network comes from")->required();
  rp->add_option("--network", replace->network, "Network: actor, ve or fallback")->capture_default_str();
  plants::add_blob_plant_option(*rp, replace->plant)->description(
      "Plant both blobs must be for: " + plants::plant_id_list() + " (default: BASE's plant_id)");
  cli::report_into(*rp, "blob replace", exit_code, [replace] { return run_replace(*replace); });

  auto example = std::make_shared<ExampleOptions>();
  auto* ex = blob->add_subcommand("example", "Write a seeded, untrained example blob in a plant's shapes");
  ex->add_option("OUT", example->out, "Output blob path")->required();
  plants::add_plant_option(*ex, example->plant);
  cli::add_number_option(*ex, "--seed", example->seed, "Random seed for the weights")->capture_default_str();
  cli::report_into(*ex, "blob example", exit_code, [example] { return run_example(*example); });

  auto import = std::make_shared<ImportOptions>();
  auto* im = blob->add_subcommand("import", "Build a float blob from ONNX models trained elsewhere (docs/onnx.md)");
  im->add_option("OUT", import->out, "Output blob path")->required();
  im->add_option("--actor", import->actor, "ONNX model of the actor")->required();
  im->add_option("--ve", import->ve, "ONNX model of the VE (predicts the change of state)");
  im->add_option("--fallback", import->fallback, "ONNX model of the fallback (default: the plant's linear feedback)");
  plants::add_plant_option(*im, import->plant)->description("Plant the blob is for (its plant_id): " +
                                                           plants::plant_id_list() + " (default " +
                                                           plants::default_plant_id() + ")");
  im->add_option("--normalisation", import->normalisation,
                 "TOML of input/output offsets and scales per network, when the models do not carry them");
  cli::add_number_option(*im, "--bridge-horizon", import->bridge_horizon_steps,
                         "Most control periods the VE may bridge", 0, 65535)
      ->capture_default_str();
  cli::report_into(*im, "blob import", exit_code, [import] { return run_import(*import); });

  auto export_onnx = std::make_shared<ExportOnnxOptions>();
  auto* eo = blob->add_subcommand("export-onnx", "Write one network of a blob as an ONNX model");
  eo->add_option("BLOB", export_onnx->blob, "Blob file")->required();
  eo->add_option("OUT", export_onnx->out, "ONNX file to write")->required();
  eo->add_option("--network", export_onnx->network, "Network: actor, ve or fallback")->capture_default_str();
  cli::report_into(*eo, "blob export-onnx", exit_code, [export_onnx] { return run_export_onnx(*export_onnx); });

  auto infer = std::make_shared<InferOptions>();
  auto* inf = app.add_subcommand("infer", "Run a blob's network on CSV rows of physical inputs");
  inf->add_option("BLOB", infer->blob, "Blob file")->required();
  inf->add_option("--input", infer->input, "CSV file of inputs, or - for stdin")->capture_default_str();
  inf->add_option("--network", infer->network, "Network: actor, ve or fallback")->capture_default_str();
  plants::add_blob_plant_option(*inf, infer->plant);
  cli::report_into(*inf, "infer", exit_code, [infer] { return run_infer(*infer); });
}

}  // namespace imb
