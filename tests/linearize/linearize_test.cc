// linearize (issue 5): exact Jacobians three ways, Euler coordinates, reductions, TB01PD,
// the trim error model (eqs. 11-12, 17).
#include "linearize/linearize.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "linearize/coordinates.h"
#include "linearize/jacobian.h"
#include "linearize/realization.h"
#include "linearize/trim_error.h"
#include "tests/linearize/toy_plants.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::testing {
namespace {

using linearize::Coordinates;
using linearize::LinearizeOptions;

template <typename Model>
model::PlantAdapter<Model> Wrap(Model model) {
  return model::PlantAdapter<Model>(std::move(model));
}

bool HasEigenvalue(const std::vector<std::complex<double>>& values, std::complex<double> expected, double tol) {
  return std::any_of(values.begin(), values.end(), [&](const auto& v) { return std::abs(v - expected) < tol; });
}

// ---------------------------------------------------------------- three ways

TEST(JacobianTest, PendulumJetEqualsHandDerivativeAndCentralDifferences) {
  const auto plant = Wrap(Pendulum());
  const Coordinates coordinates(plant.states(), true);
  EXPECT_FALSE(coordinates.euler());  // no quaternion: coordinates are the states
  const Eigen::Vector2d x(0.7, -0.3);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.25);
  const auto jet = linearize::JetJacobian(plant, coordinates, x, u);
  const auto fd = linearize::CentralDifferenceJacobian(plant, coordinates, x, u, 6e-6);
  const Eigen::Matrix2d hand_A = plant.model().HandA(x[0], u[0]);
  const Eigen::Vector2d hand_B = plant.model().HandB(x[0]);
  EXPECT_MATRIX_NEAR(jet.A, hand_A, 1e-14, 1e-14);
  EXPECT_MATRIX_NEAR(jet.B, Eigen::MatrixXd(hand_B), 1e-14, 1e-14);
  EXPECT_MATRIX_NEAR(fd.A, hand_A, 1e-9, 1e-9);
  EXPECT_MATRIX_NEAR(fd.B, Eigen::MatrixXd(hand_B), 1e-9, 1e-9);
  Eigen::MatrixXd J(2, 3), Jfd(2, 3);
  J << jet.A, jet.B;
  Jfd << fd.A, fd.B;
  const auto check = linearize::CompareJacobians(J, Jfd, 1e-6, 1e-5);
  EXPECT_LT(check.max_rel_err, 1e-8);
  EXPECT_TRUE(check.over_threshold.empty());
}

TEST(JacobianTest, CheckFlagsAKink) {
  // |x| at 0: the Jet gives one side (sign(0) = +1 in ceres' abs), differences the mean (0).
  Eigen::MatrixXd J(1, 2), Jfd(1, 2);
  J << 1.0, 2.0;
  Jfd << 0.0, 2.0;
  const auto check = linearize::CompareJacobians(J, Jfd, 1e-6, 1e-5);
  EXPECT_DOUBLE_EQ(check.max_rel_err, 1.0);
  EXPECT_EQ(check.worst.col, 0);
  ASSERT_EQ(check.over_threshold.size(), 1u);
}

