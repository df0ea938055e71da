// The blob tools' CSV reader on hostile input: a first line is a header only
// when it names the expected columns; everything else must be finite float32
// numbers; empty and header-only inputs are errors; errors name the line.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "tools/blob/csv_input.hpp"

namespace {

// The cart-pole's network inputs.
const std::vector<std::string>& names() {
  static const std::vector<std::string> n = imb::network_input_columns({"x", "x_dot", "theta", "theta_dot"});
  return n;
}

imb::CsvTable read(const std::string& text, int min_columns = 4) {
  std::istringstream in(text);
  return imb::read_csv(in, "in.csv", names(), min_columns);
}

// The error message of reading `text`, or "" if it was accepted.
std::string error_of(const std::string& text, int min_columns = 4) {
  try {
    read(text, min_columns);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

TEST(CsvInput, TheExpectedHeaderIsRecognisedAndKept) {
  const auto t = read("x,x_dot,theta,theta_dot\n1,2,3,4\n");
  EXPECT_EQ(t.header, (std::vector<std::string>{"x", "x_dot", "theta", "theta_dot"}));
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0], (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(t.row_lines, std::vector<int>{2});
  const auto ve = read("x, x_dot ,theta,theta_dot,action\r\n1,2,3,4,5\r\n", 5);
  EXPECT_EQ(ve.header.size(), 5u);
}

TEST(CsvInput, AHeaderlessTableIsAllData) {
  const auto t = read("# states\n\n0.5,0,0,0\n  -1 , +2, 3e-3, 4\n");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_TRUE(t.header.empty());
  EXPECT_EQ(t.rows[0][0], 0.5f);
  EXPECT_EQ(t.rows[1], (std::vector<float>{-1, 2, 3e-3f, 4}));
  EXPECT_EQ(t.row_lines, (std::vector<int>{3, 4}));
}

TEST(CsvInput, ABadFirstRowIsRefusedNotTakenForAHeader) {
  const struct {
    const char* text;
    const char* problem;
  } cases[] = {
      {"nan,0,0,0\n1,1,1,1\n", "line 1: bad value 'nan' for column 1: expected a finite number"},
      {"inf,0,0,0\n1,1,1,1\n", "line 1: bad value 'inf' for column 1"},
      {"0,,0,0\n1,1,1,1\n", "line 1: bad value '' for column 2"},
      {"1e39,0,0,0\n1,1,1,1\n", "line 1: bad value '1e39' for column 1: expected a finite number in the "
                                "range of a float"},
      {"0;0;0;0\n1,1,1,1\n",
       "line 1: bad value '0;0;0;0' for column 1: expected a finite number in the range of a float (cells are "
       "separated by ',', not ';')"},
      {"X,x_dot,theta,theta_dot\n1,1,1,1\n", "line 1: bad value 'X' for column 1"},
      {"x,theta,x_dot,theta_dot\n1,1,1,1\n", "line 1: bad value 'x' for column 1"},
      {"time,x,x_dot,theta,theta_dot\n0,1,1,1,1\n", "line 1: bad value 'time' for column 1"},
      // the one numeric parser: one leading '+' at most; a cell's bytes are escaped in the error
      {"+-1,0,0,0\n1,1,1,1\n", "line 1: bad value '+-1' for column 1"},
      {"\x1b[2J,0,0,0\n1,1,1,1\n", "line 1: bad value '\\x1B[2J' for column 1"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_TRUE(contains(e, std::string("in.csv ") + c.problem)) << c.text << " -> " << e;
    EXPECT_TRUE(contains(e, "a header line must name the columns x,x_dot,theta,theta_dot")) << e;
  }
}

TEST(CsvInput, ByteOrderMarkIsIgnored) {
  const auto t = read("\xEF\xBB\xBF" "0.5,0,0,0\n");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][0], 0.5f);
  EXPECT_EQ(read("\xEF\xBB\xBFx,x_dot,theta,theta_dot\n1,2,3,4\n").header.size(), 4u);
  // Only at the very start: elsewhere it is a bad cell.
  EXPECT_TRUE(contains(error_of("0,0,0,0\n\xEF\xBB\xBF" "1,1,1,1\n"),
                       "line 2: bad value '\\xEF\\xBB\\xBF1' for column 1"));
}

TEST(CsvInput, EmptyAndHeaderOnlyInputsAreErrors) {
  EXPECT_TRUE(contains(error_of(""), "in.csv: no data rows"));
  EXPECT_TRUE(contains(error_of("# nothing\n\n   \n"), "in.csv: no data rows"));
  EXPECT_TRUE(contains(error_of("x,x_dot,theta,theta_dot\n"), "in.csv: only a header, no data rows"));
  EXPECT_TRUE(contains(error_of("x,x_dot,theta,theta_dot\n# later\n"), "only a header"));
}

TEST(CsvInput, ValuesMustBeFiniteFloat32AnywhereAndLinesAreNamed) {
  EXPECT_TRUE(contains(error_of("0,0,0,0\n0,0,0,0\n\n0,-1e39,0,0\n"), "in.csv line 4: bad value '-1e39' for column 2"));
  EXPECT_TRUE(contains(error_of("0,0,0,0\nx,x_dot,theta,theta_dot\n"), "line 2: bad value 'x' for column 1"));
  EXPECT_TRUE(contains(error_of("0,0,0,0\n0,0,0,0,\n"), "line 2: bad value '' for column 5"));
  const auto big = read("3.4e38,-3.4e38,0,0\n");
  EXPECT_EQ(big.rows[0][0], 3.4e38f);
}

TEST(CsvInput, WidthsAreCheckedAgainstTheMinimumAndTheHeader) {
  EXPECT_TRUE(contains(error_of("0,0,0\n"), "line 1: has 3 values, expected 4"));
  EXPECT_TRUE(contains(error_of("x,x_dot\n0,0\n"), "line 1: has 2 values, expected 4"));
  EXPECT_TRUE(contains(error_of("x,x_dot,theta,theta_dot\n0,0,0,0,0\n"), "line 2: has 5 values, the header names 4"));
  EXPECT_TRUE(contains(error_of("0,0,0,0\n0,0,0,0,0\n"), "line 2: has 5 values, earlier rows have 4"));
  // min_columns 0 (quantize --calibration): a prefix of the names is a header.
  EXPECT_EQ(read("x,x_dot\n1,2\n", 0).columns, 2);
}

}  // namespace
