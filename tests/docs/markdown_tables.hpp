#pragma once
// Reading the documents and the committed CSVs they quote: Markdown tables,
// numbers as written (with their decimals), CSV rows by column name. Shared by
// the tests that check README.md and docs/*.md against bench/results/.
#include "tests/common/quiet_system_headers.hpp"
#include "tests/support/test_files.hpp"

namespace imb::doc_test {

using imb_test::slurp;

inline const std::string kRoot = IMBRT_SOURCE_DIR;

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(s);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

inline std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t*");
  const auto b = s.find_last_not_of(" \t*");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// A CSV with a header row: rows as column-name -> text.
using CsvRow = std::map<std::string, std::string>;
inline std::vector<CsvRow> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<CsvRow> rows;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = split(line, ',');
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line, ',');
    CsvRow r;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) r[header[i]] = cells[i];
    rows.push_back(r);
  }
  return rows;
}

inline const CsvRow* find_row(const std::vector<CsvRow>& rows, const std::map<std::string, std::string>& key) {
  for (const CsvRow& r : rows) {
    bool all = true;
    for (const auto& [k, v] : key) all = all && r.count(k) && r.at(k) == v;
    if (all) return &r;
  }
  return nullptr;
}

// A Markdown table: header cells and body rows (cells trimmed of spaces and **).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// The cells of a table row; "\|" is a literal '|' inside a cell (as in "worst \|θ\|").
inline std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells{""};
  for (std::size_t i = 1; i < line.rfind('|'); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') cells.back() += line[++i];
    else if (line[i] == '|') cells.emplace_back();
    else cells.back() += line[i];
  }
  for (std::string& c : cells) c = trim(c);
  return cells;
}

inline std::vector<Table> tables_of(const std::string& markdown) {
  std::vector<Table> tables;
  std::istringstream in(markdown);
  std::vector<std::string> block;
  auto flush = [&] {
    if (block.size() >= 3 && block[1].find("---") != std::string::npos) {
      Table t;
      t.header = cells_of(block[0]);
      for (std::size_t i = 2; i < block.size(); ++i) t.rows.push_back(cells_of(block[i]));
      tables.push_back(t);
    }
    block.clear();
  };
  for (std::string line; std::getline(in, line);) {
    const std::string t = trim(line);
    if (!t.empty() && t.front() == '|') block.push_back(t);
    else flush();
  }
  flush();
  return tables;
}

// "98 %" -> 98, "1,234" -> 1234; the decimals written, so the comparison
// rounds the source the same way.
struct Figure {
  double value = 0;
  int decimals = 0;
};
inline std::optional<Figure> number_in(const std::string& text) {
  static const std::regex number("(-?[0-9][0-9,]*)(?:\\.([0-9]+))?");
  std::smatch m;
  if (!std::regex_search(text, m, number)) return std::nullopt;
  std::string digits = m[1];
  digits.erase(std::remove(digits.begin(), digits.end(), ','), digits.end());
  Figure f;
  f.decimals = m[2].matched ? static_cast<int>(m[2].length()) : 0;
  if (m[2].matched) {
    digits += '.';
    digits += m[2].str();
  }
  f.value = std::stod(digits);
  return f;
}

// The source value written with the README figure's decimals.
inline bool agrees(const Figure& readme, double source) {
  char a[64], b[64];
  std::snprintf(a, sizeof a, "%.*f", readme.decimals, readme.value);
  std::snprintf(b, sizeof b, "%.*f", readme.decimals, source + (source >= 0 ? 1e-9 : -1e-9));  // 114.5 -> 115
  return std::string(a) == b;
}


inline std::string unquote(const std::string& cell) {
  const auto a = cell.find('`'), b = cell.rfind('`');
  return a != std::string::npos && b > a ? cell.substr(a + 1, b - a - 1) : "";
}

// A README section from its heading ("## Your own plant") to the next "## ",
// its lines joined by spaces (prose wraps anywhere); empty if there is none.
inline std::string readme_section(const std::string& heading) {
  const std::string readme = slurp(kRoot + "/README.md");
  const auto begin = readme.find(heading);
  if (begin == std::string::npos) return "";
  const auto end = readme.find("\n## ", begin + 1);
  std::string s = readme.substr(begin, end - begin);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// The first capture of `pattern` in `text`, or a text naming the pattern
// (so an EXPECT_EQ says which figure is missing).
inline std::string first_match(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return "(no match for " + pattern + ")";
  return m[1];
}

}  // namespace imb::doc_test
