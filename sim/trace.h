#pragma once
// A table of time series with named, united columns; written as CSV (whole or not at all).

#include <filesystem>
#include <string>
#include <vector>

namespace heliadapt::sim {

class TraceTable {
 public:
  /// Declares a column; returns its index.
  int AddColumn(std::string name, std::string unit);
  /// Starts a new row (all columns NaN) and returns it for filling.
  std::vector<double>& NewRow();
  void Reserve(std::size_t rows) { rows_.reserve(rows); }

  std::size_t num_rows() const { return rows_.size(); }
  std::size_t num_columns() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& units() const { return units_; }
  int Find(const std::string& name) const;
  double at(std::size_t row, int column) const { return rows_[row][column]; }
  /// One whole column.
  std::vector<double> Column(int column) const;

  /// CSV with a header line "name [unit],..."; numbers with 10 significant digits, values
  /// that are not finite as nan, inf or -inf (a cell never left empty).
  std::string ToCsv() const;
  void WriteCsv(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> names_, units_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace heliadapt::sim
