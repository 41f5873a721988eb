// The MRAC family of seeds 002-004 through `heliadapt compare` on the shipped scenarios, against
// the independent test-local loops of tests/adapt (which fly the same laws without the scenario
// library), and the laws' assumptions refused with exit 2 on plants they do not hold for.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

nlohmann::json Compare(const std::string& example, const std::string& out) {
  const CliResult r = RunCli({"compare", "--config", SourcePath("examples/" + example), "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return nlohmann::json::parse(ReadText(out + "/compare.json"));
}

double ModelError(const nlohmann::json& report, const std::string& controller, const std::string& output) {
  const auto& c = report["controllers"][controller];
  EXPECT_EQ(c["diverged"], false) << controller;
  return c["metrics"][output]["rms_model_error"].get<double>();
}

// The largest value of one column of a trace.
double ColumnMax(const std::string& csv, const std::string& column) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  const auto at = std::find(header.begin(), header.end(), column);
  EXPECT_NE(at, header.end()) << column << " in " << csv;
  const auto index = static_cast<std::size_t>(at - header.begin());
  double best = -INFINITY;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (std::size_t k = 0; k <= index && std::getline(ls, cell, ','); ++k) {
    }
    best = std::max(best, std::stod(cell));
  }
  return best;
}

// Seed 004 Table 4 at rate 10 through the scenario library: the same figures as the test-local
// loop of tests/adapt/cmrac_rov.h (CmracRovTest prints psi_e rms 0.1172 / 0.1871 deg and d_e
// rms 0.1136 / 0.00287 m for MRAC / CMRAC), so the channels, sub-models and plumbing add nothing.
TEST(MracFamilyCli, RovHeadingAndDepthMatchTheIndependentLoop) {
  const std::string out = MakeTempDir("e2e_rov");
  const auto report = Compare("rov_mrac_vs_cmrac.yaml", out);
  EXPECT_NEAR(ModelError(report, "mrac", "psi") * kDeg, 0.1172, 0.0005);
  EXPECT_NEAR(ModelError(report, "cmrac", "psi") * kDeg, 0.1871, 0.0005);
  EXPECT_NEAR(ModelError(report, "mrac", "depth"), 0.1136, 0.0005);
  EXPECT_NEAR(ModelError(report, "cmrac", "depth"), 0.00287, 0.00002);
  // Depth: CMRAC's error is 40x smaller (the paper: 115x); heading: not reproduced (the paper
  // has CMRAC 17x smaller; docs/mrac_family.md explains why).
  const auto& claims = report["claims"];
  ASSERT_EQ(claims.size(), 2u);
  EXPECT_EQ(claims[0]["verdict"], "holds");
  EXPECT_EQ(claims[1]["verdict"], "does_not_hold");
  fs::remove_all(out);
}

// Seed 003 4.4.2 (linear part of Hsu and Costa's case 3): VS-MRAC follows its reference model
// to the sampled relay's residual; the parasitic pole makes it chatter with a larger residual;
// the integral MRAC on the same regressor is two orders of magnitude slower to converge.
TEST(MracFamilyCli, VsMracSlidesAndChattersWithTheParasiticPole) {
  const std::string ideal_out = MakeTempDir("e2e_vs_ideal");
  const std::string parasitic_out = MakeTempDir("e2e_vs_parasitic");
  const auto ideal = Compare("vs_mrac_hsu_ideal.yaml", ideal_out);
  const auto parasitic = Compare("vs_mrac_hsu_parasitic.yaml", parasitic_out);
  const double e_ideal = ModelError(ideal, "vs_mrac", "y"), e_parasitic = ModelError(parasitic, "vs_mrac", "y");
  EXPECT_LT(e_ideal, 0.005);  // measured 0.00258 against r = +-6
  EXPECT_GT(e_parasitic, 1.5 * e_ideal);  // measured 0.00539
  EXPECT_LT(e_parasitic, 0.05);
  EXPECT_GT(ModelError(ideal, "integral_mrac", "y"), 30.0 * e_ideal);  // measured 0.334
  fs::remove_all(ideal_out);
  fs::remove_all(parasitic_out);
}

