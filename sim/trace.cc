#include "sim/trace.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/atomic_file.h"

namespace heliadapt::sim {

int TraceTable::AddColumn(std::string name, std::string unit) {
  names_.push_back(std::move(name));
  units_.push_back(std::move(unit));
  return static_cast<int>(names_.size()) - 1;
}

std::vector<double>& TraceTable::NewRow() {
  rows_.emplace_back(names_.size(), std::numeric_limits<double>::quiet_NaN());
  return rows_.back();
}

int TraceTable::Find(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> TraceTable::Column(int column) const {
  std::vector<double> values;
  values.reserve(rows_.size());
  for (const auto& row : rows_) values.push_back(row[column]);
  return values;
}

std::string TraceTable::ToCsv() const {
  std::string text;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    text += (i ? "," : "") + names_[i] + " [" + units_[i] + "]";
  }
  text += "\n";
  char number[32];
  for (const auto& row : rows_) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) text += ",";
      if (std::isfinite(row[i])) {
        std::snprintf(number, sizeof number, "%.10g", row[i]);
        text += number;
      } else {
        // Spelled as strtod, NumPy, pandas and MATLAB read them; an empty cell would look like
        // a missing value or shift the columns for some readers.
        text += std::isnan(row[i]) ? "nan" : row[i] > 0 ? "inf" : "-inf";
      }
    }
    text += "\n";
  }
  return text;
}

void TraceTable::WriteCsv(const std::filesystem::path& path) const { WriteFileAtomically(path, ToCsv()); }

}  // namespace heliadapt::sim
