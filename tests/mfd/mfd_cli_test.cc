// The mfd command through the CLI contract: bad input exits 2 naming the key, a report with the
// issue's keys, named numerical failures with exit 3.
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

nlohmann::json ReadReport(const std::string& dir) { return nlohmann::json::parse(ReadText(dir + "/mfd.json")); }

// An explicit operating point (no trim) keeps these tests quick.
const char* kOperatingPoint = R"(
model: {params: xcell60}
operating_point:
  state: {Omega: 157.1}
  input: {U_col: 0.10, U_thr: 0.5}
linearize:
  reduce: {minimal: {mode: check}}
)";

TEST(MfdCliTest, MisspeltKeyIsBadInput) {
  const std::string dir = MakeTempDir("mfd_cli_key");
  WriteText(dir + "/config.yaml", std::string(kOperatingPoint) + "mfd: {postcompensatr: [p]}\n");
  const CliResult result = RunCli({"mfd", "--config", dir + "/config.yaml", "--out", dir});
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_NE((result.out + result.err).find("postcompensatr"), std::string::npos);
}

TEST(MfdCliTest, UnknownOutputInPostcompensatorIsBadInput) {
  const std::string dir = MakeTempDir("mfd_cli_output");
  WriteText(dir + "/config.yaml", std::string(kOperatingPoint) +
                                      "mfd:\n  postcompensator:\n    - p\n    - {name: z2, terms: {qq: 1.0}}\n");
  const CliResult result = RunCli({"mfd", "--config", dir + "/config.yaml", "--out", dir});
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_NE((result.out + result.err).find("qq"), std::string::npos);
}

TEST(MfdCliTest, MoreOutputsThanInputsWithoutPostcompensatorIsBadInputNamingTheKey) {
  // The default outputs (all measured states that remain, 10 here) outnumber the 5 inputs.
  const std::string dir = MakeTempDir("mfd_cli_square");
  WriteText(dir + "/config.yaml", std::string(kOperatingPoint));
  CliResult result = RunCli({"mfd", "--config", dir + "/config.yaml", "--out", dir});
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_NE(result.err.find("mfd.postcompensator"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("10 outputs for 5 inputs"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("not_square: not_square"), std::string::npos) << result.err;
  nlohmann::json report = ReadReport(dir);
  EXPECT_FALSE(report["ok"].get<bool>());
  EXPECT_EQ(report["error"]["kind"], "input");
  // With an `mfd:` section but no postcompensator the message points into that section.
  WriteText(dir + "/config.yaml", std::string(kOperatingPoint) + "mfd: {precompensator_pole: 2.0}\n");
  result = RunCli({"mfd", "--config", dir + "/config.yaml", "--out", dir});
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_NE(result.err.find("config.yaml:8"), std::string::npos) << result.err;
  // A postcompensator with the wrong number of rows is named too.
  WriteText(dir + "/config.yaml", std::string(kOperatingPoint) + "mfd:\n  postcompensator: [p, q, r]\n");
  result = RunCli({"mfd", "--config", dir + "/config.yaml", "--out", dir});
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_NE(result.err.find("mfd.postcompensator"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("3 rows for 5 inputs"), std::string::npos) << result.err;
}

TEST(MfdCliTest, HoverRatesOnlyIsNotMinimumPhase) {
  const std::string dir = MakeTempDir("mfd_cli_rates");
  const CliResult result =
      RunCli({"mfd", "--config", SourcePath("examples/mfd_hover_rates.yaml"), "--out", dir});
  EXPECT_EQ(result.exit_code, 3) << result.out << result.err;
  const nlohmann::json report = ReadReport(dir);
  EXPECT_EQ(report["error"]["reason"], "non_minimum_phase");
  EXPECT_GE(report["min_zero_real_part_over_box"].get<double>(), -1e-6);
}

TEST(MfdCliTest, HoverBlendedOutputsReportTheIssueKeys) {
  const std::string dir = MakeTempDir("mfd_cli_hover");
  const CliResult result = RunCli({"mfd", "--config", SourcePath("examples/mfd_hover.yaml"), "--out", dir});
  ASSERT_TRUE(result.exit_code == 0 || result.exit_code == 3) << result.out << result.err;
  const nlohmann::json report = ReadReport(dir);
  for (const char* key : {"controllability_indices", "observability_index", "relative_degrees", "Kp", "det_Kp", "Rp",
                          "Zp", "transmission_zeros", "hermite_form_diagonal", "reconstruction_residual",
                          "det_Rp_vs_charpoly_rel_err", "min_zero_real_part_over_box"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  // Measured 4.4e-16 and 2.2e-12 with the orthogonal construction (issue targets 1e-12 and
  // 1e-10; the structure theorem gave 1.9e-15 and 3.6e-10; see docs/mfd.md). The det figure
  // needs the recursion's long double to be wider than double (x86-64, AArch64); where it is
  // not, the same recursion in double measured 1.6e-10.
  EXPECT_LE(report["reconstruction_residual"].get<double>(), 1e-14);
  const double det_bound = std::numeric_limits<long double>::digits > 53 ? 1e-11 : 1e-9;
  EXPECT_LE(report["det_Rp_vs_charpoly_rel_err"].get<double>(), det_bound);
  EXPECT_EQ(report["uncertainty_box"]["corners"].size(), 4u);
  // Rp is a list of m x m coefficient matrices, lowest power first.
  EXPECT_EQ(report["Rp"][0].size(), 5u);
  int sum = 0;
  for (const auto& mu : report["controllability_indices"]) sum += mu.get<int>();
  EXPECT_EQ(sum, static_cast<int>(report["linear_model"]["state_names"].size()));
}

// mfd.construction selects the structure-theorem MFD of method.md step 3 (the default is the
// orthogonal one); the report names it, and an unknown name is bad input.
TEST(MfdCliTest, ConstructionIsSelectableAndReported) {
  const std::string dir = MakeTempDir("mfd_cli_construction");
  std::string config = ReadText(SourcePath("examples/mfd_hover.yaml"));
  const std::size_t at = config.find("\nmfd:\n");
  ASSERT_NE(at, std::string::npos);
  config.insert(at + 6, "  construction: structure_theorem\n");
  WriteText(dir + "/config.yaml", config);
  const CliResult result = RunCli({"mfd", "--config", dir + "/config.yaml", "--out", dir});
  ASSERT_TRUE(result.exit_code == 0 || result.exit_code == 3) << result.out << result.err;
  const nlohmann::json report = ReadReport(dir);
  EXPECT_EQ(report["construction"], "structure_theorem");
  // Measured 3.6e-10 (the Krylov basis), against 2.2e-12 for the orthogonal construction.
  EXPECT_GT(report["det_Rp_vs_charpoly_rel_err"].get<double>(), 1e-11);
  std::string bad = config;
  bad.replace(bad.find("structure_theorem"), 17, "krylov");
  WriteText(dir + "/bad.yaml", bad);
  const CliResult refused = RunCli({"mfd", "--config", dir + "/bad.yaml", "--out", dir + "/bad"});
  EXPECT_EQ(refused.exit_code, 2) << refused.out << refused.err;
  EXPECT_NE((refused.out + refused.err).find("construction"), std::string::npos);
}

}  // namespace
}  // namespace heliadapt::testing
