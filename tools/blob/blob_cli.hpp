#pragma once
// The `imb blob …` and `imb infer` command bodies, one file each; the
// registration in blob_commands.cpp only wires CLI11 options to these.
// Each returns the process exit code; errors escape as exceptions (a bad
// command-line value as cli::UsageError) and are reported by the registration
// wrapper as "imb <cmd>: error: <what>" (tools/common/cli_error.hpp).
#include <cstdint>
#include <string>

#include "core/blob/format.hpp"
#include "tools/common/cli_error.hpp"

namespace imb {

struct InspectOptions {
  std::string file;
  bool json = false;
};
int run_inspect(const InspectOptions& opt);

struct QuantizeOptions {
  std::string in, out;
  std::string calibration_csv;  // empty: uniform samples in the normalisation range
  int samples = 10000;
  std::uint64_t seed = 1;
  int headroom_bits = 1;
  std::string plant;  // --plant: the plant IN must be for; empty: IN's plant_id
};
int run_quantize(const QuantizeOptions& opt);

struct ToCOptions {
  std::string file;
  std::string name;      // empty: derived from the file name
  std::string out_path;  // empty: stdout (source only)
  std::string plant;     // --plant: the plant FILE must be for; empty: its plant_id
};
int run_to_c(const ToCOptions& opt);

struct UpgradeOptions {
  std::string in, out;
  int format_version = 2;  // imbrt::blob::kFormatVersion; 1 only for readers that predate v2
};
int run_upgrade(const UpgradeOptions& opt);

// A --network value: "actor", "ve" or "fallback" (core's role names); anything
// else is a usage error naming `option`.
inline imbrt::Role network_role(const std::string& name, const std::string& option) {
  for (imbrt::Role r : {imbrt::Role::actor, imbrt::Role::ve, imbrt::Role::fallback})
    if (name == imbrt::to_string(r)) return r;
  throw cli::UsageError(option + " must be actor, ve or fallback, not " + quoted_text(name));
}

struct ReplaceOptions {
  std::string base, donor, out;
  std::string network = "ve";
  std::string plant;  // --plant: the plant both blobs must be for; empty: BASE's plant_id
};
int run_replace(const ReplaceOptions& opt);

struct InferOptions {
  std::string blob;
  std::string input = "-";  // CSV path or "-" for stdin
  std::string network = "actor";
  std::string plant;  // --plant: the plant BLOB must be for; empty: its plant_id
};
int run_infer(const InferOptions& opt);

struct ExampleOptions {
  std::string out;
  std::uint64_t seed = 1;
  std::string plant;  // a registered plant_id; empty: the default plant
};
int run_example(const ExampleOptions& opt);

// imb blob import: a float blob for `plant` from ONNX models (docs/onnx.md).
struct ImportOptions {
  std::string out;
  std::string actor;     // required
  std::string ve;        // optional
  std::string fallback;  // optional when the plant's linear fallback can be computed
  std::string plant;     // a plant_id (--plant); empty: the default plant
  std::string normalisation;  // optional TOML of the networks' normalisation (import_normalisation.hpp)
  int bridge_horizon_steps = 50;  // the trainer's default (tools/train/train_config.hpp)
};
int run_import(const ImportOptions& opt);

// imb blob export-onnx: one network of a blob as an ONNX model.
struct ExportOnnxOptions {
  std::string blob, out;
  std::string network = "actor";
};
int run_export_onnx(const ExportOnnxOptions& opt);

}  // namespace imb
