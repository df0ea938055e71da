// imb blob quantize IN OUT [--calibration CSV] [--samples N] [--seed N]:
// float32 blob -> fixed16 twin, then the measured output error per network.
// Everything is computed and checked first; OUT is written (atomically) only
// when quantisation, validation and the error measurement all succeeded.
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/csv_input.hpp"
#include "tools/blob/host_forward.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/blob/plant_shapes.hpp"
#include "tools/blob/quantize_error.hpp"
#include "tools/blob/quantizer.hpp"

namespace imb {
namespace {

// The float network must give finite outputs on every calibration input, or
// its ranges (and the error report) would be nan.
void require_finite_outputs(const HostNetwork& net, const InputRows& rows, const CsvTable* csv,
                            const std::string& csv_path) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (float v : host_forward(net, rows[r]).physical_output) {
      if (std::isfinite(v)) continue;
      const std::string where = csv ? csv_path + " line " + std::to_string(csv->row_lines[r])
                                    : "calibration sample " + std::to_string(r + 1);
      throw std::runtime_error(where + ": the float " + to_string(net.role) +
                               " network's output is not finite (input beyond its numeric range)");
    }
  }
}

struct NetworkReport {
  bool measured = false;
  std::vector<OutputError> errors;
};

void print_report(const QuantizeOptions& opt, const HostBlob& fixed, std::size_t out_size, const CsvTable* csv,
                  const std::vector<NetworkReport>& reports) {
  std::printf("wrote %s (%zu bytes, fixed16); headroom %d bit(s); calibration: %s\n", opt.out.c_str(), out_size,
              opt.headroom_bits,
              csv ? (opt.calibration_csv + ", " + std::to_string(csv->rows.size()) + " rows").c_str()
                  : (std::to_string(opt.samples) + " uniform samples in the normalisation range").c_str());
  if (!fixed.ve_bound.empty()) {
    std::printf("VE error bound, widened by the Fixed16 VE's worst error:");
    for (float v : fixed.ve_bound) std::printf(" %.3g", v);
    std::printf("\n");
  }
  for (std::size_t i = 0; i < fixed.networks.size(); ++i) {
    const HostNetwork& n = fixed.networks[i];
    std::printf("\n%s: input Q%d, layers", to_string(n.role), n.input_frac_bits);
    for (const HostLayer& l : n.layers) std::printf(" [w Q%d, out Q%d]", l.weight_frac_bits, l.output_frac_bits);
    std::printf("\n");
    if (!reports[i].measured) {
      std::printf("  error not measured: core has no compiled critic model\n");
      continue;
    }
    const auto& errors = reports[i].errors;
    for (std::size_t j = 0; j < errors.size(); ++j) {
      std::printf("  output %zu: worst |error| %.3g, mean %.3g (physical units); ", j, errors[j].worst_abs,
                  errors[j].mean_abs);
      // One calibration row (or identical rows) has no range: a percentage of it would read "0 %".
      if (errors[j].range > 0.0)
        std::printf("worst %.3g%% of range %.3g\n", errors[j].worst_pct_of_range(), errors[j].range);
      else
        std::printf("no %% of range: the outputs did not vary over the calibration inputs\n");
    }
  }
}

// The float VE's calibrated bound does not cover the Fixed16 VE's own
// error: add the worst quantisation error measured on the calibration inputs
// (docs/blob-format.md, "VE error bound"). False when there is no bound.
bool widen_ve_bound(HostBlob& fixed, const std::vector<NetworkReport>& reports) {
  if (fixed.ve_bound.empty()) return false;
  for (std::size_t i = 0; i < fixed.networks.size(); ++i) {
    if (fixed.networks[i].role != Role::ve) continue;
    const auto& errors = reports[i].errors;
    if (errors.size() != fixed.ve_bound.size()) throw std::runtime_error("VE error measurement has the wrong size");
    for (std::size_t k = 0; k < errors.size(); ++k) {
      const double widened = static_cast<double>(fixed.ve_bound[k]) + errors[k].worst_abs;
      float f = static_cast<float>(widened);
      if (static_cast<double>(f) < widened) f = std::nextafter(f, INFINITY);
      fixed.ve_bound[k] = f;
    }
  }
  return true;
}

}  // namespace

int run_quantize(const QuantizeOptions& opt) {
  check_requested_plant(opt.plant);
  const auto in_bytes = read_file(opt.in);
  HostBlob src;
  if (const imbrt::Status st = decode_blob(in_bytes, src); st != imbrt::Status::ok)
    throw std::runtime_error(opt.in + ": invalid blob: check failed: " + imbrt::to_string(st));
  const PlantShapes plant = plant_runtime_shapes(blob_plant(src, opt.in, opt.plant).plant_id);
  if (src.number_type != NumberType::float32)
    throw std::runtime_error(opt.in + " is already fixed point (fixed16); quantize needs a float32 blob");
  if (opt.calibration_csv.empty() && opt.samples < 1) throw cli::UsageError("--samples must be >= 1");

  std::unique_ptr<CsvTable> csv;
  if (!opt.calibration_csv.empty())
    csv = std::make_unique<CsvTable>(read_csv_file(opt.calibration_csv, network_input_columns(plant.state_names)));
  std::vector<InputRows> calibration;
  for (std::size_t i = 0; i < src.networks.size(); ++i) {
    calibration.push_back(calibration_inputs(src.networks[i], csv.get(), opt.samples, opt.seed + i));
    require_finite_outputs(src.networks[i], calibration.back(), csv.get(), opt.calibration_csv);
  }

  HostBlob fixed = quantize_blob(src, calibration, opt.headroom_bits);
  if (!fixed.provenance.empty() && fixed.provenance.size() + 12 <= imbrt::blob::metadata::kProvenanceSize)
    fixed.provenance += " +quantized";
  auto out_bytes = encode_blob(fixed);
  HostBlob check;
  if (const imbrt::Status st = decode_blob(out_bytes, check); st != imbrt::Status::ok)
    throw std::runtime_error(std::string("quantized blob fails core validation: ") + imbrt::to_string(st));

  std::vector<NetworkReport> reports(fixed.networks.size());
  for (std::size_t i = 0; i < fixed.networks.size(); ++i) {
    const HostNetwork& n = fixed.networks[i];
    if (n.role == Role::critic) continue;
    reports[i] = {true, measure_quantization_error(in_bytes, out_bytes, n.role, n.residual, calibration[i])};
  }
  if (widen_ve_bound(fixed, reports)) out_bytes = encode_blob(fixed);
  write_file(opt.out, out_bytes);
  print_report(opt, fixed, out_bytes.size(), csv.get(), reports);
  return 0;
}

}  // namespace imb
