// imb infer BLOB [--input CSV|-] [--network actor|ve|fallback]: physical
// inputs in (CSV rows), the network's physical outputs out (CSV), computed by
// core in the blob's number type — try a blob with no hardware.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/plants/cartpole/profile.hpp"
#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/csv_input.hpp"
#include "tools/blob/plant_check.hpp"

namespace imb {
namespace {

struct RoleInfo {
  Role role;
  int inputs;
  const char* columns;
};

RoleInfo role_info(const std::string& name) {
  using Plant = imbrt::cartpole::Profile;
  const Role role = network_role(name, "--network");
  if (role == Role::actor) return {role, Plant::Actor<float>::kIn, "action"};
  if (role == Role::ve) return {role, Plant::Ve<float>::kIn, "x_next,x_dot_next,theta_next,theta_dot_next"};
  return {role, Plant::Fallback<float>::kIn, "action"};
}

}  // namespace

int run_infer(const InferOptions& opt) {
  const RoleInfo info = role_info(opt.network);
  const auto bytes = read_file(opt.blob);
  require_plant(bytes, opt.blob);
  const CsvTable table = read_csv_file(opt.input, cartpole_input_columns(), info.inputs);
  const std::string source = opt.input == "-" ? "<stdin>" : opt.input;
  if (table.columns > info.inputs)
    throw std::runtime_error(source + ": rows have " + std::to_string(table.columns) + " values, the " +
                             opt.network + " network takes " + std::to_string(info.inputs));
  // core_inference knows bytes, not paths: its refusals name the blob here.
  const InputRows outputs = cli::naming_file(opt.blob, [&] { return run_core_network(bytes, info.role, table.rows); });
  // Inputs far outside the training range (e.g. 3.4e38) can overflow a float
  // network; say so instead of printing inf or nan.
  for (std::size_t r = 0; r < outputs.size(); ++r)
    for (float v : outputs[r])
      if (!std::isfinite(v))
        throw std::runtime_error(source + " line " + std::to_string(table.row_lines[r]) + ": the " + opt.network +
                                 " network's output is not finite (input beyond its numeric range)");
  std::printf("%s\n", info.columns);
  for (const auto& row : outputs) {
    for (std::size_t j = 0; j < row.size(); ++j) std::printf("%s%.9g", j ? "," : "", row[j]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace imb