// Seed 002 9.4.1: the resonant actuator the design does not know; SSC's averaging filter
// alleviates the relay's chattering, with the test-local loop's figures (tests/adapt:
// e rms 0.1157 relay, 0.0197 SSC over [5, 10] s).
TEST(MracFamilyCli, SmoothSlidingAlleviatesTheResonantActuatorsChattering) {
  const std::string out = MakeTempDir("e2e_ssc");
  const auto report = Compare("smooth_sliding_resonant_actuator.yaml", out);
  auto settled = [&](const char* name) {
    return report["controllers"][name]["phases"][0]["metrics"]["y"]["rms_model_error"].get<double>();
  };
  EXPECT_NEAR(settled("vs_mrac"), 0.1157, 0.002);
  EXPECT_NEAR(settled("ssc"), 0.0197, 0.0005);
  fs::remove_all(out);
}

// Seed 003 7.3: B-MRAC's parameters stay inside the projection sphere M_theta = 3 at every
// gamma; the relay limit (UVC) tracks its reference model best; a larger gamma tracks better in
// the slow channel x2.
TEST(MracFamilyCli, BinaryMracKeepsItsParametersOnTheSphere) {
  const std::string out = MakeTempDir("e2e_bmrac");
  const auto report = Compare("b_mrac_visual_servo.yaml", out);
  for (const char* name : {"b_mrac_5", "b_mrac_20", "b_mrac_100"}) {
    const std::string trace = report["controllers"][name]["trace_file"].get<std::string>();
    EXPECT_LE(ColumnMax(trace, "theta_norm [1]"), 3.0 + 1e-9) << name;
  }
  const double uvc = ModelError(report, "uvc", "x2");
  EXPECT_LT(uvc, ModelError(report, "b_mrac_100", "x2"));
  EXPECT_LT(ModelError(report, "b_mrac_100", "x2"), ModelError(report, "b_mrac_20", "x2"));
  EXPECT_LT(ModelError(report, "b_mrac_20", "x2"), ModelError(report, "b_mrac_5", "x2"));
  fs::remove_all(out);
}

// A law whose assumptions fail on the model is refused before anything flies, with the entry
// and the assumption named.
TEST(MracFamilyCli, RefusesPlantsWhereTheAssumptionsFail) {
  const std::string dir = MakeTempDir("e2e_mrac_refuse");
  const std::string base = ReadText(SourcePath("examples/vs_mrac_hsu_ideal.yaml"));
  auto run = [&](const std::string& text) {
    WriteText(dir + "/c.yaml", text);
    return RunCli({"compare", "--config", dir + "/c.yaml", "--out", dir + "/out"});
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  // Non-minimum-phase plant: (s - 6) / (s^2 + 2 s - 1).
  const CliResult nmp = run(replaced("num: [1, 6]", "num: [1, -6]"));
  EXPECT_EQ(nmp.exit_code, 2) << nmp.err;
  EXPECT_NE(nmp.err.find("controllers.vs_mrac"), std::string::npos) << nmp.err;
  EXPECT_NE(nmp.err.find("minimum phase"), std::string::npos) << nmp.err;
  // A reference model of the wrong relative degree for the plant's (1).
  const CliResult degree = run(replaced("reference: [{num: [1], den: [1, 2]}]\n    adaptation: {nominal",
                                        "reference: [{num: [1], den: [1, 3, 2]}]\n    adaptation: {nominal"));
  EXPECT_EQ(degree.exit_code, 2) << degree.err;
  EXPECT_NE(degree.err.find("relative degree"), std::string::npos) << degree.err;
  // A channel naming a state the linear model does not have.
  const CliResult channel = run(replaced("  vs_mrac:\n    reference:", "  vs_mrac:\n    states: [x9]\n    reference:"));
  EXPECT_EQ(channel.exit_code, 2) << channel.err;
  EXPECT_NE(channel.err.find("'x9'"), std::string::npos) << channel.err;
  // A law without its reference model.
  const CliResult missing = run(replaced("  vs_mrac:\n    reference: [{num: [1], den: [1, 2]}]\n", "  vs_mrac:\n"));
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("reference"), std::string::npos) << missing.err;
  // The command's report says why; nothing was flown.
  const auto report = nlohmann::json::parse(ReadText(dir + "/out/compare.json"));
  EXPECT_EQ(report["ok"], false);
  EXPECT_FALSE(fs::exists(dir + "/out/report.md"));
  EXPECT_FALSE(fs::exists(dir + "/out/traces"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace heliadapt::testing
