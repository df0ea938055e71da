#pragma once
// Reads rows of numbers from CSV text: one row a line, comma-separated, blank
// lines and '#' comments skipped, a leading UTF-8 byte order mark ignored.
// The first line may be a header, but only one that names the columns as the
// caller expects (a plant's channel names): anything else that is not
// numbers is refused, so a bad first data row can never pass for a header.
// Every value must be a finite float32. A bad row is an error that names its
// line number; an input without data rows is an error too.
#include <istream>
#include <string>
#include <vector>

namespace imb {

struct CsvTable {
  std::vector<std::string> header;        // empty when the input had none
  std::vector<std::vector<float>> rows;   // every row has `columns` values
  std::vector<int> row_lines;             // line number of each row, for messages
  int columns = 0;
};

// `column_names`: the names a header may give, in order; a header is the
// first `n` of them (n = its cell count). `min_columns`: each row must have at
// least this many values (0: any, but all rows must agree). Throws
// std::runtime_error "<source> line N: <problem>" or "<source>: no data rows".
CsvTable read_csv(std::istream& in, const std::string& source, const std::vector<std::string>& column_names,
                  int min_columns = 0);
CsvTable read_csv_file(const std::string& path, const std::vector<std::string>& column_names,
                       int min_columns = 0);  // "-" = stdin

// A plant's network input columns: its state channels (the profile's names),
// then the action (VE only).
std::vector<std::string> network_input_columns(const std::vector<std::string>& state_names);

}  // namespace imb
