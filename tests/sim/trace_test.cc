// CSV traces: every cell holds a value a reader can parse; a value that is not finite is
// written as `nan`, `inf` or `-inf` (what strtod, NumPy, pandas and MATLAB read back), never
// as an empty cell that a reader may take for a missing column.
#include "sim/trace.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace heliadapt::sim {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(TraceTest, NonFiniteValuesAreWrittenExplicitly) {
  TraceTable table;
  table.AddColumn("t", "s");
  table.AddColumn("a", "m");
  table.AddColumn("b", "m/s");
  table.AddColumn("c", "1");
  std::vector<double>& row = table.NewRow();
  row[0] = 0.5;
  row[1] = std::numeric_limits<double>::quiet_NaN();
  row[2] = std::numeric_limits<double>::infinity();
  row[3] = -std::numeric_limits<double>::infinity();
  table.NewRow()[0] = 1.0;  // the other cells keep NewRow's NaN
  const std::vector<std::string> lines = Lines(table.ToCsv());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "t [s],a [m],b [m/s],c [1]");
  EXPECT_EQ(lines[1], "0.5,nan,inf,-inf");
  EXPECT_EQ(lines[2], "1,nan,nan,nan");
  // What the golden-trace reader (std::stod) makes of them.
  EXPECT_TRUE(std::isnan(std::stod("nan")));
  EXPECT_EQ(std::stod("-inf"), -std::numeric_limits<double>::infinity());
}

TEST(TraceTest, FiniteValuesKeepTenSignificantDigits) {
  TraceTable table;
  table.AddColumn("x", "m");
  table.NewRow()[0] = 1.0 / 3.0;
  table.NewRow()[0] = -1.25e-300;
  const std::vector<std::string> lines = Lines(table.ToCsv());
  EXPECT_EQ(lines[1], "0.3333333333");
  EXPECT_EQ(lines[2], "-1.25e-300");
}

}  // namespace
}  // namespace heliadapt::sim