TEST(JacobianTest, EulerKinematicsRowsMatchHandDerivatives) {
  const auto plant = Wrap(SpringBody());
  const Coordinates coordinates(plant.states(), true);
  ASSERT_TRUE(coordinates.euler());
  ASSERT_EQ(coordinates.size(), 10);
  const auto& names = coordinates.layout();
  EXPECT_EQ(names.IndexOf("phi"), 0);
  EXPECT_EQ(names.IndexOf("p"), 3);
  Eigen::VectorXd xi(10);
  const double phi = 0.3, theta = -0.2, psi = 1.0, p = 0.4, q = -0.5, r = 0.2;
  xi << phi, theta, psi, p, q, r, 1.0, 2.0, 3.0, 0.5;
  const Eigen::VectorXd u = Eigen::Vector3d(0.1, -0.2, 0.3);
  const auto jet = linearize::JetJacobian(plant, coordinates, xi, u);
  // theta_dot = q cos(phi) - r sin(phi)
  EXPECT_NEAR(jet.A(1, 0), -q * std::sin(phi) - r * std::cos(phi), 1e-15);
  EXPECT_NEAR(jet.A(1, 4), std::cos(phi), 1e-15);
  EXPECT_NEAR(jet.A(1, 5), -std::sin(phi), 1e-15);
  // psi_dot = (q sin(phi) + r cos(phi)) / cos(theta)
  EXPECT_NEAR(jet.A(2, 1), (q * std::sin(phi) + r * std::cos(phi)) * std::sin(theta) / std::pow(std::cos(theta), 2),
              1e-15);
  EXPECT_NEAR(jet.A(2, 4), std::sin(phi) / std::cos(theta), 1e-15);
  // phi_dot = p + tan(theta)(q sin(phi) + r cos(phi))
  EXPECT_NEAR(jet.A(0, 3), 1.0, 1e-15);
  EXPECT_NEAR(jet.A(0, 1), (q * std::sin(phi) + r * std::cos(phi)) / std::pow(std::cos(theta), 2), 1e-15);
  // The whole Jacobian against central differences (attitude spring rows go through the map).
  const auto fd = linearize::CentralDifferenceJacobian(plant, coordinates, xi, u, 6e-6);
  Eigen::MatrixXd J(10, 13), Jfd(10, 13);
  J << jet.A, jet.B;
  Jfd << fd.A, fd.B;
  EXPECT_LT(linearize::CompareJacobians(J, Jfd, 1e-6, 1e-5).max_rel_err, 1e-7);
}

TEST(CoordinatesTest, RoundTripAndKinematicsConvention) {
  const auto plant = Wrap(SpringBody());
  const Coordinates coordinates(plant.states(), true);
  Eigen::VectorXd xi(10);
  xi << 0.3, -0.2, 2.5, 0.4, -0.5, 0.2, 1.0, 2.0, 3.0, 0.5;
  const Eigen::VectorXd x = coordinates.ToPlantState(xi);
  EXPECT_NEAR(x.head<4>().norm(), 1.0, 1e-15);
  EXPECT_MATRIX_NEAR(coordinates.FromPlantState(x), xi, 1e-14, 0.0);
  Eigen::VectorXd flipped = x;
  flipped.head<4>() *= -1.0;  // -q is the same attitude
  EXPECT_MATRIX_NEAR(coordinates.FromPlantState(flipped), xi, 1e-14, 0.0);
  // The toy's qdot = 0.5 q (x) [0 p q r] is the convention of the Euler map.
  Eigen::VectorXd xdot(plant.num_states());
  const Eigen::Vector3d u(0.1, 0.2, 0.3);
  plant.Derivatives(x.data(), u.data(), xdot.data());
  EXPECT_LT(coordinates.AttitudeKinematicsMismatch(x, xdot), 1e-15);
  // A plant with the opposite convention (qdot = 0.5 [0 p q r] (x) q) is caught.
  Eigen::VectorXd wrong = xdot;
  const double e0 = x[0], e1 = x[1], e2 = x[2], e3 = x[3], p = x[4], q = x[5], r = x[6];
  wrong[0] = 0.5 * (-p * e1 - q * e2 - r * e3);
  wrong[1] = 0.5 * (p * e0 - r * e2 + q * e3);
  wrong[2] = 0.5 * (q * e0 + r * e1 - p * e3);
  wrong[3] = 0.5 * (r * e0 - q * e1 + p * e2);
  EXPECT_GT(coordinates.AttitudeKinematicsMismatch(x, wrong), 1e-3);
}

// ---------------------------------------------------------------- Euler reduction

