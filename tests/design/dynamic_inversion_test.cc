#include "design/dynamic_inversion.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/support/matrix_compare.h"

namespace heliadapt::design {
namespace {

linearize::LinearModel Plant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C) {
  linearize::LinearModel model;
  model.A = A;
  model.B = B;
  model.C = C;
  model.D = Eigen::MatrixXd::Zero(C.rows(), B.cols());
  model.states = SignalLayout({{"x1", "m", ""}, {"x2", "m/s", ""}});
  model.inputs = SignalLayout({{"u", "m/s^2", ""}});
  model.outputs = SignalLayout({{"y", "m", ""}});
  return model;
}

// Double integrator y = x1: rho = 2; with integral action the error polynomial is
// (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6, so by hand K_x = [-11, -6], K_i = 6, K_r = 11.
TEST(DynamicInversion, DoubleIntegratorMatchesHandGains) {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  DynamicInversionOptions options;
  options.tracked_outputs = {"y"};
  options.poles = {Eigen::Vector3cd(-1.0, -2.0, -3.0)};
  const DynamicInversionDesign design = DesignDynamicInversion(Plant(A, B, C), options);
  ASSERT_TRUE(design.summary.ok) << design.summary.message;
  EXPECT_EQ(design.relative_degrees, std::vector<int>{2});
  Eigen::MatrixXd Kx(1, 2);
  Kx << -11, -6;
  EXPECT_MATRIX_NEAR(design.K_x, Kx, 1e-13, 0.0);
  EXPECT_NEAR(design.K_i(0, 0), 6.0, 1e-13);
  EXPECT_NEAR(design.K_r(0, 0), 11.0, 1e-13);
  EXPECT_LT(design.summary.max_pole_error, 1e-10);
  // Unit DC gain from r to y: y = C_cl (-A_cl)^-1 B_cl r.
  Eigen::MatrixXd C_cl = Eigen::MatrixXd::Zero(1, 3);
  C_cl(0, 0) = 1.0;
  EXPECT_NEAR((C_cl * design.A_cl.inverse() * design.B_cl)(0, 0), -1.0, 1e-12);
}

// y = 2 x1 + x2 on xdot = [0 1; 1 0] x + [0; 1] u: W = (s + 2)/(s^2 - 1), rho = 1, zero at -2:
// the closed loop has the two designed poles and the zero.
TEST(DynamicInversion, InternalDynamicsAtTheZero) {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 1, 0;
  B << 0, 1;
  C << 2, 1;
  DynamicInversionOptions options;
  options.tracked_outputs = {"y"};
  options.poles = {Eigen::Vector2cd(-1.0, -3.0)};
  const DynamicInversionDesign design = DesignDynamicInversion(Plant(A, B, C), options);
  ASSERT_TRUE(design.summary.ok) << design.summary.message;
  ASSERT_EQ(design.poles_requested.size(), 3);
  EXPECT_NEAR(design.poles_requested[2].real(), -2.0, 1e-12);
  EXPECT_LT(design.summary.max_pole_error, 1e-10);
  C << -2, 1;  // zero at +2: the inversion would excite it
  const DynamicInversionDesign unstable = DesignDynamicInversion(Plant(A, B, C), options);
  EXPECT_FALSE(unstable.summary.ok);
  EXPECT_EQ(unstable.summary.termination, "unstable_internal_dynamics");
}

TEST(DynamicInversion, WrongPoleCountNamesTheRelativeDegree) {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  DynamicInversionOptions options;
  options.tracked_outputs = {"y"};
  options.poles = {Eigen::Vector2cd(-1.0, -2.0)};
  const DynamicInversionDesign design = DesignDynamicInversion(Plant(A, B, C), options);
  EXPECT_EQ(design.summary.termination, "wrong_pole_count");
  EXPECT_NE(design.summary.message.find("relative degree 2"), std::string::npos);
}

// x = [y, z] with y_dot = a y + b z, z_dot = u; outputs y (tracked) and z (inner), both states.
// Options: y through z, one inner pole, the outer poles p1, p2.
linearize::LinearModel OuterLoopPlant(double a, double b) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << a, b, 0, 0;
  B << 0, 1;
  linearize::LinearModel model = Plant(A, B, Eigen::MatrixXd::Identity(2, 2).topRows(1));
  model.C = Eigen::MatrixXd::Identity(2, 2);
  model.D = Eigen::MatrixXd::Zero(2, 1);
  model.outputs = SignalLayout({{"y", "m/s", ""}, {"z", "rad", ""}});
  return model;
}

