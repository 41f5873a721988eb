#include "design/bezout.h"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "design/structure.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::design {
namespace {

Eigen::MatrixXd Scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

// Plant 1/(s (s + 1)): Z_p = 1, R_p = s^2 + s (and its companion-form state space), nu = 2
// (m nu = n: unique), r_q = s + 5, W_m = 1/(s^2 + 3 s + 2).
BezoutProblem SisoProblem() {
  BezoutProblem problem;
  problem.Z_p = {Scalar(1.0)};
  problem.R_p = {Scalar(0.0), Scalar(1.0), Scalar(1.0)};
  problem.nu = 2;
  problem.r_q = Eigen::Vector2d(5.0, 1.0);
  problem.r_m = {Eigen::Vector3d(2.0, 3.0, 1.0)};
  problem.A.resize(2, 2);
  problem.A << 0, 1, 0, -1;
  problem.B = Eigen::Vector2d(0, 1);
  problem.C = Eigen::RowVector2d(1, 0);
  return problem;
}

// SisoProblem by hand: (s + 5 - c1)(s^2 + s) - (d0 + d1 s) = (s + 5)(s^2 + 3s + 2) gives
// c1 = -2, d1 = -10, d0 = -10.
TEST(Bezout, SisoMatchesHandSolution) {
  const BezoutProblem problem = SisoProblem();
  const BezoutSolution solution = SolveBezout(problem);
  ASSERT_TRUE(solution.summary.ok) << solution.summary.message;
  EXPECT_TRUE(solution.summary.unique);
  EXPECT_EQ(solution.summary.free_parameters, 0);
  EXPECT_EQ(solution.summary.equations, 3);
  EXPECT_EQ(solution.summary.unknowns, 3);
  ASSERT_EQ(solution.controller.C.size(), 1u);
  ASSERT_EQ(solution.controller.D.size(), 2u);
  EXPECT_NEAR(solution.controller.K_0(0, 0), 1.0, 1e-14);
  EXPECT_NEAR(solution.controller.C[0](0, 0), -2.0, 1e-12);
  EXPECT_NEAR(solution.controller.D[0](0, 0), -10.0, 1e-12);
  EXPECT_NEAR(solution.controller.D[1](0, 0), -10.0, 1e-12);
  EXPECT_LT(solution.summary.bezout_residual, 1e-14);

  linearize::LinearModel plant;  // 1/(s(s+1)) in companion form
  plant.A = problem.A;
  plant.B = problem.B;
  plant.C = problem.C;
  plant.D = Eigen::MatrixXd::Zero(1, 1);
  const BezoutVerification check = VerifyBezout(plant, solution.controller, problem.r_m, Eigen::VectorXcd(0));
  EXPECT_EQ(check.requested.poles.size(), 4);  // n + 2 m q
  EXPECT_LT(check.max_pole_error, 1e-6);
  EXPECT_LT(check.model_match_error, 1e-10);
}

// Diagonal 2x2 plant diag(2/(s + 1), 1/(s (s + 2))) as an MFD and as a state space: n = 3,
// mu = (1, 2), nu = 2 so m nu = 4 > n: one free parameter per channel.
BezoutProblem UnderdeterminedProblem() {
  BezoutProblem problem;
  Eigen::MatrixXd Z0 = Eigen::MatrixXd::Zero(2, 2), R0 = Z0, R1 = Z0, R2 = Z0;
  Z0 << 2, 0, 0, 1;
  R0 << 1, 0, 0, 0;
  R1 << 1, 0, 0, 2;
  R2 << 0, 0, 0, 1;
  problem.Z_p = {Z0};
  problem.R_p = {R0, R1, R2};
  problem.nu = 2;
  problem.r_q = Eigen::Vector2d(4.0, 1.0);
  problem.r_m = {Eigen::Vector2d(3.0, 1.0), PolynomialFromRoots(Eigen::Vector2cd(-1.5, -2.5))};
  problem.A = Eigen::MatrixXd::Zero(3, 3);
  problem.A(0, 0) = -1;
  problem.A(1, 2) = 1;
  problem.A(2, 2) = -2;
  problem.B = Eigen::MatrixXd::Zero(3, 2);
  problem.B(0, 0) = 2;
  problem.B(2, 1) = 1;
  problem.C = Eigen::MatrixXd::Zero(2, 3);
  problem.C(0, 0) = 1;
  problem.C(1, 1) = 1;
  return problem;
}

// The underdetermined plant above: the solution must be the minimum-norm one (dense
// pseudo-inverse of the same equations) and still place the poles.
TEST(Bezout, UnderdeterminedGivesMinimumNormAndCorrectLoop) {
  const BezoutProblem problem = UnderdeterminedProblem();
  const Eigen::MatrixXd& Z0 = problem.Z_p[0];
  const BezoutSolution solution = SolveBezout(problem);
  ASSERT_TRUE(solution.summary.ok) << solution.summary.message;
  EXPECT_FALSE(solution.summary.unique);
  EXPECT_EQ(solution.summary.equations, 5);   // m q + n
  EXPECT_EQ(solution.summary.unknowns, 12);   // m^2 (2 nu - 1)
  EXPECT_EQ(solution.summary.free_parameters, 2);
  Eigen::MatrixXd Kp_expected(2, 2);
  Kp_expected << 2, 0, 0, 1;
  EXPECT_MATRIX_NEAR(solution.K_p, Kp_expected, 1e-14, 0.0);
  EXPECT_LT(solution.summary.bezout_residual, 1e-13);

  // Minimum norm: the solution has no component in the null space of M. Build M densely from
  // the same definition (rows (k, c), columns [C_1 | D_0 | D_1]) and compare with the
  // complete-orthogonal-decomposition minimum-norm solution.
  const int m = 2, cols = 6;
  const std::vector<int> mu = {1, 2};
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(5, cols), F = Eigen::MatrixXd::Zero(5, m);
  int row = 0;
  const Eigen::MatrixXd K0 = solution.controller.K_0;
  for (int c = 0; c < m; ++c) {
    for (int k = 0; k < 1 + mu[c]; ++k, ++row) {
      auto R = [&](int p) { return p >= 0 && p <= 2 ? problem.R_p[p] : Eigen::MatrixXd::Zero(2, 2); };
      auto Z = [&](int p) { return p == 0 ? Z0 : Eigen::MatrixXd::Zero(2, 2); };
      M.block(row, 0, 1, 2) = R(k).col(c).transpose();
      M.block(row, 2, 1, 2) = Z(k).col(c).transpose();
      M.block(row, 4, 1, 2) = Z(k - 1).col(c).transpose();
      // F_k = sum_a rq_a (R_p - K0 R_m Z_p)_{k-a}
      for (int a = 0; a <= 1; ++a) {
        const int p = k - a;
        if (p < 0) continue;
        Eigen::MatrixXd RmZp = Eigen::MatrixXd::Zero(2, 2);
        for (int i = 0; i < 2; ++i)
          if (p < problem.r_m[i].size()) RmZp.row(i) = problem.r_m[i][p] * Z0.row(i);
        F.row(row) += problem.r_q[a] * (R(p) - K0 * RmZp).col(c).transpose();
      }
    }
  }
  // SolveBezout equilibrates (rows to unit norm, then columns) and returns the minimum-norm
  // solution of the equilibrated unknowns Y = D_c^-1 X: the same definition here.
  const Eigen::VectorXd row_scale = M.rowwise().norm().cwiseInverse();
  const Eigen::MatrixXd M_rows = row_scale.asDiagonal() * M;
  const Eigen::VectorXd col_scale = M_rows.colwise().norm().cwiseInverse().transpose();
  const Eigen::MatrixXd X_ref =
      col_scale.asDiagonal() *
      (M_rows * col_scale.asDiagonal()).completeOrthogonalDecomposition().solve(row_scale.asDiagonal() * F);
  Eigen::MatrixXd X(cols, m);
  X << solution.controller.C[0].transpose(), solution.controller.D[0].transpose(), solution.controller.D[1].transpose();
  EXPECT_MATRIX_NEAR(X, X_ref, 1e-11, 1e-11);

  linearize::LinearModel plant;
  plant.A = problem.A;
  plant.B = problem.B;
  plant.C = problem.C;
  plant.D = Eigen::MatrixXd::Zero(2, 2);
  const OutputStructure structure = AnalyseOutputs(plant.A, plant.B, plant.C);
  ASSERT_TRUE(structure.ok);
  EXPECT_EQ(structure.relative_degrees, (std::vector<int>{1, 2}));
  EXPECT_MATRIX_NEAR(structure.L, Kp_expected, 1e-14, 0.0);
  const BezoutVerification check = VerifyBezout(plant, solution.controller, problem.r_m,
                                                TransmissionZeros(plant.A, plant.B, plant.C, structure));
  EXPECT_LT(check.max_pole_error, 1e-6);
  EXPECT_LT(check.model_match_error, 1e-10);
}

// The state-space formulation on SisoProblem, by hand: L = c A B = 1,
// N = c (A^2 + 3 A + 2 I) = [2 2], X = c (A + 5 I)^-1 = [1/5 -1/20]; [dt dq] [X; c] = -N gives
// dt = 40, dq = -10, so D_1 = -10, D_0 = dt + 5 dq = -10 and C_1 = X B dt = -2: the same
// controller from A, B, C without the MFD.
TEST(Bezout, StateSpaceFormulationMatchesHandSolution) {
  BezoutProblem problem = SisoProblem();
  BezoutSolveOptions options;
  options.formulation = BezoutSolveOptions::Formulation::kStateSpace;
  const BezoutSolution solution = SolveBezout(problem, options);
  ASSERT_TRUE(solution.summary.ok) << solution.summary.message;
  EXPECT_EQ(solution.summary.state_space_rank, 2);
  EXPECT_GT(solution.summary.state_space_condition, 1.0);
  EXPECT_NEAR(solution.controller.C[0](0, 0), -2.0, 1e-12);
  EXPECT_NEAR(solution.controller.D[0](0, 0), -10.0, 1e-12);
  EXPECT_NEAR(solution.controller.D[1](0, 0), -10.0, 1e-12);
  EXPECT_LT(solution.summary.bezout_residual, 1e-14);

  // A filter pole on a plant pole (r_q = s + 1, plant pole -1) leaves r_q(A) singular.
  problem.r_q = Eigen::Vector2d(1.0, 1.0);
  const BezoutSolution singular = SolveBezout(problem, options);
  EXPECT_FALSE(singular.summary.ok);
  EXPECT_EQ(singular.summary.termination, "inconsistent");
  EXPECT_NE(singular.summary.message.find("r_q(A) is singular"), std::string::npos) << singular.summary.message;
}

// With free parameters the state-space route spans the same solution set as M (UnderdeterminedProblem) and, with the same equilibration, selects the same controller for each choice.
TEST(Bezout, StateSpaceFormulationSpansTheSameSolutions) {
  const BezoutProblem problem = UnderdeterminedProblem();
  using Choice = BezoutSolveOptions::FreeParameters;
  for (Choice choice : {Choice::kMinimumNormEquilibrated, Choice::kMinimumNormTheta, Choice::kMinimumH2,
                        Choice::kMinimumH2Complementary}) {
    SCOPED_TRACE(static_cast<int>(choice));
    BezoutSolveOptions polynomial, state_space;
    polynomial.free_parameters = state_space.free_parameters = choice;
    state_space.formulation = BezoutSolveOptions::Formulation::kStateSpace;
    const BezoutSolution a = SolveBezout(problem, polynomial), b = SolveBezout(problem, state_space);
    ASSERT_TRUE(a.summary.ok) << a.summary.message;
    ASSERT_TRUE(b.summary.ok) << b.summary.message;
    EXPECT_EQ(b.summary.state_space_rank, 3);  // n equations, m nu = 4 unknowns per row
    EXPECT_LT(b.summary.bezout_residual, 1e-13);
    EXPECT_MATRIX_NEAR(b.controller.Theta(), a.controller.Theta(), 1e-10, 1e-10);
  }
}

// A reference model of relative degree 2 for a relative-degree-1 plant: R_m W_p is improper,
// the design cannot be done and says so.
TEST(Bezout, WrongReferenceDegreeIsInconsistent) {
  BezoutProblem problem;
  problem.Z_p = {Scalar(1.0)};
  problem.R_p = {Scalar(1.0), Scalar(1.0)};  // 1/(s+1)
  problem.nu = 1;
  problem.r_q = Eigen::VectorXd::Ones(1);
  problem.r_m = {Eigen::Vector3d(2.0, 3.0, 1.0)};
  const BezoutSolution solution = SolveBezout(problem);
  EXPECT_FALSE(solution.summary.ok);
  EXPECT_EQ(solution.summary.termination, "inconsistent");
}

// Giving K_0 different from K_p^-1 leaves the leading coefficients: inconsistent.
TEST(Bezout, WrongK0IsInconsistent) {
  BezoutProblem problem;
  problem.Z_p = {Scalar(3.0)};
  problem.R_p = {Scalar(0.0), Scalar(1.0), Scalar(1.0)};
  problem.nu = 2;
  problem.r_q = Eigen::Vector2d(5.0, 1.0);
  problem.r_m = {Eigen::Vector3d(2.0, 3.0, 1.0)};
  problem.K_0 = Scalar(1.0);
  EXPECT_EQ(SolveBezout(problem).summary.termination, "inconsistent");
  problem.K_0.resize(0, 0);
  const BezoutSolution solution = SolveBezout(problem);
  ASSERT_TRUE(solution.summary.ok);
  EXPECT_NEAR(solution.controller.K_0(0, 0), 1.0 / 3.0, 1e-15);
}

// Too small a controller order for a third-order plant (nu = 1 < observability index 3): the
// equations are overdetermined and not solvable for a generic r_m.
TEST(Bezout, TooSmallOrderIsInconsistent) {
  BezoutProblem problem;
  problem.Z_p = {Scalar(1.0)};
  problem.R_p = {Scalar(1.0), Scalar(2.0), Scalar(3.0), Scalar(1.0)};
  problem.nu = 1;
  problem.r_q = Eigen::VectorXd::Ones(1);
  problem.r_m = {PolynomialFromRoots(Eigen::Vector3cd(-1.0, -2.0, -3.0))};
  const BezoutSolution solution = SolveBezout(problem);
  EXPECT_FALSE(solution.summary.ok);
  EXPECT_EQ(solution.summary.termination, "inconsistent");
  EXPECT_GT(solution.summary.rank_augmented, solution.summary.rank);
}

TEST(Bezout, SingularHighFrequencyGainIsReported) {
  BezoutProblem problem;
  Eigen::MatrixXd Z0(2, 2), R0 = Eigen::MatrixXd::Identity(2, 2), R1 = Eigen::MatrixXd::Identity(2, 2);
  Z0 << 1, 1, 1, 1;  // rank one
  problem.Z_p = {Z0};
  problem.R_p = {R0, R1};
  problem.nu = 1;
  problem.r_q = Eigen::VectorXd::Ones(1);
  problem.r_m = {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(2.0, 1.0)};
  EXPECT_EQ(SolveBezout(problem).summary.termination, "singular_high_frequency_gain");
}

TEST(Polynomials, RootsRoundTrip) {
  Eigen::VectorXcd roots(3);
  roots << std::complex<double>(-1, 2), std::complex<double>(-1, -2), -3.0;
  const Eigen::VectorXd p = PolynomialFromRoots(roots);
  EXPECT_NEAR(p[3], 1.0, 0.0);
  EXPECT_NEAR(p[0], 15.0, 1e-13);  // 5 * 3
  const Eigen::VectorXcd back = MatchPoles(roots, PolynomialRoots(p));
  EXPECT_LT((back - roots).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace heliadapt::design
