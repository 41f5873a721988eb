#include "sim/markdown.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace heliadapt::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(MarkdownTest, SignificantDigits) {
  EXPECT_EQ(FormatSignificant(0.012345), "0.0123");
  EXPECT_EQ(FormatSignificant(12.345), "12.3");
  EXPECT_EQ(FormatSignificant(-12.355, 4), "-12.36");
  EXPECT_EQ(FormatSignificant(12345.0), "12300");
  EXPECT_EQ(FormatSignificant(9.996), "10.0");
  EXPECT_EQ(FormatSignificant(1.0, 3), "1.00");
  EXPECT_EQ(FormatSignificant(1.5e-5), "1.50e-05");
  EXPECT_EQ(FormatSignificant(2.5e7, 2), "2.5e+07");
  EXPECT_EQ(FormatSignificant(999999.6), "1.00e+06");
  EXPECT_EQ(FormatSignificant(0.0), "0");
  EXPECT_EQ(FormatSignificant(-0.0), "0");
  EXPECT_EQ(FormatSignificant(kNaN), "n/a");
  EXPECT_EQ(FormatSignificant(kNaN, 3, "\u2013"), "\u2013");
  EXPECT_EQ(FormatSignificant(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(MarkdownTest, EscapesPipesBackslashesAndLineBreaks) {
  EXPECT_EQ(EscapeMarkdownCell("a|b"), "a\\|b");
  EXPECT_EQ(EscapeMarkdownCell("C:\\x"), "C:\\\\x");
  EXPECT_EQ(EscapeMarkdownCell("two\nlines"), "two lines");
}

TEST(MarkdownTest, TableRoundTripsItsCells) {
  MarkdownTable table(
      {"controller", "rms |e| [ft/s]", "overshoot [%]", "note"},
      {MarkdownAlign::kLeft, MarkdownAlign::kRight, MarkdownAlign::kRight, MarkdownAlign::kCenter});
  table.AddRow({"adaptive", "0.123", "4.5", "a\\b | c"});
  table.AddRow({"lq", "", "n/a", "\u00b5s, \u2013"});
  table.AddRow("di", {0.0456789, kNaN, 12.0}, 3);
  ASSERT_EQ(table.num_rows(), 3u);
  const std::string text = table.ToString();
  const auto cells = ParseMarkdownTable(text);
  const std::vector<std::vector<std::string>> expected = {
      {"controller", "rms |e| [ft/s]", "overshoot [%]", "note"},
      {"adaptive", "0.123", "4.5", "a\\b | c"},
      {"lq", "", "n/a", "\u00b5s, \u2013"},
      {"di", "0.0457", "n/a", "12.0"}};
  EXPECT_EQ(cells, expected) << text;
}

TEST(MarkdownTest, AlignmentLineAndEqualColumnCounts) {
  MarkdownTable table({"a", "b", "c"},
                      {MarkdownAlign::kLeft, MarkdownAlign::kRight, MarkdownAlign::kCenter});
  table.AddRow({"x|y", "1", "2"});
  const std::string text = table.ToString();
  const std::string second =
      text.substr(text.find('\n') + 1, text.find('\n', text.find('\n') + 1) - text.find('\n') - 1);
  EXPECT_EQ(second, "| :--- | --: | :-: |") << text;  // the escaped "x\\|y" is 4 wide
  // Every line has four unescaped pipes, and all lines have the same width (padding).
  std::size_t start = 0, width = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    int pipes = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '\\')
        ++i;
      else if (line[i] == '|')
        ++pipes;
    }
    EXPECT_EQ(pipes, 4) << line;
    if (width == 0) width = line.size();
    EXPECT_EQ(line.size(), width) << line;
    start = end + 1;
  }
  // Default alignment: first column left, the others right.
  MarkdownTable plain({"name", "value"});
  EXPECT_NE(plain.ToString().find("| :--- | ----: |"), std::string::npos) << plain.ToString();
}

}  // namespace
}  // namespace heliadapt::sim
