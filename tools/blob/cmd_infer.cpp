// imb infer BLOB [--input CSV|-] [--network actor|ve|fallback]: physical
// inputs in (CSV rows), the network's physical outputs out (CSV), computed by
// core in the blob's number type — try a blob with no hardware.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/csv_input.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/blob/plant_shapes.hpp"

namespace imb {
namespace {

// The output columns of a plant's network: the action, or (VE) the next
// state, channel by channel ("theta_next").
std::string output_columns(Role role, const PlantShapes& plant) {
  if (role != Role::ve) return "action";
  std::string s;
  for (const std::string& name : plant.state_names) s += (s.empty() ? "" : ",") + name + "_next";
  return s;
}

}  // namespace

int run_infer(const InferOptions& opt) {
  const Role role = network_role(opt.network, "--network");
  check_requested_plant(opt.plant);
  const auto bytes = read_file(opt.blob);
  const PlantShapes plant = plant_runtime_shapes(blob_plant(bytes, opt.blob, opt.plant).plant_id);
  const int inputs = plant.of(role).input_dim();
  const CsvTable table = read_csv_file(opt.input, network_input_columns(plant.state_names), inputs);
  const std::string source = opt.input == "-" ? "<stdin>" : opt.input;
  if (table.columns > inputs)
    throw std::runtime_error(source + ": rows have " + std::to_string(table.columns) + " values, the " +
                             opt.network + " network takes " + std::to_string(inputs));
  // core_inference knows bytes, not paths: its refusals name the blob here.
  const InputRows outputs = cli::naming_file(opt.blob, [&] { return run_core_network(bytes, role, table.rows); });
  // Inputs far outside the training range (e.g. 3.4e38) can overflow a float
  // network; say so instead of printing inf or nan.
  for (std::size_t r = 0; r < outputs.size(); ++r)
    for (float v : outputs[r])
      if (!std::isfinite(v))
        throw std::runtime_error(source + " line " + std::to_string(table.row_lines[r]) + ": the " + opt.network +
                                 " network's output is not finite (input beyond its numeric range)");
  std::printf("%s\n", output_columns(role, plant).c_str());
  for (const auto& row : outputs) {
    for (std::size_t j = 0; j < row.size(); ++j) std::printf("%s%.9g", j ? "," : "", row[j]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace imb
