#include "design/lyapunov.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/error.h"

// SLICOT ships no C header on Debian: the Fortran symbol is declared here (see riccati.cc).
// Hidden lengths follow for DICO, JOB, FACT, TRANA.
extern "C" void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
                        double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
                        double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
                        double* dwork, const int* ldwork, int* info, std::size_t dico_len, std::size_t job_len,
                        std::size_t fact_len, std::size_t trana_len);

namespace heliadapt::design {

LyapunovResult SolveContinuousLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  HELIADAPT_CHECK(A.cols() == n && Q.rows() == n && Q.cols() == n, "SolveContinuousLyapunov: sizes");
  LyapunovResult result;
  if (n == 0) {
    result.ok = true;
    result.message = "solved";
    return result;
  }
  // TRANA = 'T': op(A) = A^T, so SB03MD solves A X + X A^T = scale * C with C = -Q.
  Eigen::MatrixXd a = A, u(n, n), c = -0.5 * (Q + Q.transpose());
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  std::vector<int> iwork(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  const int ldwork = std::max(1, 2 * n * n + 3 * n);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  double scale = 1.0, sep = 0.0, ferr = 0.0;
  int info = 0;
  sb03md_("C", "X", "N", "T", &n, a.data(), &n, u.data(), &n, c.data(), &n, &scale, &sep, &ferr, wr.data(),
          wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
  if (info != 0 || !(scale > 0.0)) {
    result.message = "SLICOT SB03MD failed (info " + std::to_string(info) +
                     (info == n + 1 ? ": A has eigenvalues with lambda_i + lambda_j close to 0)" : ")");
    return result;
  }
  result.X = c / scale;
  result.X = 0.5 * (result.X + result.X.transpose()).eval();
  result.residual = (A * result.X + result.X * A.transpose() + Q).norm() / std::max(Q.norm(), 1e-300);
  result.ok = result.X.allFinite();
  result.message = result.ok ? "solved" : "non-finite solution";
  return result;
}

}  // namespace heliadapt::design