TEST(LinearizeTest, EulerReducedRigidBodyHasKnownEigenvaluesAndNoSpuriousMode) {
  SpringBodyParams params;
  const auto plant = Wrap(SpringBody(params));
  Eigen::VectorXd x0 = plant.NominalState();
  const Eigen::VectorXd u0 = Eigen::Vector3d::Zero();
  LinearizeOptions options;
  const auto result = linearize::Linearize(plant, x0, u0, options);
  ASSERT_TRUE(result.summary.ok()) << result.summary.message;
  // x, y, z do not feed back (k_z = 0): dropped; fuel frozen.
  EXPECT_EQ(result.model.states.Names(), (std::vector<std::string>{"phi", "theta", "psi", "p", "q", "r"}));
  ASSERT_EQ(result.summary.eigenvalues.size(), 6u);
  const double scale = 1.0 + params.fuel_inertia * 0.5;
  for (double I : {params.Ixx, params.Iyy, params.Izz}) {
    const double Ie = I * scale;
    const std::complex<double> disc = std::sqrt(std::complex<double>(params.c * params.c - 4 * Ie * params.k));
    EXPECT_TRUE(HasEigenvalue(result.summary.eigenvalues, (-params.c + disc) / (2 * Ie), 1e-12)) << I;
    EXPECT_TRUE(HasEigenvalue(result.summary.eigenvalues, (-params.c - disc) / (2 * Ie), 1e-12)) << I;
  }
  EXPECT_EQ(result.summary.realization.controllable_order, 6);
  EXPECT_EQ(result.summary.realization.minimal_order, 6);
  EXPECT_LT(result.summary.jacobian_check.max_rel_err, 1e-7);
  EXPECT_LT(result.summary.attitude_kinematics_mismatch, 1e-15);
}

// ---------------------------------------------------------------- equilibrium and stability

