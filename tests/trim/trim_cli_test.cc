// `heliadapt trim` end to end: success writes trim.json in the issue-4 format, bad input
// exits 2 naming the key, an infeasible maneuver exits 3 with the report filled in.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

TEST(TrimCli, QuadHoverWritesTrimJson) {
  const std::string folder = MakeTempDir("trim_cli_ok");
  const CliResult result =
      RunCli({"trim", "--config", SourcePath("examples/trim_quad_hover.yaml"), "--out", folder});
  ASSERT_EQ(result.exit_code, 0) << result.err << result.out;
  const auto report = nlohmann::json::parse(ReadText(folder + "/trim.json"));
  EXPECT_EQ(report["ok"], true);
  const auto& point = report["trim"];
  EXPECT_EQ(point["ok"], true);
  EXPECT_LE(point["residual_inf"].get<double>(), 1e-10);
  EXPECT_EQ(point["state"]["names"][0], "e0");
  EXPECT_EQ(point["state"]["values"].size(), point["state"]["names"].size());
  EXPECT_EQ(point["input"]["values"].size(), 4u);
  for (const char* stage : {"stage1", "stage2"}) {
    EXPECT_TRUE(point[stage].contains("iterations")) << stage;
    EXPECT_TRUE(point[stage].contains("residual")) << stage;
    EXPECT_TRUE(point[stage].contains("seconds")) << stage;
  }
  EXPECT_TRUE(point["active_bounds"].is_array());
  std::filesystem::remove_all(folder);
}

TEST(TrimCli, ScheduleWritesPoints) {
  const std::string folder = MakeTempDir("trim_cli_schedule");
  WriteText(folder + "/schedule.yaml",
            "model: {params: mambo}\n"
            "trim:\n"
            "  schedule:\n"
            "    points:\n"
            "      - {kind: hover}\n"
            "      - {kind: straight, forward: {value: 3, unit: ft/s}}\n");
  const CliResult result =
      RunCli({"trim", "--config", folder + "/schedule.yaml", "--out", folder, "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  ASSERT_EQ(report["trim"]["points"].size(), 2u);
  EXPECT_EQ(report["trim"]["points"][1]["ok"], true);
  std::filesystem::remove_all(folder);
}

TEST(TrimCli, BadUnitIsBadInput) {
  const std::string folder = MakeTempDir("trim_cli_bad");
  WriteText(folder + "/bad.yaml",
            "model: {params: mambo}\n"
            "trim:\n"
            "  maneuver:\n"
            "    kind: straight\n"
            "    forward: {value: 3, unit: furlongs}\n");
  const CliResult result = RunCli({"trim", "--config", folder + "/bad.yaml", "--out", folder});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("bad.yaml:5"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("furlongs"), std::string::npos) << result.err;
  const auto report = nlohmann::json::parse(ReadText(folder + "/trim.json"));
  EXPECT_EQ(report["error"]["kind"], "input");
  std::filesystem::remove_all(folder);
}

TEST(TrimCli, AbsurdSpeedAndUndergroundAltitudeAreBadInputNotNumericalFailures) {
  const std::string folder = MakeTempDir("trim_cli_absurd");
  for (const char* maneuver : {"{kind: straight, forward: 1e308}", "{kind: hover, altitude: -10}"}) {
    WriteText(folder + "/bad.yaml", std::string("model: {params: xcell60}\ntrim:\n  maneuver: ") + maneuver + "\n");
    const CliResult result = RunCli({"trim", "--config", folder + "/bad.yaml", "--out", folder});
    EXPECT_EQ(result.exit_code, 2) << maneuver << result.out << result.err;
    EXPECT_NE(result.err.find("bad.yaml:3"), std::string::npos) << result.err;
    // No solver ran: nothing of Ceres or NLopt on the terminal.
    EXPECT_EQ(result.err.find("ceres"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("stage"), std::string::npos) << result.err;
  }
  std::filesystem::remove_all(folder);
}

TEST(TrimCli, MisspeltKeyIsBadInput) {
  const std::string folder = MakeTempDir("trim_cli_key");
  WriteText(folder + "/bad.yaml",
            "model: {params: mambo}\ntrim:\n  maneuver: {kind: hover, heding: 0}\n");
  const CliResult result = RunCli({"trim", "--config", folder + "/bad.yaml", "--out", folder});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("heding"), std::string::npos) << result.err;
  std::filesystem::remove_all(folder);
}

TEST(TrimCli, MamboAt2_3xMassExitsThreeNamingResidualAndLimit) {
  const std::string folder = MakeTempDir("trim_cli_infeasible");
  const CliResult result =
      RunCli({"trim", "--config", SourcePath("examples/trim_quad_mass_2.3.yaml"), "--out", folder});
  EXPECT_EQ(result.exit_code, 3) << result.err << result.out;
  const std::string text = result.err + result.out;
  EXPECT_NE(text.find("w_dot"), std::string::npos) << text;
  EXPECT_NE(text.find("upper bound 500"), std::string::npos) << text;
  const auto report = nlohmann::json::parse(ReadText(folder + "/trim.json"));
  EXPECT_EQ(report["ok"], false);
  EXPECT_EQ(report["error"]["kind"], "numerical");
  EXPECT_EQ(report["trim"]["ok"], false);  // the partial result is in the report
  EXPECT_GT(report["trim"]["residual_inf"].get<double>(), 0.1);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace heliadapt::testing
