#include "tools/blob/csv_input.hpp"

#include <cerrno>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "tools/common/input_file.hpp"
#include "tools/common/number_parse.hpp"

namespace imb {
namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

// A cell as a float32, by the one numeric parser (docs/cli.md, "Numbers"):
// "bad value '1e39' for column 1: expected a finite number in the range of a float".
float cell_value(std::string_view cell, std::size_t column) {
  try {
    return number::parse_real<float>(cell, "column " + std::to_string(column));
  } catch (const std::invalid_argument& e) {
    const bool semicolons = cell.find(';') != std::string_view::npos;
    throw std::invalid_argument(std::string(e.what()) + (semicolons ? " (cells are separated by ',', not ';')" : ""));
  }
}

bool is_header(const std::vector<std::string_view>& cells, const std::vector<std::string>& names) {
  if (cells.size() > names.size()) return false;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i] != names[i]) return false;
  return true;
}

std::string expected_header(const std::vector<std::string>& names, int min_columns) {
  std::string s;
  const std::size_t n = min_columns > 0 ? static_cast<std::size_t>(min_columns) : names.size();
  for (std::size_t i = 0; i < n && i < names.size(); ++i) s += (i ? "," : "") + names[i];
  return s;
}

struct CsvReader {
  const std::string& source;
  const std::vector<std::string>& names;
  int min_columns;
  CsvTable table;
  bool first_content = true;

  void line(std::string_view text, int line_no) {
    const auto cells = split(text);
    const auto where = source + " line " + std::to_string(line_no) + ": ";
    const bool first = first_content;
    first_content = false;
    if (first && !names.empty() && is_header(cells, names)) {
      for (auto c : cells) table.header.emplace_back(c);
      table.columns = static_cast<int>(cells.size());
      check_width(table.columns, where);
      return;
    }
    std::vector<float> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      try {
        row[i] = cell_value(cells[i], i + 1);
      } catch (const std::invalid_argument& e) {
        std::string hint;
        if (first && !names.empty())
          hint = " (a header line must name the columns " + expected_header(names, min_columns) + ")";
        throw std::runtime_error(where + e.what() + hint);
      }
    }
    check_width(static_cast<int>(row.size()), where);
    table.columns = static_cast<int>(row.size());
    table.rows.push_back(std::move(row));
    table.row_lines.push_back(line_no);
  }

  void check_width(int n, const std::string& where) const {
    if (n < min_columns)
      throw std::runtime_error(where + "has " + std::to_string(n) + " values, expected " +
                               std::to_string(min_columns));
    if (table.columns != 0 && n != table.columns)
      throw std::runtime_error(where + "has " + std::to_string(n) + " values, " +
                               (table.rows.empty() ? "the header names " : "earlier rows have ") +
                               std::to_string(table.columns));
  }
};

}  // namespace

CsvTable read_csv(std::istream& in, const std::string& source, const std::vector<std::string>& column_names,
                  int min_columns) {
  CsvReader reader{source, column_names, min_columns, {}};
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view text = line;
    if (line_no == 1 && text.starts_with(kByteOrderMark)) text.remove_prefix(kByteOrderMark.size());
    text = trim(text);
    if (text.empty() || text.front() == '#') continue;
    reader.line(text, line_no);
  }
  if (in.bad()) throw std::runtime_error("cannot read " + source);
  if (reader.table.rows.empty())
    throw std::runtime_error(source + (reader.table.header.empty() ? ": no data rows (empty input)"
                                                                     : ": only a header, no data rows"));
  return std::move(reader.table);
}

CsvTable read_csv_file(const std::string& path, const std::vector<std::string>& column_names, int min_columns) {
  if (path == "-") return read_csv(std::cin, "<stdin>", column_names, min_columns);
  std::istringstream in(read_input_file(path, input_kind::kCsv));
  return read_csv(in, path, column_names, min_columns);
}

std::vector<std::string> network_input_columns(const std::vector<std::string>& state_names) {
  std::vector<std::string> names = state_names;
  names.emplace_back("action");
  return names;
}

}  // namespace imb
