#pragma once
// Reads rows of numbers from CSV text: one row a line, comma-separated, an
// optional non-numeric header line first, blank lines and '#' comments skipped.
// A bad row is an error that names its line number.
#include <istream>
#include <string>
#include <vector>

namespace imb {

struct CsvTable {
  std::vector<std::string> header;        // empty when the input had none
  std::vector<std::vector<float>> rows;   // every row has `columns` values
  int columns = 0;
};

// `min_columns`: each row must have at least this many values (0: any, but all
// rows must agree). Throws std::runtime_error "<source> line N: <problem>".
CsvTable read_csv(std::istream& in, const std::string& source, int min_columns = 0);
CsvTable read_csv_file(const std::string& path, int min_columns = 0);  // "-" = stdin

}  // namespace imb