TEST(LinearizeTest, PointThatIsNotAnEquilibriumIsFlaggedWithItsResidual) {
  // Pendulum at 0.3 rad, at rest, no torque: rate_dot = -k sin(0.3) = -2.899 rad/s^2.
  const Pendulum pendulum;
  const auto plant = Wrap(pendulum);
  const auto result = linearize::Linearize(plant, Eigen::Vector2d(0.3, 0.0), Eigen::VectorXd::Zero(1), {});
  const auto& s = result.summary;
  EXPECT_TRUE(s.ok());  // the linear model is still exact at this point
  EXPECT_NEAR(s.equilibrium_residual, pendulum.params().k * std::sin(0.3), 1e-12);
  EXPECT_EQ(s.equilibrium_worst_row, "rate");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("not an equilibrium"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.BriefReport().find("warning: "), std::string::npos) << s.BriefReport();
  const nlohmann::json json = linearize::LinearizeResultToJson(result, plant, Eigen::Vector2d(0.3, 0.0),
                                                               Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(json["summary"]["equilibrium_residual"].get<double>(), 2.899, 1e-3);
  EXPECT_EQ(json["summary"]["warnings"].size(), 1u);
  // With the torque that holds it there the same point is an equilibrium: no warning.
  const double hold = pendulum.params().k * std::sin(0.3) / (pendulum.params().b + 0.3);
  const auto held = linearize::Linearize(plant, Eigen::Vector2d(0.3, 0.0), Eigen::VectorXd::Constant(1, hold), {});
  EXPECT_LT(held.summary.equilibrium_residual, 1e-14);
  EXPECT_TRUE(held.summary.warnings.empty());
}

TEST(LinearizeTest, UnstableEigenvaluesAreReported) {
  // Inverted pendulum (pi, 0): A = [0 1; k, -c], eigenvalue (-c + sqrt(c^2 + 4 k)) / 2 = 2.9385.
  const Pendulum pendulum;
  const auto plant = Wrap(pendulum);
  const auto result =
      linearize::Linearize(plant, Eigen::Vector2d(std::numbers::pi, 0.0), Eigen::VectorXd::Zero(1), {});
  const auto& s = result.summary;
  const double k = pendulum.params().k, c = pendulum.params().c;
  ASSERT_EQ(s.unstable_eigenvalues.size(), 1u);
  EXPECT_NEAR(s.unstable_eigenvalues[0].real(), (-c + std::sqrt(c * c + 4 * k)) / 2, 1e-12);
  EXPECT_TRUE(s.warnings.empty());  // an equilibrium (sin(pi) ~ 1e-16), unstable but exact
  EXPECT_NE(s.BriefReport().find("unstable"), std::string::npos) << s.BriefReport();
  const nlohmann::json json =
      linearize::LinearizeResultToJson(result, plant, Eigen::Vector2d(std::numbers::pi, 0.0), Eigen::VectorXd::Zero(1));
  EXPECT_EQ(json["summary"]["unstable_eigenvalues"].size(), 1u);
  // The hanging pendulum has none.
  EXPECT_TRUE(linearize::Linearize(plant, Eigen::Vector2d::Zero(), Eigen::VectorXd::Zero(1), {})
                  .summary.unstable_eigenvalues.empty());
}

TEST(LinearizeTest, AStateThatFeedsNothingBackMayDriftAtAnEquilibrium) {
  // s1_dot = -s1 + u, s2_dot = s1 + 1: s2 (like heading in a steady turn) drifts at rate 1 and
  // feeds nothing back, so (0, 0) is an equilibrium of the dynamics that matter.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << -1, 0, 1, 0;
  B << 1, 0;
  const auto plant = Wrap(AffinePlant(A, B, Eigen::Vector2d(0.0, 1.0)));
  const auto result = linearize::Linearize(plant, Eigen::Vector2d::Zero(), Eigen::VectorXd::Zero(1), {});
  EXPECT_EQ(result.summary.equilibrium_residual, 0.0);
  EXPECT_TRUE(result.summary.warnings.empty());
  // A constant drive of s1 is not: s1_dot = 0.5.
  const auto moving = linearize::Linearize(plant, Eigen::Vector2d::Zero(), Eigen::VectorXd::Constant(1, 0.5), {});
  EXPECT_EQ(moving.summary.equilibrium_residual, 0.5);
  EXPECT_EQ(moving.summary.equilibrium_worst_row, "s1");
}

TEST(LinearizeTest, QuaternionCoordinatesCarryTheSpuriousUncontrollableMode) {
  const auto plant = Wrap(SpringBody());
  LinearizeOptions options;
  options.reduce.euler = false;
  const auto result = linearize::Linearize(plant, plant.NominalState(), Eigen::Vector3d::Zero(), options);
  ASSERT_EQ(result.model.num_states(), 7);  // e0..e3, p, q, r
  EXPECT_EQ(result.summary.realization.controllable_order, 6);
  // The norm-restoring direction: d(e0_dot)/d(e0) = -2 at the unit quaternion.
  EXPECT_TRUE(HasEigenvalue(result.summary.eigenvalues, -2.0, 1e-12));
}

TEST(LinearizeTest, AltitudeFeedingBackIsKeptAndReported) {
  SpringBodyParams params;
  params.k_z = 0.5;
  const auto plant = Wrap(SpringBody(params));
  // A roll torque makes p_dot depend on the fuel (through the inertia): L / (Ixx (1 + 0.05 lambda)).
  const Eigen::Vector3d u0(0.2, 0.0, 0.0);
  const auto result = linearize::Linearize(plant, plant.NominalState(), u0, LinearizeOptions());
  const auto names = result.model.states.Names();
  EXPECT_NE(std::find(names.begin(), names.end(), "z"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "x"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "lambda_f"), names.end());
  bool reported = false;
  for (const auto& entry : result.summary.reductions) {
    if (entry.value("state", "") == "z") {
      EXPECT_EQ(entry["kind"], "keep");
      EXPECT_NEAR(entry["max_abs_coupling_into_kept"].get<double>(), 0.5 / (1.0 + 0.05 * 0.5), 1e-12);
      EXPECT_EQ(entry["strongest_row"], "p");
      reported = true;
    }
    if (entry.value("state", "") == "lambda_f") {
      EXPECT_EQ(entry["kind"], "drop");
      // Neglected and reported: d(p_dot)/d(lambda_f) = -L 0.05 / (Ixx (1 + 0.05 * 0.5)^2).
      EXPECT_NEAR(entry["max_abs_coupling_into_kept"].get<double>(), 0.2 * 0.05 / std::pow(1.025, 2), 1e-12);
    }
  }
  EXPECT_TRUE(reported);
  // Keeping everything gives the full 10 coordinates.
  LinearizeOptions keep;
  keep.reduce.position = "keep";
  keep.reduce.fuel = "keep";
  EXPECT_EQ(linearize::Linearize(plant, plant.NominalState(), Eigen::Vector3d::Zero(), keep).model.num_states(), 10);
}

TEST(LinearizeTest, SubsetAndResidualizeAndOutputs) {
  const auto plant = Wrap(SpringBody());
  LinearizeOptions options;
  options.reduce.subset_states = {"theta", "q"};
  options.reduce.subset_inputs = {"M"};
  options.outputs = {{"q", {{"q", 1.0}}, ""}, {"blend", {{"q", 1.0}, {"theta", 2.0}}, ""}};
  const auto result = linearize::Linearize(plant, plant.NominalState(), Eigen::Vector3d::Zero(), options);
  ASSERT_EQ(result.model.num_states(), 2);
  const double Iyy = 2.0 * (1.0 + 0.05 * 0.5);
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -4.0 / Iyy, -1.0 / Iyy;
  EXPECT_MATRIX_NEAR(result.model.A, A, 1e-14, 0.0);
  EXPECT_MATRIX_NEAR(result.model.B, Eigen::MatrixXd(Eigen::Vector2d(0.0, 1.0 / Iyy)), 1e-14, 0.0);
  Eigen::Matrix2d C;
  C << 0.0, 1.0, 2.0, 1.0;
  EXPECT_MATRIX_NEAR(result.model.C, C, 0.0, 0.0);
  EXPECT_EQ(result.model.D.rows(), 2);
  EXPECT_EQ(result.model.outputs.Names(), (std::vector<std::string>{"q", "blend"}));
  // Quasi-steady q (q_dot = 0): theta_dot = q = (-k theta + M)/c.
  LinearizeOptions quasi;
  quasi.reduce.residualize = {"q"};
  quasi.reduce.subset_states = {"theta"};
  quasi.reduce.subset_inputs = {"M"};
  quasi.outputs = {{"theta", {{"theta", 1.0}}, ""}};
  const auto r2 = linearize::Linearize(plant, plant.NominalState(), Eigen::Vector3d::Zero(), quasi);
  ASSERT_TRUE(r2.summary.ok()) << r2.summary.message;
  EXPECT_NEAR(r2.model.A(0, 0), -4.0, 1e-14);
  EXPECT_NEAR(r2.model.B(0, 0), 1.0, 1e-14);
  // A missing output state is bad input.
  LinearizeOptions bad;
  bad.outputs = {{"nope", {{"nope", 1.0}}, ""}};
  EXPECT_THROW(linearize::Linearize(plant, plant.NominalState(), Eigen::Vector3d::Zero(), bad), InputError);
}

// ---------------------------------------------------------------- realization

TEST(RealizationTest, RemovesAKnownUncontrollableMode) {
  Eigen::MatrixXd A = Eigen::Vector3d(-1.0, -2.0, -3.0).asDiagonal();
  Eigen::MatrixXd B(3, 1);
  B << 1.0, 1.0, 0.0;  // mode -3 not driven
  Eigen::MatrixXd C(1, 3);
  C << 1.0, 1.0, 1.0;
  // Hide the structure behind a badly scaled, non-diagonal similarity.
  Eigen::Matrix3d T;
  T << 1.0, 0.2, -0.3, 0.1, 1.0, 0.5, 0.0, -0.4, 1.0;
  T = Eigen::Vector3d(1.0, 1e6, 1e-4).asDiagonal() * T;
  const Eigen::MatrixXd At = T * A * T.inverse(), Bt = T * B, Ct = C * T.inverse();
  const auto controllable =
      linearize::ReduceRealization(At, Bt, Ct, linearize::RealizationPart::kControllable, 1e-10, true);
  EXPECT_EQ(controllable.order, 2);
  const auto values = linearize::SortedEigenvalues(controllable.A);
  ASSERT_EQ(values.size(), 2u);
  EXPECT_NEAR(values[0].real(), -2.0, 1e-8);
  EXPECT_NEAR(values[1].real(), -1.0, 1e-8);
  EXPECT_EQ(linearize::ReduceRealization(At, Bt, Ct, linearize::RealizationPart::kObservable, 1e-10, true).order, 3);
  // Transfer function preserved: C (sI - A)^-1 B at s = 0.7 is 1/1.7 + 1/2.7.
  const auto minimal = linearize::ReduceRealization(At, Bt, Ct, linearize::RealizationPart::kMinimal, 1e-10, true);
  ASSERT_EQ(minimal.order, 2);
  const Eigen::MatrixXd sI_A = 0.7 * Eigen::MatrixXd::Identity(2, 2) - minimal.A;
  EXPECT_NEAR((minimal.C * sI_A.inverse() * minimal.B)(0, 0), 1.0 / 1.7 + 1.0 / 2.7, 1e-10);
  // PBH margin of the uncontrollable mode is at round-off, the others are not.
  const auto margins = linearize::ComputeModeMargins(At, Bt, Ct);
  EXPECT_LT(margins.min_controllability, 1e-12);
  EXPECT_NEAR(margins.eigenvalues[margins.least_controllable].real(), -3.0, 1e-8);
}

TEST(RealizationTest, UnobservableModeAndLinearizeRemoval) {
  // s3 is driven but not seen and does not feed back into s1, s2.
  Eigen::MatrixXd A(3, 3);
  A << -1.0, 0.5, 0.0, 0.0, -2.0, 0.0, 1.0, 0.0, -5.0;
  Eigen::MatrixXd B(3, 1);
  B << 0.0, 1.0, 1.0;
  const auto plant = Wrap(AffinePlant(A, B, Eigen::Vector3d::Zero()));
  LinearizeOptions options;
  options.outputs = {{"s1", {{"s1", 1.0}}, ""}};
  options.reduce.minimal = "remove";
  const auto result = linearize::Linearize(plant, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(1), options);
  EXPECT_EQ(result.summary.realization.observable_order, 2);
  EXPECT_EQ(result.summary.realization.controllable_order, 3);
  ASSERT_EQ(result.model.num_states(), 2);
  EXPECT_TRUE(result.map.renamed);
  EXPECT_EQ(result.model.states[0].name, "xm1");
  EXPECT_TRUE(HasEigenvalue(result.summary.eigenvalues, -1.0, 1e-10));
  EXPECT_TRUE(HasEigenvalue(result.summary.eigenvalues, -2.0, 1e-10));
}

// ---------------------------------------------------------------- trim error (eqs. 11-12, 17)

TEST(TrimErrorTest, ExactOnALinearPlant) {
  Eigen::MatrixXd A(2, 2);
  A << -1.0, 2.0, -3.0, -0.5;
  Eigen::MatrixXd B(2, 1);
  B << 0.5, 1.0;
  const Eigen::Vector2d c0(0.1, -0.2), c(0.3, 0.4);  // Theta0 and Theta differ in c
  const auto plant0 = Wrap(AffinePlant(A, B, c0));
  const auto plant = Wrap(AffinePlant(A, B, c));
  // Nominal trim of Theta0 with u0 = 0.2: A x0 + B u0 + c0 = 0. True trim of Theta at ue = -0.1.
  const Eigen::VectorXd u0 = Eigen::VectorXd::Constant(1, 0.2), ue = Eigen::VectorXd::Constant(1, -0.1);
  const Eigen::Vector2d x0 = -A.inverse() * (B * u0 + c0);
  const Eigen::Vector2d xe = -A.inverse() * (B * ue + c);
  LinearizeOptions options;
  const auto [error, linear] =
      linearize::ComputeTrimErrorFromPlant(plant, options, x0, u0, Eigen::Vector2d::Zero(), xe, ue);
  // d_x = A (x0 - xe) + B (u0 - ue) = f_Theta(x0, u0) = c - c0.
  EXPECT_MATRIX_NEAR(error.d_x, Eigen::VectorXd(c - c0), 1e-14, 0.0);
  EXPECT_MATRIX_NEAR(error.d_x_affine, Eigen::VectorXd(c - c0), 1e-14, 0.0);
  EXPECT_MATRIX_NEAR(error.d_y, Eigen::VectorXd(x0 - xe), 1e-14, 0.0);
  // The small-model form agrees, also with a nonzero X0_dot (eq. 17's extra terms).
  const Eigen::Vector2d xdot0(0.05, -0.02);
  const Eigen::Vector2d xdot_e = A * xe + B * ue + c;
  const auto small = linearize::ComputeTrimError(linear.model, xdot0, xe, ue, xdot_e);
  EXPECT_MATRIX_NEAR(small.d_x, Eigen::VectorXd(A * x0 + B * u0 + c - xdot0), 1e-14, 0.0);
  (void)plant0;
}

TEST(TrimErrorTest, NonlinearPlantSmallPerturbationIsSecondOrder) {
  // Pendulum trims at fixed input u: -k sin(x1) + b u = 0 (x1 small), rate 0.
  PendulumParams nominal;
  const double u = 0.8;
  const Eigen::VectorXd u0 = Eigen::VectorXd::Constant(1, u);
  auto trim = [&](const PendulumParams& p) {
    // -k sin(x1) + (b + x1) u = 0 by Newton.
    double x1 = 0.1;
    for (int i = 0; i < 50; ++i) x1 -= (-p.k * std::sin(x1) + (p.b + x1) * u) / (-p.k * std::cos(x1) + u);
    return Eigen::Vector2d(x1, 0.0);
  };
  const Eigen::Vector2d x0 = trim(nominal);
  double previous = 0.0;
  for (double scale : {0.02, 0.01, 0.005}) {
    PendulumParams perturbed = nominal;
    perturbed.k *= 1.0 + scale;
    const auto plant = Wrap(Pendulum(perturbed));
    const Eigen::Vector2d xe = trim(perturbed);
    const auto [error, linear] =
        linearize::ComputeTrimErrorFromPlant(plant, LinearizeOptions(), x0, u0, Eigen::Vector2d::Zero(), xe, u0);
    const double first_order = (error.d_x - error.d_x_affine).norm();
    EXPECT_GT(error.d_x.norm(), 0.01 * scale);  // a real disturbance
    EXPECT_LT(first_order, 0.1 * error.d_x.norm() * scale * 10);
    if (previous > 0.0) {
      EXPECT_NEAR(previous / first_order, 4.0, 0.3);  // O(delta^2)
    }
    previous = first_order;
  }
}

TEST(OptionsTest, ValidateNamesTheField) {
  LinearizeOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.reduce.position = "sometimes";
  EXPECT_NE(options.Validate().find("reduce.position"), std::string::npos);
  options = LinearizeOptions();
  options.fd_relative_step = -1.0;
  EXPECT_NE(options.Validate().find("relative_step"), std::string::npos);
}

TEST(OptionsTest, ReadsTheConfigSection) {
  const auto node = ConfigNode::Parse(
      "linearize:\n"
      "  reduce: {attitude: euler, position: drop, fuel: keep, subset: longitudinal,\n"
      "           minimal: {mode: remove, tol: 1e-9}}\n"
      "  outputs: [u, {name: zq, terms: {q: 1, theta: 0.5}}]\n"
      "  jacobian_check: {tolerance: 1e-4}\n",
      "test.yaml");
  const auto options = linearize::ReadLinearizeOptions(node.Child("linearize"));
  node.CheckAllKeysUsed();
  EXPECT_EQ(options.reduce.position, "drop");
  EXPECT_EQ(options.reduce.fuel, "keep");
  EXPECT_TRUE(options.reduce.longitudinal);
  EXPECT_EQ(options.reduce.minimal, "remove");
  EXPECT_DOUBLE_EQ(options.reduce.minimal_tol, 1e-9);
  ASSERT_EQ(options.outputs.size(), 2u);
  EXPECT_EQ(options.outputs[1].terms.size(), 2u);
  EXPECT_DOUBLE_EQ(options.check_tolerance, 1e-4);
  const auto bad = ConfigNode::Parse("linearize:\n  reduce: {postion: drop}\n", "bad.yaml");
  linearize::ReadLinearizeOptions(bad.Child("linearize"));
  EXPECT_THROW(bad.CheckAllKeysUsed(), InputError);
}

}  // namespace
}  // namespace heliadapt::testing
