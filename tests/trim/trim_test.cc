// Known-solution tests of the two-stage trim on the toy rotorcraft (tests/trim/toy_plant.h).
#include "trim/trim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "heli_model/attitude.h"
#include "tests/support/matrix_compare.h"
#include "tests/trim/toy_plant.h"
#include "trim/internal.h"

namespace heliadapt::testing {
namespace {

using trim::Maneuver;
using trim::SolveTrim;
using trim::TrimOptions;
using trim::TrimResult;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(TrimAttitude, PitchUpTiltsBodyXUpward) {
  // Body-to-NED convention: with theta > 0 the body x axis points up (negative NED z), so the
  // gravity component along x_B is -g sin(theta).
  const auto plant = MakeToyPlant();
  double e[4];
  model::EulerToQuaternion(0.0, 0.3, 0.0, e);
  Eigen::VectorXd x = plant.NominalState();
  for (int k = 0; k < 4; ++k) x[k] = e[k];
  Eigen::VectorXd u = Eigen::VectorXd::Zero(5);
  Eigen::VectorXd xdot(15);
  plant.Derivatives(x.data(), u.data(), xdot.data());
  EXPECT_NEAR(xdot[4], -plant.model().params().g * std::sin(0.3), 1e-12);
}

TEST(TrimAttitude, EulerRatesOfAStraightTurn) {
  // A level turn at psi_dot with bank phi: q = psi_dot sin(phi), r = psi_dot cos(phi).
  double rates[3];
  const double phi = 0.3, psi_dot = 0.1;
  trim::internal::EulerRates(phi, 0.0, 0.0, psi_dot * std::sin(phi), psi_dot * std::cos(phi),
                             rates);
  EXPECT_NEAR(rates[0], 0.0, 1e-16);
  EXPECT_NEAR(rates[1], 0.0, 1e-16);
  EXPECT_NEAR(rates[2], psi_dot, 1e-16);
}

TEST(TrimOptionsTest, ValidateNamesTheBadField) {
  TrimOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.residual_tolerance = 0.0;
  EXPECT_NE(options.Validate().find("residual_tolerance"), std::string::npos);
  options = TrimOptions();
  options.stage1_initial_step = 2.0;
  EXPECT_NE(options.Validate().find("stage1_initial_step"), std::string::npos);
}

TEST(TrimToy, HoverMatchesHandSolution) {
  const auto plant = MakeToyPlant();
  const ToyParams& p = plant.model().params();
  const Maneuver hover = trim::MakeHoverManeuver(plant);
  const TrimResult result = SolveTrim(plant, hover, TrimOptions());
  ASSERT_TRUE(result.ok) << result.BriefReport();
  EXPECT_LE(result.residual_inf, 1e-10);
  const double m = p.m_e + p.m_f;
  const double u_col = m * p.g / (p.k_T * p.Omega_n * p.Omega_n);
  const double thrust = m * p.g;
  Eigen::VectorXd expected_u(5);
  expected_u << 0.0, 0.0, p.c_Q * thrust / p.k_N, u_col,
      p.k_D * p.Omega_n * p.Omega_n * (1.0 + p.k_C * u_col * u_col) / p.k_E;
  EXPECT_MATRIX_NEAR(result.u0, expected_u, 1e-10, 1e-9);
  EXPECT_NEAR(result.euler_rad[0], 0.0, 1e-10);
  EXPECT_NEAR(result.euler_rad[1], 0.0, 1e-10);
  EXPECT_NEAR(result.x0[13], p.Omega_n, 0.0);  // governed rotor: held exactly
  EXPECT_TRUE(result.stage1.ran);
  EXPECT_TRUE(result.stage2.ran);
  EXPECT_TRUE(result.active_bounds.empty());
}

TEST(TrimToy, LevelFlightMatchesHandSolution) {
  const auto plant = MakeToyPlant();
  const ToyParams& p = plant.model().params();
  const double V = 40.0 * 0.3048;  // 40 ft/s
  const TrimResult result =
      SolveTrim(plant, trim::MakeStraightManeuver(plant, V, 0.0, 0.0), TrimOptions());
  ASSERT_TRUE(result.ok) << result.BriefReport();
  const double m = p.m_e + p.m_f;
  const double theta = std::atan(-p.c * V / (m * p.g));
  EXPECT_NEAR(result.euler_rad[1], theta, 1e-10);
  EXPECT_NEAR(result.euler_rad[0], 0.0, 1e-10);
  const double thrust = std::hypot(m * p.g, p.c * V);
  EXPECT_NEAR(result.u0[3], thrust / (p.k_T * p.Omega_n * p.Omega_n), 1e-10);
  // Ground velocity: V north, level.
  EXPECT_NEAR(result.xdot0[10], V, 1e-10);
  EXPECT_NEAR(result.xdot0[12], 0.0, 1e-10);
  // Body velocity is the ground velocity seen from the pitched body.
  EXPECT_NEAR(result.x0[4], V * std::cos(theta), 1e-9);
  EXPECT_NEAR(result.x0[6], V * std::sin(theta), 1e-9);
}

TEST(TrimToy, ClimbAndHeadingAreCommanded) {
  const auto plant = MakeToyPlant();
  const double psi = 30.0 * kDeg;
  const TrimResult result =
      SolveTrim(plant, trim::MakeStraightManeuver(plant, 5.0, 1.0, 3.0, psi), TrimOptions());
  ASSERT_TRUE(result.ok) << result.BriefReport();
  EXPECT_NEAR(result.xdot0[10], 5.0 * std::cos(psi) - 1.0 * std::sin(psi), 1e-10);
  EXPECT_NEAR(result.xdot0[11], 5.0 * std::sin(psi) + 1.0 * std::cos(psi), 1e-10);
  EXPECT_NEAR(result.xdot0[12], -3.0, 1e-10);
  EXPECT_NEAR(result.euler_rad[2], psi, 0.0);
}

TEST(TrimToy, CoordinatedTurnUsesExactKinematics) {
  const auto plant = MakeToyPlant();
  const double V = 5.0 * 0.3048, psi_dot = 5.0 * kDeg;
  const TrimResult result =
      SolveTrim(plant, trim::MakeTurnManeuver(plant, V, psi_dot), TrimOptions());
  ASSERT_TRUE(result.ok) << result.BriefReport();
  EXPECT_LE(result.residual_inf, 1e-10);
  EXPECT_NEAR(result.euler_rate_rad_s[2], psi_dot, 1e-10);
  EXPECT_NEAR(result.euler_rate_rad_s[0], 0.0, 1e-10);
  EXPECT_NEAR(result.euler_rate_rad_s[1], 0.0, 1e-10);
  const double theta = result.euler_rad[1];
  const double phi = result.euler_rad[0];
  EXPECT_NE(theta, 0.0);  // drag needs a pitch: the trap of p = 0 would force theta = 0
  EXPECT_NEAR(result.x0[7], -psi_dot * std::sin(theta), 1e-10);
  EXPECT_NEAR(result.x0[8], psi_dot * std::sin(phi) * std::cos(theta), 1e-10);
  EXPECT_NEAR(result.x0[9], psi_dot * std::cos(phi) * std::cos(theta), 1e-10);
  EXPECT_NEAR(result.xdot0[12], 0.0, 1e-10);  // level
  // Bank close to the point-mass coordinated-turn value.
  EXPECT_NEAR(phi, std::atan(V * psi_dot / plant.model().params().g), 2e-3);
}

TEST(TrimToy, HoldingPAtZeroInATurnIsInfeasible) {
  // method.md's turn trap: p = 0 with a steady bank forces theta = 0, and drag then cannot be
  // balanced. The solver must say so instead of returning a trim.
  const auto plant = MakeToyPlant();
  Maneuver turn = trim::MakeTurnManeuver(plant, 5.0, 5.0 * kDeg);
  turn.Variable("p").fixed = true;
  turn.Variable("p").value = 0.0;
  const TrimResult result = SolveTrim(plant, turn, TrimOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_GT(result.residual_inf, 1e-6);
  EXPECT_NE(result.message.find("would not go to zero"), std::string::npos) << result.message;
}

TEST(TrimToy, ThrottleHeldLetsRotorSpeedSettle) {
  const auto plant = MakeToyPlant();
  const ToyParams& p = plant.model().params();
  Maneuver hover = trim::MakeHoverManeuver(plant);
  hover.Variable("Omega").fixed = false;
  hover.Variable("U_thr").fixed = true;
  hover.Variable("U_thr").value = 0.6;
  const TrimResult result = SolveTrim(plant, hover, TrimOptions());
  ASSERT_TRUE(result.ok) << result.BriefReport();
  const double m = p.m_e + p.m_f;
  const double A = m * p.g / p.k_T;  // U_col Omega^2
  // k_D (W + k_C A^2 / W) = 0.6 k_E with W = Omega^2: the larger root is the trim near nominal.
  const double b = 0.6 * p.k_E / p.k_D;
  const double W = 0.5 * (b + std::sqrt(b * b - 4.0 * p.k_C * A * A));
  EXPECT_NEAR(result.x0[13], std::sqrt(W), 1e-8);
  EXPECT_NEAR(result.u0[4], 0.6, 0.0);
}

TEST(TrimToy, TooHeavyFailsNamingResidualAndBound) {
  ToyParams heavy;
  heavy.m_e = 40.0;   // needs U_col 0.46 against the 0.3 limit
  heavy.k_N = 100.0;  // keeps the yaw balance feasible, so only the collective limit binds
  const auto plant = MakeToyPlant(heavy);
  const TrimResult result = SolveTrim(plant, trim::MakeHoverManeuver(plant), TrimOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.worst_residual, "w_dot");
  EXPECT_NE(result.message.find("U_col at upper bound 0.3"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("input limit"), std::string::npos) << result.message;
}

TEST(TrimToy, FuelIsHeldAndExcluded) {
  const auto plant = MakeToyPlant();
  Maneuver hover = trim::MakeHoverManeuver(plant);
  EXPECT_TRUE(hover.Variable("lambda_f").fixed);
  EXPECT_FALSE(hover.Row("lambda_f").constrained);
  hover.Variable("lambda_f").value = 0.25;
  const TrimResult result = SolveTrim(plant, hover, TrimOptions());
  ASSERT_TRUE(result.ok);
  EXPECT_EQ(result.x0[14], 0.25);
  EXPECT_LT(result.xdot0[14], 0.0);  // fuel burns; not part of the residual
}

TEST(TrimToy, ResidualJacobianMatchesCentralDifferences) {
  const auto plant = MakeToyPlant();
  const Maneuver turn = trim::MakeTurnManeuver(plant, 3.0, 0.1);
  const auto layout = trim::internal::ResolveLayout(plant, turn);
  const int n = static_cast<int>(turn.variables.size());
  const int m = turn.NumConstrainedRows();
  std::vector<double> values(static_cast<std::size_t>(n)),
      weights(static_cast<std::size_t>(m), 1.0);
  for (int i = 0; i < n; ++i)
    values[static_cast<std::size_t>(i)] =
        turn.variables[static_cast<std::size_t>(i)].value + 0.01 * (i % 3);
  std::vector<model::Jet> jv(values.size()), jx(15), ju(5), jxdot(15),
      jr(static_cast<std::size_t>(m));
  for (int i = 0; i < n; ++i) {
    jv[static_cast<std::size_t>(i)] = model::Jet(values[static_cast<std::size_t>(i)], i);
  }
  trim::internal::EvaluateResidual(plant, turn, layout, jv.data(), jx.data(), ju.data(),
                                   jxdot.data(), jr.data(), false, weights);
  Eigen::MatrixXd jet_jacobian(m, n), fd_jacobian(m, n);
  for (int r = 0; r < m; ++r) {
    for (int i = 0; i < n; ++i) jet_jacobian(r, i) = jr[static_cast<std::size_t>(r)].v[i];
  }
  Eigen::VectorXd x(15), u(5), xdot(15), rp(m), rm(m);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    std::vector<double> plus = values, minus = values;
    plus[static_cast<std::size_t>(i)] += h;
    minus[static_cast<std::size_t>(i)] -= h;
    trim::internal::EvaluateResidual(plant, turn, layout, plus.data(), x.data(), u.data(),
                                     xdot.data(), rp.data(), false, weights);
    trim::internal::EvaluateResidual(plant, turn, layout, minus.data(), x.data(), u.data(),
                                     xdot.data(), rm.data(), false, weights);
    fd_jacobian.col(i) = (rp - rm) / (2.0 * h);
  }
  EXPECT_MATRIX_NEAR(jet_jacobian, fd_jacobian, 1e-5, 1e-6);
}

TEST(TrimToy, ScheduleWarmStartsEveryPoint) {
  const auto plant = MakeToyPlant();
  const auto points = trim::MakeCircleSchedule(plant, 34.0 * 0.3048, 0.0, 6.0 * 0.3048, 12);
  ASSERT_EQ(points.size(), 12u);
  const auto results = trim::SolveSchedule(plant, points, TrimOptions());
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_TRUE(results[i].ok) << i << ": " << results[i].BriefReport();
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(i) / 12.0;
    EXPECT_NEAR(results[i].xdot0[10], (34.0 + 6.0 * std::cos(angle)) * 0.3048, 1e-9);
    EXPECT_NEAR(-results[i].xdot0[12], 6.0 * std::sin(angle) * 0.3048, 1e-9);
  }
}

TEST(TrimToy, StageSelectionSkipsStages) {
  const auto plant = MakeToyPlant();
  TrimOptions options;
  options.stages = trim::StageSelection::kStage2Only;
  const TrimResult result = SolveTrim(plant, trim::MakeHoverManeuver(plant), options);
  EXPECT_FALSE(result.stage1.ran);
  EXPECT_TRUE(result.stage2.ran);
  EXPECT_TRUE(result.ok);
}

TEST(TrimToy, RandomStartsBothStagesAtLeastAsReliable) {
  const auto plant = MakeToyPlant();
  const Maneuver turn = trim::MakeTurnManeuver(plant, 8.0, 10.0 * kDeg);
  const TrimResult reference = SolveTrim(plant, turn, TrimOptions());
  ASSERT_TRUE(reference.ok);
  const auto stats = trim::CompareRandomStarts(plant, turn, TrimOptions(), reference, 20, 7);
  EXPECT_EQ(stats.starts, 20);
  EXPECT_GE(stats.both_stages_found, stats.stage2_only_found);
  EXPECT_GE(stats.both_stages_rate(), 0.9);
  std::printf("toy turn, 20 random starts: stage 2 alone %.2f, both stages %.2f\n",
              stats.stage2_only_rate(), stats.both_stages_rate());
}

}  // namespace
}  // namespace heliadapt::testing
