// Golden closed-loop traces (regressions): the shipped scenarios are run through `compare` and
// every trace column, sampled once a second, is held against a stored copy in tests/e2e/golden/.
// A change in a model, a design, an adaptive law or the integrator that moves any signal by
// more than 1e-6 of its column's scale fails here, naming the file, column and time.
// After an intended change, regenerate with
//   HELIADAPT_UPDATE_GOLDEN=1 build/release/tests/e2e/golden_trace_cli_test
// and say in the commit why the traces moved.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

namespace fs = std::filesystem;

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// Rows whose time is a whole second (the traces are written every 0.05 s).
Table ReadSampled(const std::string& path, bool every_row) {
  Table table;
  std::stringstream in(ReadText(path));
  std::string line;
  std::getline(in, line);
  table.columns = SplitCsvLine(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    for (const std::string& cell : SplitCsvLine(line)) row.push_back(cell.empty() ? NAN : std::stod(cell));
    const double t = row.front();
    if (every_row || std::abs(t - std::round(t)) < 1e-9) table.rows.push_back(row);
  }
  return table;
}

std::string ToCsv(const Table& table) {
  std::ostringstream out;
  out.precision(12);
  for (std::size_t j = 0; j < table.columns.size(); ++j) out << (j ? "," : "") << table.columns[j];
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t j = 0; j < row.size(); ++j) out << (j ? "," : "") << row[j];
    out << "\n";
  }
  return out.str();
}

void CheckAgainstGolden(const std::string& trace_path, const std::string& golden_name) {
  const std::string golden_path = SourcePath("tests/e2e/golden/" + golden_name);
  const Table now = ReadSampled(trace_path, false);
  ASSERT_GT(now.rows.size(), 10u) << trace_path;
  if (std::getenv("HELIADAPT_UPDATE_GOLDEN") != nullptr) {
    WriteText(golden_path, ToCsv(now));
    GTEST_SKIP() << "rewrote " << golden_path;
  }
  ASSERT_TRUE(fs::exists(golden_path)) << golden_path << " is missing (HELIADAPT_UPDATE_GOLDEN=1 writes it)";
  const Table golden = ReadSampled(golden_path, true);
  ASSERT_EQ(now.columns, golden.columns) << golden_name << ": the trace's columns changed";
  ASSERT_EQ(now.rows.size(), golden.rows.size()) << golden_name << ": the trace's length changed";
  int reported = 0;
  for (std::size_t j = 0; j < golden.columns.size(); ++j) {
    double scale = 1.0;
    for (const auto& row : golden.rows) {
      if (std::isfinite(row[j])) scale = std::max(scale, std::abs(row[j]));
    }
    for (std::size_t i = 0; i < golden.rows.size(); ++i) {
      const double a = now.rows[i][j], b = golden.rows[i][j];
      const bool same = (std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= 1e-6 * scale;
      if (!same && reported++ < 5) {
        ADD_FAILURE() << golden_name << ": column '" << golden.columns[j] << "' at t = " << golden.rows[i][0]
                      << " s is " << a << ", golden " << b << " (tolerance " << 1e-6 * scale << ")";
      }
    }
  }
}

struct GoldenCase {
  const char* example;                   ///< examples/<example>.yaml
  std::vector<const char*> controllers;  ///< traces held against golden copies
  int exit_code;                         ///< compare's exit code (3 when a controller diverges)
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.example; }

class GoldenTrace : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(GoldenTrace, MatchesTheStoredTraces) {
  const GoldenCase& c = GetParam();
  const std::string out = MakeTempDir(std::string("golden_") + c.example);
  const CliResult r = RunCli({"compare", "--config", SourcePath(std::string("examples/") + c.example + ".yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, c.exit_code) << r.err;
  for (const char* name : c.controllers) {
    CheckAgainstGolden(out + "/traces/" + name + ".csv", std::string(c.example) + "_" + name + ".csv");
  }
  fs::remove_all(out);
}

// Task 1 (full state, longitudinal), task 3 and task 4 (partial state, plant with servos and
// the servo lead), the quadrotor at 1.5 x mass (seed 000's laws; the pole placements diverge
// there, which compare reports with exit 3).
INSTANTIATE_TEST_SUITE_P(
    Scenarios, GoldenTrace,
    ::testing::Values(GoldenCase{"task1_forward_steps_20pct", {"full_state_adaptive", "lq", "di"}, 0},
                      GoldenCase{"task3_vertical_steps_20pct", {"adaptive", "fixed_pp"}, 0},
                      GoldenCase{"task4_turn_20pct", {"adaptive", "fixed_pp"}, 0},
                      GoldenCase{"quad_mass_1.5", {"cascade", "mit_mrac", "spr_mrac", "modified_mrac"}, 3}),
    [](const ::testing::TestParamInfo<GoldenCase>& info) {
      std::string name = info.param.example;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

}  // namespace
}  // namespace heliadapt::testing
