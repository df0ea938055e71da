#include "tools/blob/csv_input.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string_view>

namespace imb {
namespace {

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

bool parse_number(std::string_view cell, float& value) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return ec == std::errc() && end == cell.data() + cell.size() && !cell.empty() &&
         std::isfinite(value);
}

}  // namespace

CsvTable read_csv(std::istream& in, const std::string& source, int min_columns) {
  CsvTable table;
  std::string line;
  int line_no = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const auto cells = split(text);
    std::vector<float> row(cells.size());
    std::size_t bad = cells.size();
    for (std::size_t i = 0; i < cells.size() && bad == cells.size(); ++i)
      if (!parse_number(cells[i], row[i])) bad = i;
    const auto where = source + " line " + std::to_string(line_no) + ": ";
    if (bad != cells.size()) {
      if (first_content) {  // a header line
        for (auto c : cells) table.header.emplace_back(c);
        first_content = false;
        continue;
      }
      throw std::runtime_error(where + "column " + std::to_string(bad + 1) + " '" +
                               std::string(cells[bad]) + "' is not a finite number");
    }
    first_content = false;
    const int n = static_cast<int>(row.size());
    if (n < min_columns)
      throw std::runtime_error(where + "has " + std::to_string(n) + " values, expected " +
                               std::to_string(min_columns));
    if (table.columns != 0 && n != table.columns)
      throw std::runtime_error(where + "has " + std::to_string(n) + " values, earlier rows have " +
                               std::to_string(table.columns));
    table.columns = n;
    table.rows.push_back(std::move(row));
  }
  if (in.bad()) throw std::runtime_error("cannot read " + source);
  return table;
}

CsvTable read_csv_file(const std::string& path, int min_columns) {
  if (path == "-") return read_csv(std::cin, "<stdin>", min_columns);
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  return read_csv(in, path, min_columns);
}

}  // namespace imb