DynamicInversionOptions OuterLoopOptions(double inner_pole, double p1, double p2) {
  DynamicInversionOptions options;
  options.tracked_outputs = {"y"};
  options.poles = {Eigen::VectorXcd::Constant(1, inner_pole)};
  options.inner_outputs = {"z"};
  options.outer_poles = {Eigen::Vector2cd(p1, p2)};
  return options;
}

// Outer loop by hand: y_dot = a y + b z, z_dot = u (x = [y, z]); z inverted with one pole
// -c0, y through z by a PI with poles p1, p2. The inner loop has unit DC gain, so the singular
// perturbation gives a and b exactly, k_p = (a - p1 - p2) / b, k_i = p1 p2 / b, and the law
// u = c0 (k_p (r - y) + k_i eta - z): K_x = [-c0 k_p, -c0], K_i = c0 k_i, K_r = c0 k_p.
TEST(DynamicInversion, OuterLoopThroughAnInnerOutputMatchesHandGains) {
  const double a = -0.1, b = -9.8, c0 = 1.0e4, p1 = -0.5, p2 = -0.8;
  const linearize::LinearModel model = OuterLoopPlant(a, b);
  const DynamicInversionOptions options = OuterLoopOptions(-c0, p1, p2);
  const DynamicInversionDesign design = DesignDynamicInversion(model, options);
  ASSERT_TRUE(design.summary.ok) << design.summary.message;
  const double kp = (a - p1 - p2) / b, ki = p1 * p2 / b;
  EXPECT_NEAR(design.outer_a[0], a, 1e-12);
  EXPECT_NEAR(design.outer_b[0], b, 1e-12);
  EXPECT_NEAR(design.outer_kp[0], kp, 1e-14);
  EXPECT_NEAR(design.outer_ki[0], ki, 1e-14);
  Eigen::MatrixXd Kx(1, 2);
  Kx << -c0 * kp, -c0;
  EXPECT_MATRIX_NEAR(design.K_x, Kx, 1e-12, 0.0);
  EXPECT_NEAR(design.K_i(0, 0), c0 * ki, 1e-10);
  EXPECT_NEAR(design.K_r(0, 0), c0 * kp, 1e-10);
  // With the inner pole 10^4 times faster the outer poles are reached to O(|p| / c0).
  ASSERT_EQ(design.poles_requested.size(), 3);
  EXPECT_LT(design.summary.max_pole_error, 1e-3);
  EXPECT_GT(design.summary.max_pole_error, 1e-8);  // the time-scale separation is an approximation
  Eigen::MatrixXd C_cl = Eigen::MatrixXd::Zero(1, 3);
  C_cl(0, 0) = 1.0;
  EXPECT_NEAR((C_cl * design.A_cl.inverse() * design.B_cl)(0, 0), -1.0, 1e-12);
}

TEST(DynamicInversion, OuterLoopNeedsTheInnerOutputToMoveTheOuter) {
  const linearize::LinearModel model = OuterLoopPlant(-0.1, 0.0);  // z does not reach y
  const DynamicInversionOptions options = OuterLoopOptions(-5.0, -0.5, -0.8);
  const DynamicInversionDesign design = DesignDynamicInversion(model, options);
  EXPECT_FALSE(design.summary.ok);
  EXPECT_EQ(design.summary.termination, "inner_output_does_not_drive_outer");
}

}  // namespace
}  // namespace heliadapt::design
