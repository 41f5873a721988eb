#pragma once
// Markdown (GitHub-flavoured) tables for the comparison reports (issue 7): a header, one
// alignment per column, cells padded so the plain text also reads as a table. Cell text is
// escaped (`|` -> `\|`, `\` -> `\\`, line breaks -> spaces), so ParseMarkdownTable gives back
// the cells exactly (except line breaks).

#include <string>
#include <string_view>
#include <vector>

namespace heliadapt::sim {

enum class MarkdownAlign { kLeft, kRight, kCenter };

/// `value` with `significant_digits` significant digits: fixed notation for 1e-3 <= |value| <
/// 1e6 ("0.0123", "12.3", "12300"), otherwise scientific ("1.23e-05"); 0 as "0"; NaN as
/// `nan_text`; +-infinity as "inf"/"-inf".
std::string FormatSignificant(double value, int significant_digits = 3,
                              std::string_view nan_text = "n/a");

/// Escapes one cell's text for a table row.
std::string EscapeMarkdownCell(std::string_view text);

class MarkdownTable {
 public:
  /// `align` may be empty (numbers then right-aligned except the first column: kLeft for the
  /// first, kRight for the others) or one entry per column.
  explicit MarkdownTable(std::vector<std::string> header, std::vector<MarkdownAlign> align = {});

  /// One row of text cells; must have one cell per column (HELIADAPT_CHECK).
  void AddRow(std::vector<std::string> cells);
  /// A row label followed by numbers formatted with FormatSignificant.
  void AddRow(std::string label, const std::vector<double>& values, int significant_digits = 3,
              std::string_view nan_text = "n/a");

  std::size_t num_columns() const { return header_.size(); }
  std::size_t num_rows() const { return rows_.size(); }

  /// The table, one line per row, ending in a newline.
  std::string ToString() const;

 private:
  std::vector<std::string> header_;
  std::vector<MarkdownAlign> align_;
  std::vector<std::vector<std::string>> rows_;
};

/// Cells of a table written by MarkdownTable (header first, the alignment line skipped, escapes
/// undone, cells trimmed). For tests and for tools that read reports back.
std::vector<std::vector<std::string>> ParseMarkdownTable(std::string_view text);

}  // namespace heliadapt::sim
