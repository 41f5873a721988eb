#pragma once
// Continuous-time Lyapunov equation A X + X A^T + Q = 0 (controllability Gramians of the
// Bezout free-parameter choice), by SLICOT SB03MD (Bartels-Stewart on the real Schur form).
// SLICOT rather than a Kronecker solve: the cost is O(n^3) instead of O(n^6), and it reports
// the separation sep(A, -A^T) that says how close A is to having eigenvalues with
// lambda_i + lambda_j = 0.

#include <string>

#include <Eigen/Core>

namespace heliadapt::design {

struct LyapunovResult {
  bool ok = false;
  std::string message;   ///< "solved" or SB03MD's failure
  Eigen::MatrixXd X;     ///< n x n, symmetric
  double residual = 0.0; ///< ||A X + X A^T + Q||_F / ||Q||_F
};

/// Solves A X + X A^T + Q = 0 for symmetric Q (n x n). Needs lambda_i(A) + lambda_j(A) != 0.
LyapunovResult SolveContinuousLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace heliadapt::design
