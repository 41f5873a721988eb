// `heliadapt margins` end to end, and the controller realization of a gain file closed around
// the design's linear model (design/controller_realization.h).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "design/bezout.h"
#include "design/controller_realization.h"
#include "design/gain_file.h"
#include "design/margins.h"
#include "tests/support/cli_runner.h"

namespace heliadapt::design {
namespace {

using heliadapt::testing::MakeTempDir;
using heliadapt::testing::ReadText;
using heliadapt::testing::RunCli;
using heliadapt::testing::SourcePath;
using heliadapt::testing::WriteText;

const nlohmann::json* Channel(const nlohmann::json& loop, const std::string& name) {
  for (const auto& c : loop["channels"])
    if (c["channel"] == name) return &c;
  return nullptr;
}

// The figures issue 16 measured independently from the gain file of this example (loop broken
// at the plant input, the others closed): roll cyclic +1.2 dB and 9.9 deg, pitch cyclic +2.1 dB
// and 21 deg, pedal 21 deg; all five inputs at once a balanced disk margin of +-4.3 deg and
// [0.93, 1.08] in gain. Tolerances are the rounding of those figures. The all-at-once figure is
// the unstructured bound 1 / ||S - I/2||_inf (one full complex perturbation across the five
// inputs); independent factors per input (the structured multiloop margin, mu) tolerate more:
// alpha = 0.124 (+-7.1 deg, [0.88, 1.13]), both mu bounds agreeing to 1e-6.
TEST(MarginsCli, FixedPolePlacementHoverReproducesTheIssueFigures) {
  const std::string out = MakeTempDir("margins_fixed_pp_hover");
  const auto result = RunCli({"margins", "--config", SourcePath("examples/design_fixed_pp_hover.yaml"), "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/margins.txt"));
  const nlohmann::json report = nlohmann::json::parse(ReadText(out + "/margins.json"));
  ASSERT_TRUE(report["ok"].get<bool>());
  const nlohmann::json& margins = report["margins"];
  ASSERT_EQ(margins["termination"], "ok");
  const nlohmann::json& input = margins["plant_input"];
  const nlohmann::json* roll = Channel(input, "U_rcyc");
  const nlohmann::json* pitch = Channel(input, "U_pcyc");
  const nlohmann::json* pedal = Channel(input, "U_ped");
  ASSERT_TRUE(roll && pitch && pedal);
  EXPECT_NEAR((*roll)["gain_margin_upper_db"].get<double>(), 1.2, 0.05);
  EXPECT_NEAR(std::abs((*roll)["phase_margin_deg"].get<double>()), 9.9, 0.05);
  EXPECT_NEAR((*pitch)["gain_margin_upper_db"].get<double>(), 2.1, 0.05);
  EXPECT_NEAR(std::abs((*pitch)["phase_margin_deg"].get<double>()), 21.0, 0.5);
  EXPECT_NEAR(std::abs((*pedal)["phase_margin_deg"].get<double>()), 21.0, 0.5);
  const nlohmann::json& unstructured = input["multiloop"]["unstructured"];
  EXPECT_NEAR(unstructured["phase_deg"].get<double>(), 4.3, 0.05);
  EXPECT_NEAR(unstructured["gain_min"].get<double>(), 0.93, 0.005);
  EXPECT_NEAR(unstructured["gain_max"].get<double>(), 1.08, 0.005);
  const nlohmann::json& multiloop = input["multiloop"];
  EXPECT_NEAR(multiloop["guaranteed"]["alpha"].get<double>(), 0.124, 0.0005);
  EXPECT_NEAR(multiloop["alpha_upper_bound"].get<double>(), multiloop["guaranteed"]["alpha"].get<double>(), 1e-6);
  EXPECT_FALSE(margins["targets"]["disk_alpha"]["met"].get<bool>());
  EXPECT_TRUE(margins.contains("plant_output"));
}

// A gain file's controller, realized and closed around the design's linear model (both from
// the files `heliadapt design` writes), has the closed-loop poles the design requested: every
// root of r_q 2m times, the roots of r_m and the cancelled transmission zeros (compared as
// sums, which are exact for clustered poles, and pole by pole to the scatter of 2m-fold roots).
TEST(MarginsCli, RealizedGainFileClosesTheRequestedPoles) {
  const std::string out = MakeTempDir("margins_realization");
  const auto result = RunCli({"design", "--config", SourcePath("examples/design_fixed_pp_hover.yaml"), "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
  const nlohmann::json report = nlohmann::json::parse(ReadText(out + "/design.json"));
  const GainFile file = LoadGainFile(out + "/gains_fixed_pp_hover.json");
  auto matrix = [](const nlohmann::json& j) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
    for (std::size_t i = 0; i < j.size(); ++i)
      for (std::size_t k = 0; k < j[i].size(); ++k) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j[i][k];
    return m;
  };
  const nlohmann::json& lm = report["linear_model"];
  linearize::LinearModel model;
  model.A = matrix(lm["A"]);
  model.B = matrix(lm["B"]);
  model.C = matrix(lm["C"]);
  model.D = Eigen::MatrixXd::Zero(model.C.rows(), model.B.cols());
  model.states = file.points[0].states;
  model.inputs = file.points[0].inputs;
  model.outputs = file.points[0].Find("T")->cols;
  const DesignedLoop loop = RealizeDesignedLoop(model, file.kind, file.controller, file.points[0], "gains");
  EXPECT_FALSE(loop.reads_states);
  const int m = model.num_inputs(), q = file.controller["nu"].get<int>() - 1;
  EXPECT_EQ(loop.controller.num_states(), 2 * m * q + 3);  // filters and W_c = diag(1, 1, 1/(s+1) x 3)
  // Closed loop u = K y: [A + B D_k C, B C_k; B_k C, A_k].
  const linearize::LinearModel& P = loop.plant;
  const linearize::LinearModel& K = loop.controller;
  const int n = P.num_states(), nk = K.num_states();
  Eigen::MatrixXd A(n + nk, n + nk);
  A << P.A + P.B * K.D * P.C, P.B * K.C, K.B * P.C, K.A;
  const Eigen::VectorXcd poles = A.eigenvalues();
  Eigen::VectorXcd requested(static_cast<Eigen::Index>(report["poles_requested"].size()));
  for (Eigen::Index i = 0; i < requested.size(); ++i)
    requested[i] = {report["poles_requested"][i][0].get<double>(), report["poles_requested"][i][1].get<double>()};
  ASSERT_EQ(poles.size(), requested.size());
  EXPECT_NEAR(std::abs(poles.sum() - requested.sum()), 0.0, 1e-6 * requested.cwiseAbs().sum());
  const Eigen::VectorXcd matched = MatchPoles(requested, poles);
  for (Eigen::Index i = 0; i < requested.size(); ++i)
    EXPECT_LT(std::abs(matched[i] - requested[i]), 0.05 * std::max(1.0, std::abs(requested[i]))) << requested[i];
}

TEST(MarginsCli, BadOptionIsInputErrorAndFailedDesignExitsThree) {
  const std::string out = MakeTempDir("margins_errors");
  const std::string example = ReadText(SourcePath("examples/design_fixed_pp_hover.yaml"));
  WriteText(out + "/typo.yaml", example + "margins: {points_per_decad: 10}\n");
  const auto typo = RunCli({"margins", "--config", out + "/typo.yaml", "--out", out + "/typo"});
  EXPECT_EQ(typo.exit_code, 2) << typo.out << typo.err;
  WriteText(out + "/range.yaml", example + "margins: {points_per_decade: 1}\n");
  EXPECT_EQ(RunCli({"margins", "--config", out + "/range.yaml", "--out", out + "/range"}).exit_code, 2);
  // nu = 1 cannot solve eq. 23 for this plant: the design fails, reported with exit 3.
  std::string failing = example;
  failing.replace(failing.find("nu: 5"), 5, "nu: 1");
  WriteText(out + "/nu1.yaml", failing);
  const auto failed = RunCli({"margins", "--config", out + "/nu1.yaml", "--out", out + "/nu1"});
  EXPECT_EQ(failed.exit_code, 3) << failed.out << failed.err;
  const nlohmann::json report = nlohmann::json::parse(ReadText(out + "/nu1/margins.json"));
  EXPECT_FALSE(report["design_ok"].get<bool>());
}

}  // namespace
}  // namespace heliadapt::design
