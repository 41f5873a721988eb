// Cross-check of our MFD (both constructions) against SLICOT TB03AD (an independent orthogonal
// structure-theorem algorithm). The two representations agree only up to a unimodular right
// factor, so they are compared through what is invariant: frequency responses, the (sorted)
// column degrees, and the monic determinants of the denominators — never raw coefficients.
#include <algorithm>
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "mfd/mfd.h"

extern "C" {
// SLICOT TB03AD (no C header on Debian): right/left coprime polynomial matrix representation.
void tb03ad_(const char* leri, const char* equil, const int* n, const int* m, const int* p, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* d, const int* ldd,
             int* nr, int* index, double* pcoeff, const int* ldpco1, const int* ldpco2, double* qcoeff,
             const int* ldqco1, const int* ldqco2, double* vcoeff, const int* ldvco1, const int* ldvco2,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* info, long leri_len,
             long equil_len);
}

namespace heliadapt::mfd {
namespace {

struct Tb03adResult {
  int info = 0;
  int nr = 0;
  std::vector<int> index;  // column degrees of P, non-increasing
  PolynomialMatrix P;      // m x m
  PolynomialMatrix Q;      // p x m
};

// Calls TB03AD with LERI = 'R'. PCOEFF(i, j, k) is the coefficient of s^(index_j - k + 1) of
// P(i, j), k = 1..max index + 1 (leading coefficient first); the same for QCOEFF.
Tb03adResult RightFractionBySlicot(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols()), p = static_cast<int>(C.rows());
  const int mp = std::max(m, p);
  Eigen::MatrixXd a = A;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, mp);
  b.leftCols(m) = B;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(mp, n);
  c.topRows(p) = C;
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(mp, mp);
  const int lda = n, ldb = n, ldc = mp, ldd = mp;
  const int ldp1 = m, ldp2 = m, ldq1 = mp, ldq2 = mp, ldv1 = m, ldv2 = n;
  std::vector<double> pcoeff(ldp1 * ldp2 * (n + 1)), qcoeff(ldq1 * ldq2 * (n + 1)), vcoeff(ldv1 * ldv2 * (n + 1));
  std::vector<int> index(m), iwork(n + mp);
  const int ldwork = 10 * std::max({1, n + std::max(n, 3 * mp), m * (m + 2)});
  std::vector<double> dwork(ldwork);
  const double tol = 0.0;
  Tb03adResult result;
  tb03ad_("R", "S", &n, &m, &p, a.data(), &lda, b.data(), &ldb, c.data(), &ldc, d.data(), &ldd, &result.nr,
          index.data(), pcoeff.data(), &ldp1, &ldp2, qcoeff.data(), &ldq1, &ldq2, vcoeff.data(), &ldv1, &ldv2,
          &tol, iwork.data(), dwork.data(), &ldwork, &result.info, 1, 1);
  result.index = index;
  const int kmax = *std::max_element(index.begin(), index.end());
  std::vector<Eigen::MatrixXd> P(kmax + 1, Eigen::MatrixXd::Zero(m, m)), Q(kmax + 1, Eigen::MatrixXd::Zero(p, m));
  for (int j = 0; j < m; ++j) {
    for (int k = 1; k <= index[j] + 1; ++k) {
      const int power = index[j] - k + 1;
      for (int i = 0; i < m; ++i) P[power](i, j) = pcoeff[i + ldp1 * (j + ldp2 * (k - 1))];
      for (int i = 0; i < p; ++i) Q[power](i, j) = qcoeff[i + ldq1 * (j + ldq2 * (k - 1))];
    }
  }
  result.P = PolynomialMatrix(P);
  result.Q = PolynomialMatrix(Q);
  return result;
}

TEST(SlicotCrossCheckTest, FrequencyResponsesColumnDegreesAndDeterminantsAgreeWithTb03ad) {
  // Worst differences per construction (0: orthogonal, 1: structure theorem).
  double worst_response[2] = {0.0, 0.0}, worst_det[2] = {0.0, 0.0};
  unsigned seed = 100;
  for (const auto& [n, m, p] : std::vector<std::tuple<int, int, int>>{
           {4, 2, 2}, {8, 3, 3}, {12, 4, 2}, {14, 5, 5}, {20, 5, 3}, {15, 1, 2}, {20, 1, 1}}) {
    SCOPED_TRACE("n = " + std::to_string(n) + ", m = " + std::to_string(m) + ", p = " + std::to_string(p));
    std::mt19937 rng(seed++);
    std::normal_distribution<double> normal;
    auto random = [&](int r, int c) {
      return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&]() { return normal(rng); }));
    };
    const Eigen::MatrixXd A = random(n, n) / std::sqrt(double(n)), B = random(n, m), C = random(p, n);
    const Eigen::MatrixXd D = Eigen::MatrixXd::Zero(p, m);
    const Tb03adResult slicot = RightFractionBySlicot(A, B, C);
    for (int c = 0; c < 2; ++c) {
      MfdOptions options;
      options.construction = c == 0 ? MfdConstruction::kOrthogonal : MfdConstruction::kStructureTheorem;
      const RightCoprimeMfd ours = ComputeRightCoprimeMfd(A, B, C, D, options);
      ASSERT_EQ(slicot.info, 0);
      EXPECT_EQ(slicot.nr, n);  // random systems are minimal
      std::vector<int> our_degrees = ours.controllability_indices;
      std::sort(our_degrees.rbegin(), our_degrees.rend());
      EXPECT_EQ(slicot.index, our_degrees);
      EXPECT_EQ(slicot.P.ColumnDegrees(), slicot.index);

      for (const double omega : {0.01, 0.1, 0.7, 1.0, 3.0, 10.0, 100.0}) {
        const std::complex<double> s(0.05, omega);
        const Eigen::MatrixXcd ours_w = ours.Zp.Evaluate(s) * ours.Rp.Evaluate(s).partialPivLu().inverse();
        const Eigen::MatrixXcd slicot_w = slicot.Q.Evaluate(s) * slicot.P.Evaluate(s).partialPivLu().inverse();
        worst_response[c] = std::max(worst_response[c], (ours_w - slicot_w).norm() / slicot_w.norm());
        // Normalised determinants: det P / (leading coefficient of det P) against det R_p
        // (already monic: Gamma_c unit upper triangular).
        const double lead = slicot.P.HighestColumnDegreeCoefficient().determinant();
        const std::complex<double> det_slicot = slicot.P.Evaluate(s).partialPivLu().determinant() / lead;
        const std::complex<double> det_ours = ours.Rp.Evaluate(s).partialPivLu().determinant();
        worst_det[c] = std::max(worst_det[c], std::abs(det_ours - det_slicot) / std::abs(det_ours));
      }
    }
  }
  std::printf("TB03AD agreement (orthogonal / structure theorem): worst relative frequency-response difference "
              "%.3g / %.3g, worst normalised determinant difference %.3g / %.3g\n",
              worst_response[0], worst_response[1], worst_det[0], worst_det[1]);
  // Measured 1.6e-14 / 1.8e-14 (orthogonal) and 3.3e-11 / 3.5e-11 (structure theorem, from the
  // single-input cases n = 15, 20).
  EXPECT_LT(worst_response[0], 1e-12);
  EXPECT_LT(worst_det[0], 1e-12);
  EXPECT_LT(worst_response[1], 1e-10);
  EXPECT_LT(worst_det[1], 1e-10);
}

}  // namespace
}  // namespace heliadapt::mfd
