// libFuzzer target: the blob tools' CSV reader (tools/blob/csv_input.cpp).
// Any text either throws std::runtime_error or yields a table whose rows all
// have `columns` (>= min_columns) finite values, with increasing line numbers.
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tools/blob/csv_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int min_columns = data[0] % 6;
  std::istringstream text(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  static const std::vector<std::string> names = imb::network_input_columns({"x", "x_dot", "theta", "theta_dot"});
  imb::CsvTable t;
  try {
    t = imb::read_csv(text, "fuzz", names, min_columns);
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (t.rows.empty() || t.rows.size() != t.row_lines.size() || t.columns < min_columns) std::abort();
  if (!t.header.empty() && static_cast<int>(t.header.size()) != t.columns) std::abort();
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (static_cast<int>(t.rows[r].size()) != t.columns) std::abort();
    if (r > 0 && t.row_lines[r] <= t.row_lines[r - 1]) std::abort();
    for (float v : t.rows[r])
      if (!std::isfinite(v)) std::abort();
  }
  return 0;
}
