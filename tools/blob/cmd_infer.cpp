// imb infer BLOB [--input CSV|-] [--network actor|ve|fallback]: physical
// inputs in (CSV rows), the network's physical outputs out (CSV), computed by
// core in the blob's number type — try a blob with no hardware.
#include <cstdio>
#include <stdexcept>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/csv_input.hpp"

namespace imb {
namespace {

struct RoleInfo {
  NetworkRole role;
  int inputs;
  const char* columns;
};

RoleInfo role_info(const std::string& name) {
  if (name == "actor") return {NetworkRole::actor, 4, "action"};
  if (name == "ve") return {NetworkRole::ve, 5, "x_next,x_dot_next,theta_next,theta_dot_next"};
  if (name == "fallback") return {NetworkRole::fallback, 4, "action"};
  throw std::invalid_argument("--network must be actor, ve or fallback, not '" + name + "'");
}

}  // namespace

int run_infer(const InferOptions& opt) {
  const RoleInfo info = role_info(opt.network);
  const auto bytes = read_file(opt.blob);
  const CsvTable table = read_csv_file(opt.input, info.inputs);
  if (table.columns > info.inputs)
    throw std::runtime_error(opt.input + ": rows have " + std::to_string(table.columns) + " values, the " +
                             opt.network + " network takes " + std::to_string(info.inputs));
  const InputRows outputs = run_core_network(bytes, info.role, table.rows);
  std::printf("%s\n", info.columns);
  for (const auto& row : outputs) {
    for (std::size_t j = 0; j < row.size(); ++j) std::printf("%s%.9g", j ? "," : "", row[j]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace imb
