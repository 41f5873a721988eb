#include "sim/markdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace heliadapt::sim {

std::string FormatSignificant(double value, int significant_digits, std::string_view nan_text) {
  if (std::isnan(value)) return std::string(nan_text);
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";
  const int digits = std::clamp(significant_digits, 1, 17);
  char text[64];
  // Round to the significant digits first, so that 9.996 -> 10.0 gets its decimals from 10.
  std::snprintf(text, sizeof text, "%.*e", digits - 1, value);
  const double rounded = std::strtod(text, nullptr);
  const double magnitude = std::abs(rounded);
  if (magnitude >= 1e-3 && magnitude < 1e6) {
    const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    const int decimals = std::max(0, digits - 1 - exponent);
    std::snprintf(text, sizeof text, "%.*f", decimals, rounded);
  }
  return text;
}

std::string EscapeMarkdownCell(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '|' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

MarkdownTable::MarkdownTable(std::vector<std::string> header, std::vector<MarkdownAlign> align)
    : header_(std::move(header)), align_(std::move(align)) {
  HELIADAPT_CHECK(!header_.empty(), "a Markdown table needs at least one column");
  if (align_.empty()) {
    align_.assign(header_.size(), MarkdownAlign::kRight);
    align_[0] = MarkdownAlign::kLeft;
  }
  HELIADAPT_CHECK(align_.size() == header_.size(), "one alignment per Markdown table column");
}

void MarkdownTable::AddRow(std::vector<std::string> cells) {
  HELIADAPT_CHECK(cells.size() == header_.size(),
                  "Markdown table row has " + std::to_string(cells.size()) + " cells, the header " +
                      std::to_string(header_.size()));
  rows_.push_back(std::move(cells));
}

void MarkdownTable::AddRow(std::string label, const std::vector<double>& values,
                           int significant_digits, std::string_view nan_text) {
  std::vector<std::string> cells;
  cells.reserve(values.size() + 1);
  cells.push_back(std::move(label));
  for (double v : values) cells.push_back(FormatSignificant(v, significant_digits, nan_text));
  AddRow(std::move(cells));
}

namespace {

// Display width: UTF-8 continuation bytes do not count (good enough for "–", "µ", "°").
std::size_t Width(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string Pad(const std::string& text, std::size_t width, MarkdownAlign align) {
  const std::size_t gap = width > Width(text) ? width - Width(text) : 0;
  switch (align) {
    case MarkdownAlign::kRight:
      return std::string(gap, ' ') + text;
    case MarkdownAlign::kCenter:
      return std::string(gap / 2, ' ') + text + std::string(gap - gap / 2, ' ');
    case MarkdownAlign::kLeft:
      break;
  }
  return text + std::string(gap, ' ');
}

}  // namespace

std::string MarkdownTable::ToString() const {
  const std::size_t n = header_.size();
  std::vector<std::vector<std::string>> escaped;
  escaped.reserve(rows_.size() + 1);
  escaped.emplace_back();
  for (const auto& c : header_) escaped.back().push_back(EscapeMarkdownCell(c));
  for (const auto& row : rows_) {
    std::vector<std::string> cells;
    for (const auto& c : row) cells.push_back(EscapeMarkdownCell(c));
    escaped.push_back(std::move(cells));
  }
  std::vector<std::size_t> width(n, 3);
  for (const auto& row : escaped) {
    for (std::size_t j = 0; j < n; ++j) width[j] = std::max(width[j], Width(row[j]));
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string text = "|";
    for (std::size_t j = 0; j < n; ++j) text += " " + Pad(cells[j], width[j], align_[j]) + " |";
    return text + "\n";
  };
  std::string text = line(escaped[0]);
  text += "|";
  for (std::size_t j = 0; j < n; ++j) {
    const bool left = align_[j] != MarkdownAlign::kRight, right = align_[j] != MarkdownAlign::kLeft;
    // ":---" left, "---:" right, ":---:" centre.
    text += std::string(" ") + (left ? ":" : "-") + std::string(width[j] - 2, '-') +
            (right ? ":" : "-") + " |";
  }
  text += "\n";
  for (std::size_t i = 1; i < escaped.size(); ++i) text += line(escaped[i]);
  return text;
}

std::vector<std::vector<std::string>> ParseMarkdownTable(std::string_view text) {
  std::vector<std::vector<std::string>> rows;
  std::size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.remove_suffix(1);
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
    if (line.empty() || line.front() != '|') continue;
    ++line_number;
    if (line_number == 2) continue;  // the alignment line
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '\\' && i + 1 < line.size()) {
        cell += line[++i];
      } else if (c == '|') {
        const auto first = cell.find_first_not_of(' ');
        const auto last = cell.find_last_not_of(' ');
        cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
        cell.clear();
      } else {
        cell += c;
      }
    }
    rows.push_back(std::move(cells));
  }
  return rows;
}

}  // namespace heliadapt::sim
