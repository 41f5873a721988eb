#include "design/lyapunov.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/support/matrix_compare.h"

namespace heliadapt::design {
namespace {

// A = diag(-1, -2), Q = I: X = diag(1/2, 1/4) by hand.
TEST(Lyapunov, DiagonalMatchesHandSolution) {
  const Eigen::MatrixXd A = Eigen::Vector2d(-1.0, -2.0).asDiagonal();
  const LyapunovResult result = SolveContinuousLyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_MATRIX_NEAR(result.X, Eigen::MatrixXd(Eigen::Vector2d(0.5, 0.25).asDiagonal()), 1e-15, 0.0);
}

// The controllability Gramian of 1/(s^2 + 2 zeta w s + w^2) in companion form is
// diag(1 / (4 zeta w^3), 1 / (4 zeta w)) (its H2 norm squared is the first entry).
TEST(Lyapunov, SecondOrderGramianMatchesHandSolution) {
  const double w = 3.0, zeta = 0.4;
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -w * w, -2 * zeta * w;
  B << 0, 1;
  const LyapunovResult result = SolveContinuousLyapunov(A, B * B.transpose());
  ASSERT_TRUE(result.ok) << result.message;
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2, 2);
  expected(0, 0) = 1.0 / (4 * zeta * w * w * w);
  expected(1, 1) = 1.0 / (4 * zeta * w);
  EXPECT_MATRIX_NEAR(result.X, expected, 1e-14, 1e-14);
  EXPECT_LT(result.residual, 1e-14);
}

TEST(Lyapunov, EigenvaluesSummingToZeroAreReported) {
  Eigen::MatrixXd A(2, 2);
  A << 1, 0, 0, -1;
  const LyapunovResult result = SolveContinuousLyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  EXPECT_FALSE(result.ok && result.residual < 1e-8) << result.message;
}

}  // namespace
}  // namespace heliadapt::design
