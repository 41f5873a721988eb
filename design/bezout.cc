#include "design/bezout.h"

#include <SuiteSparseQR.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include "core/error.h"
#include "design/lyapunov.h"

namespace heliadapt::design {
namespace {

using Clock = std::chrono::steady_clock;
using Long = SuiteSparse_long;

int MaxDegree(const MatrixCoefficients& P) { return static_cast<int>(P.size()) - 1; }

Eigen::MatrixXd CoefficientOrZero(const MatrixCoefficients& P, int k, int rows, int cols) {
  if (k < 0 || k >= static_cast<int>(P.size())) return Eigen::MatrixXd::Zero(rows, cols);
  return P[k];
}

MatrixCoefficients Add(const MatrixCoefficients& a, const MatrixCoefficients& b, double b_factor) {
  const int rows = static_cast<int>((a.empty() ? b : a).front().rows());
  const int cols = static_cast<int>((a.empty() ? b : a).front().cols());
  MatrixCoefficients sum(std::max(a.size(), b.size()), Eigen::MatrixXd::Zero(rows, cols));
  for (std::size_t k = 0; k < a.size(); ++k) sum[k] += a[k];
  for (std::size_t k = 0; k < b.size(); ++k) sum[k] += b_factor * b[k];
  return sum;
}

MatrixCoefficients Multiply(const MatrixCoefficients& a, const MatrixCoefficients& b) {
  if (a.empty() || b.empty()) return {};
  MatrixCoefficients product(a.size() + b.size() - 1,
                             Eigen::MatrixXd::Zero(a.front().rows(), b.front().cols()));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) product[i + j].noalias() += a[i] * b[j];
  return product;
}

MatrixCoefficients ScalarTimes(const Eigen::VectorXd& p, const MatrixCoefficients& P) {
  if (p.size() == 0 || P.empty()) return {};
  MatrixCoefficients product(p.size() + P.size() - 1, Eigen::MatrixXd::Zero(P.front().rows(), P.front().cols()));
  for (Eigen::Index i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < P.size(); ++j) product[i + j] += p[i] * P[j];
  return product;
}

/// diag(r_i(s)) P(s): row i convolved with r_i.
MatrixCoefficients RowScale(const std::vector<Eigen::VectorXd>& r, const MatrixCoefficients& P) {
  int extra = 0;
  for (const auto& ri : r) extra = std::max(extra, static_cast<int>(ri.size()) - 1);
  const Eigen::Index rows = P.front().rows(), cols = P.front().cols();
  MatrixCoefficients product(P.size() + extra, Eigen::MatrixXd::Zero(rows, cols));
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index a = 0; a < r[i].size(); ++a)
      for (std::size_t j = 0; j < P.size(); ++j) product[a + j].row(i) += r[i][a] * P[j].row(i);
  return product;
}

double FrobeniusNorm(const MatrixCoefficients& P) {
  double sum = 0.0;
  for (const auto& Pk : P) sum += Pk.squaredNorm();
  return std::sqrt(sum);
}

double MaxAbs(const MatrixCoefficients& P) {
  double value = 0.0;
  for (const auto& Pk : P) value = std::max(value, Pk.cwiseAbs().maxCoeff());
  return value;
}

int PolynomialDegree(const Eigen::VectorXd& p) {
  for (Eigen::Index k = p.size() - 1; k >= 0; --k)
    if (p[k] != 0.0) return static_cast<int>(k);
  return -1;
}

/// RAII for the CHOLMOD workspace and the objects SPQR returns (freed in the destructor).
class Cholmod {
 public:
  Cholmod() { cholmod_l_start(&common_); }
  ~Cholmod() {
    for (auto* s : sparse_) cholmod_l_free_sparse(&s, &common_);
    for (auto* d : dense_) cholmod_l_free_dense(&d, &common_);
    for (auto& [size, p] : perms_) cholmod_l_free(size, sizeof(Long), p, &common_);
    cholmod_l_finish(&common_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
  cholmod_common* common() { return &common_; }
  cholmod_sparse* Keep(cholmod_sparse* s) { if (s) sparse_.push_back(s); return s; }
  cholmod_dense* Keep(cholmod_dense* d) { if (d) dense_.push_back(d); return d; }
  Long* Keep(Long* p, std::size_t size) { if (p) perms_.emplace_back(size, p); return p; }

  cholmod_sparse* FromTriplets(int rows, int cols, const std::vector<Eigen::Triplet<double>>& entries) {
    cholmod_triplet* t = cholmod_l_allocate_triplet(rows, cols, std::max<std::size_t>(1, entries.size()), 0,
                                                    CHOLMOD_REAL, &common_);
    auto* ti = static_cast<Long*>(t->i);
    auto* tj = static_cast<Long*>(t->j);
    auto* tx = static_cast<double*>(t->x);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      ti[k] = entries[k].row();
      tj[k] = entries[k].col();
      tx[k] = entries[k].value();
    }
    t->nnz = entries.size();
    cholmod_sparse* s = cholmod_l_triplet_to_sparse(t, t->nnz, &common_);
    cholmod_l_free_triplet(&t, &common_);
    return Keep(s);
  }
  cholmod_dense* FromDense(const Eigen::MatrixXd& matrix) {
    cholmod_dense* d = cholmod_l_allocate_dense(matrix.rows(), matrix.cols(), std::max<Eigen::Index>(1, matrix.rows()),
                                                CHOLMOD_REAL, &common_);
    Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(d->x), matrix.rows(), matrix.cols()) = matrix;
    return Keep(d);
  }
  static Eigen::MatrixXd ToDense(const cholmod_sparse* s) {
    Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(s->nrow), static_cast<Eigen::Index>(s->ncol));
    const auto* p = static_cast<const Long*>(s->p);
    const auto* i = static_cast<const Long*>(s->i);
    const auto* x = static_cast<const double*>(s->x);
    for (Long col = 0; col < static_cast<Long>(s->ncol); ++col)
      for (Long k = p[col]; k < p[col + 1]; ++k) matrix(i[k], col) += x[k];
    return matrix;
  }
  static Eigen::MatrixXd ToDense(const cholmod_dense* d) {
    return Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(
        static_cast<const double*>(d->x), static_cast<Eigen::Index>(d->nrow), static_cast<Eigen::Index>(d->ncol),
        Eigen::OuterStride<>(static_cast<Eigen::Index>(d->d)));
  }

 private:
  cholmod_common common_;
  std::vector<cholmod_sparse*> sparse_;
  std::vector<cholmod_dense*> dense_;
  std::vector<std::pair<std::size_t, Long*>> perms_;
};

double MaxColumnNorm(int cols, const std::vector<Eigen::Triplet<double>>& entries) {
  Eigen::VectorXd norms = Eigen::VectorXd::Zero(cols);
  for (const auto& e : entries) norms[e.col()] += e.value() * e.value();
  return cols ? std::sqrt(norms.maxCoeff()) : 0.0;
}

}  // namespace

Eigen::VectorXd PolynomialFromRoots(const Eigen::VectorXcd& roots) {
  Eigen::VectorXcd p = Eigen::VectorXcd::Ones(1);
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    Eigen::VectorXcd next = Eigen::VectorXcd::Zero(p.size() + 1);
    next.tail(p.size()) += p;           // s * p
    next.head(p.size()) -= roots[i] * p;  // - root * p
    p = next;
  }
  return p.real();
}

Eigen::VectorXcd PolynomialRoots(const Eigen::VectorXd& coefficients) {
  const int degree = PolynomialDegree(coefficients);
  if (degree <= 0) return Eigen::VectorXcd(0);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
  companion.bottomLeftCorner(degree - 1, degree - 1).setIdentity();
  companion.col(degree - 1) = -coefficients.head(degree) / coefficients[degree];
  return companion.eigenvalues();
}

std::string BezoutSolveOptions::Validate() const {
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1e-2)) return "rank_tolerance must be in (0, 1e-2)";
  if (!(cancellation_tolerance > 0.0 && cancellation_tolerance < 1e-2))
    return "cancellation_tolerance must be in (0, 1e-2)";
  return "";
}

std::string BezoutSolveSummary::BriefReport() const {
  std::ostringstream out;
  out << "Bezout: " << termination << ", " << equations << " equations x " << unknowns / std::max(1, (equations ? 1 : 1))
      << " unknowns (all channels), rank " << rank << " (with RHS " << rank_augmented << "), free parameters "
      << free_parameters << ", condition estimate " << condition_estimate << ", residual " << bezout_residual
      << " (polynomial), " << system_residual << " (system), " << solve_time_s * 1e3 << " ms";
  if (!message.empty()) out << " (" << message << ")";
  return out.str();
}

Eigen::MatrixXd BezoutController::Theta() const {
  const int m = num_channels();
  Eigen::MatrixXd theta(m, m * 2 * nu);
  theta.leftCols(m) = K_0;
  int col = m;
  for (const auto& Ci : C) theta.middleCols(col, m) = Ci, col += m;
  for (const auto& Dj : D) theta.middleCols(col, m) = Dj, col += m;
  return theta;
}

std::vector<int> ColumnDegrees(const MatrixCoefficients& P, double relative_tol) {
  HELIADAPT_CHECK(!P.empty(), "empty polynomial matrix");
  const double threshold = relative_tol * MaxAbs(P);
  std::vector<int> degrees(P.front().cols(), -1);
  for (int k = MaxDegree(P); k >= 0; --k)
    for (Eigen::Index j = 0; j < P[k].cols(); ++j)
      if (degrees[j] < 0 && P[k].col(j).cwiseAbs().maxCoeff() > threshold) degrees[j] = k;
  return degrees;
}

Eigen::MatrixXd HighFrequencyGain(const MatrixCoefficients& Z_p, const MatrixCoefficients& R_p,
                                  const std::vector<int>& mu, const std::vector<int>& d, bool* proper,
                                  double tol) {
  const int m = static_cast<int>(Z_p.front().rows());
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m), Gamma(m, m);
  const double scale = std::max(MaxAbs(Z_p), 1e-300);
  *proper = true;
  for (int j = 0; j < m; ++j) {
    Gamma.col(j) = CoefficientOrZero(R_p, mu[j], m, m).col(j);
    for (int i = 0; i < m; ++i) {
      // Coefficient of s^k in (r_m,i Z_p)(i, j) is dominated for k > mu_j by Z_p(i, j)'s terms of
      // degree > mu_j - d_i; those must vanish for R_m W_p to be proper.
      for (int k = std::max(0, mu[j] - d[i] + 1); k <= MaxDegree(Z_p); ++k)
        if (std::abs(Z_p[k](i, j)) > tol * scale) *proper = false;
      L(i, j) = mu[j] - d[i] >= 0 ? CoefficientOrZero(Z_p, mu[j] - d[i], m, m)(i, j) : 0.0;
    }
  }
  return L * Gamma.inverse();
}

namespace {

// H2 inner products <w phi_a, w phi_b> = (1/2 pi) int (w phi_a)(j omega) conj((w phi_b)(j omega))
// d omega of w = 1/r_m with the basis phi_0 = 1, phi_(1+j) = s^j / r_q (j = 0..q): the
// output Gramian C P C^T of one realisation driven by unit white noise, (q + 2) x (q + 2).
// Controllable companion forms (states eta, s eta, ...): 1/r_m (degree rho >= 1), then 1/r_q
// driven by its output; s^q / r_q is read as w - a^T x_2 (a: r_q's lower coefficients).
bool FilterBasisGram(const Eigen::VectorXd& r_m, const Eigen::VectorXd& r_q, Eigen::MatrixXd* gram,
                     std::string* problem) {
  const int rho = static_cast<int>(r_m.size()) - 1, q = static_cast<int>(r_q.size()) - 1, n = rho + q;
  if (rho < 1) {
    *problem = "the reference model must be strictly proper (deg r_m >= 1)";
    return false;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 1), C = Eigen::MatrixXd::Zero(q + 2, n);
  for (int k = 0; k + 1 < rho; ++k) A(k, k + 1) = 1.0;
  for (int k = 0; k < rho; ++k) A(rho - 1, k) = -r_m[k] / r_m[rho];
  B(rho - 1, 0) = 1.0 / r_m[rho];
  for (int k = 0; k + 1 < q; ++k) A(rho + k, rho + k + 1) = 1.0;
  for (int k = 0; k < q; ++k) A(rho + q - 1, rho + k) = -r_q[k];
  if (q > 0) A(rho + q - 1, 0) = 1.0;  // x_2 is driven by w = eta
  C(0, 0) = 1.0;
  for (int j = 0; j < q; ++j) C(1 + j, rho + j) = 1.0;
  C(1 + q, 0) = 1.0;
  for (int k = 0; k < q; ++k) C(1 + q, rho + k) = -r_q[k];
  const LyapunovResult gramian = SolveContinuousLyapunov(A, B * B.transpose());
  if (!gramian.ok || gramian.residual > 1e-8) {
    *problem = "controllability Gramian of the filter basis: " + gramian.message + " (residual " +
               std::to_string(gramian.residual) + ")";
    return false;
  }
  *gram = C * gramian.X * C.transpose();
  return true;
}

}  // namespace

// The choice of X + N Z minimising the H2 norm of the output's response to unit white input
// disturbances d and output noise n (docs/design.md): with eq. 23 the closed loop has
//   y = W_m K_0^-1 (I - Z_c / r_q) d + W_m K_0^-1 (Z_d / r_q) n   (r -> y stays W_m),
// both affine in Theta. Row i of W_m K_0^-1 is w_i k_i (w_i = 1/r_m,i, k_i row i of K_0^-1),
// so with Y = X K_0^-T the cost splits into one quadratic per column i of Y, whose
// free part Y_i = Y_p,i + N z_i is independent of the others.
bool SelectH2FreeParameters(const BezoutProblem& problem, const Eigen::MatrixXd& K_0, const Eigen::MatrixXd& N,
                            Eigen::MatrixXd* X, double* cost, std::string* message) {
  const int m = static_cast<int>(K_0.rows()), q = problem.nu - 1;
  const Eigen::Index cols = X->rows();
  const Eigen::MatrixXd K = K_0.inverse();
  Eigen::MatrixXd Y = *X * K.transpose();
  *cost = 0.0;
  for (int i = 0; i < m; ++i) {
    Eigen::MatrixXd gram;
    if (!FilterBasisGram(problem.r_m[static_cast<std::size_t>(i)], problem.r_q, &gram, message)) return false;
    // J_i(y) = y^T H y - 2 g^T y + c over the column y of Y; rows of X are (block b, channel c):
    // blocks 0..q-1 hold C_(b+1) (basis s^b / r_q), blocks q..2q hold D_(b-q) (s^(b-q) / r_q).
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(cols, cols);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(cols);
    double constant = 0.0;
    for (int c = 0; c < m; ++c) {
      for (int b = 0; b < q; ++b) {
        g[b * m + c] += K(i, c) * gram(0, 1 + b);
        for (int b2 = 0; b2 < q; ++b2) H(b * m + c, b2 * m + c) += gram(1 + b, 1 + b2);
      }
      for (int j = 0; j <= q; ++j)
        for (int j2 = 0; j2 <= q; ++j2) H((q + j) * m + c, (q + j2) * m + c) += gram(1 + j, 1 + j2);
      constant += K(i, c) * K(i, c) * gram(0, 0);
    }
    if (N.cols() > 0) {
      const Eigen::VectorXd y_p = Y.col(i);
      const Eigen::MatrixXd NHN = N.transpose() * H * N;
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(NHN);
      const Eigen::VectorXd z = cod.solve(N.transpose() * (g - H * y_p));
      Y.col(i) = y_p + N * z;
    }
    *cost += Y.col(i).dot(H * Y.col(i)) - 2.0 * g.dot(Y.col(i)) + constant;
  }
  *X = Y * K_0.transpose();
  return true;
}

// The choice minimising ||T_i||_2^2 + ||T_o||_2^2, the complementary sensitivities at the plant
// input and output (robust stability against multiplicative input and output uncertainty).
// With eq. 23 (docs/design.md):
//   T_i = (I - G) + G Z_c / r_q,  G = (R_m W_p)^-1 K_0^-1 = W_p^-1 W_m K_0^-1 (biproper, G(inf) = I),
//   T_o = W_m K_0^-1 Z_d / r_q,
// both affine in Theta, so the cost is a quadratic in vec(X) (X = Theta^T, cols x m, entry
// (a, r) at r cols + a) minimised over X + N Z. G from the state space of the plant:
// R_m W_p = Phi (sI - A)^-1 B + L with Phi_i = sum_k r_m,i[k] C_i A^k, L_i = C_i A^(rho_i-1) B,
// so G = (A - B L^-1 Phi, B L^-1 K, -L^-1 Phi, L^-1 K); its poles are the plant's transmission
// zeros and the roots of r_m (stable for a minimum-phase plant). The inner products of
// [I - G, G s^b / r_q] are B^T Q B with Q the observability Gramian of one realisation.
bool SelectComplementaryFreeParameters(const BezoutProblem& problem, const Eigen::MatrixXd& K_0,
                                       const Eigen::MatrixXd& N, Eigen::MatrixXd* X, double* cost,
                                       std::string* message) {
  const int m = static_cast<int>(K_0.rows()), q = problem.nu - 1;
  const int cols = static_cast<int>(X->rows());
  if (problem.A.size() == 0) {
    *message = "the complementary-sensitivity choice needs the plant's state space (BezoutProblem::A, B, C)";
    return false;
  }
  const Eigen::MatrixXd& A = problem.A;
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd K = K_0.inverse();
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(m, n), L(m, m);
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd& r_m = problem.r_m[static_cast<std::size_t>(i)];
    const int rho = static_cast<int>(r_m.size()) - 1;
    Eigen::RowVectorXd row = problem.C.row(i);
    for (int k = 0; k <= rho; ++k) {
      if (k == rho - 1) L.row(i) = row * problem.B;
      Phi.row(i) += r_m[k] * row;
      row = row * A;
    }
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> L_lu(L);
  if (!L_lu.isInvertible()) {
    *message = "L = [C_i A^(rho_i - 1) B] is singular";
    return false;
  }
  const Eigen::MatrixXd A_g = A - problem.B * L_lu.solve(Phi), B_g = problem.B * L_lu.solve(K), C_g = -L_lu.solve(Phi);
  // Filter bank sum_b (s^b / r_q) u_(r,b) per channel r in observer companion form.
  const int nf = m * q, nt = n + nf, ni = m + nf;
  Eigen::MatrixXd A_t = Eigen::MatrixXd::Zero(nt, nt), B_t = Eigen::MatrixXd::Zero(nt, ni), C_t = Eigen::MatrixXd::Zero(m, nt);
  Eigen::MatrixXd C_f = Eigen::MatrixXd::Zero(m, nf);
  for (int r = 0; r < m; ++r) {
    const int o = n + r * q;
    for (int k = 0; k < q; ++k) {
      if (k > 0) A_t(o + k, o + k - 1) = 1.0;
      A_t(o + k, o + q - 1) = -problem.r_q[k];
      B_t(o + k, m + r * q + k) = 1.0;
    }
    if (q > 0) C_f(r, r * q + q - 1) = 1.0;
  }
  A_t.topLeftCorner(n, n) = A_g;
  A_t.topRightCorner(n, nf) = B_g * C_f;
  B_t.topLeftCorner(n, m) = -B_g;
  C_t.leftCols(n) = C_g;
  C_t.rightCols(nf) = C_f;
  const LyapunovResult gramian = SolveContinuousLyapunov(A_t.transpose(), C_t.transpose() * C_t);
  if (!gramian.ok || gramian.residual > 1e-8) {
    *message = "observability Gramian of the complementary sensitivity: " + gramian.message + " (residual " +
               std::to_string(gramian.residual) + ")";
    return false;
  }
  const Eigen::MatrixXd Gamma = B_t.transpose() * gramian.X * B_t;  // ni x ni

  // J(v) = v^T H v - 2 g^T v + constant over v = vec(X).
  const int nv = cols * m;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nv, nv);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(nv);
  double constant = 0.0;
  auto index = [cols](int row, int column) { return column * cols + row; };
  for (int c = 0; c < m; ++c) {  // T_i, column c: input d = e_c plus the C blocks of channel c
    constant += Gamma(c, c);
    for (int r = 0; r < m; ++r)
      for (int b = 0; b < q; ++b) {
        const int u = m + r * q + b, v = index(b * m + c, r);
        g[v] -= Gamma(c, u);
        for (int r2 = 0; r2 < m; ++r2)
          for (int b2 = 0; b2 < q; ++b2) H(v, index(b2 * m + c, r2)) += Gamma(u, m + r2 * q + b2);
      }
  }
  for (int i = 0; i < m; ++i) {  // T_o: row i of W_m K_0^-1 is w_i k_i
    Eigen::MatrixXd gram;
    if (!FilterBasisGram(problem.r_m[static_cast<std::size_t>(i)], problem.r_q, &gram, message)) return false;
    for (int c = 0; c < m; ++c)
      for (int j = 0; j <= q; ++j)
        for (int j2 = 0; j2 <= q; ++j2)
          for (int r = 0; r < m; ++r)
            for (int r2 = 0; r2 < m; ++r2)
              H(index((q + j) * m + c, r), index((q + j2) * m + c, r2)) += K(i, r) * K(i, r2) * gram(1 + j, 1 + j2);
  }
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(X->data(), nv);
  if (N.cols() > 0) {
    const Eigen::Index f = N.cols();
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nv, f * m);  // I_m (x) N
    for (int r = 0; r < m; ++r) T.block(r * cols, r * f, cols, f) = N;
    const Eigen::MatrixXd TH = T.transpose() * H;
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(TH * T);
    v += T * cod.solve(T.transpose() * g - TH * v);
  }
  *cost = v.dot(H * v) - 2.0 * g.dot(v) + constant;
  *X = Eigen::Map<const Eigen::MatrixXd>(v.data(), cols, m);
  return true;
}

// The state-space route of eq. 23 (bezout.h). Row (c, k) of X is c_c A^k W^-1 with W = r_q(A):
// it satisfies X A - F X = G C for the companion filters (rows k < q - 1: X_k A = X_(k+1);
// row q - 1: X_(q-1) A + sum_k a_k X_k = c_c r_q(A) W^-1 = c_c), so one LU of W replaces a
// general Sylvester solver.
bool StateSpaceBezoutSolutions(const BezoutProblem& problem, const Eigen::MatrixXd& K_0, double rank_tolerance,
                               Eigen::MatrixXd* X_p, Eigen::MatrixXd* N_theta, int* rank, double* condition,
                               std::string* message) {
  const Eigen::MatrixXd& A = problem.A;
  const Eigen::MatrixXd& B = problem.B;
  const Eigen::MatrixXd& C = problem.C;
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols()), q = problem.nu - 1;
  HELIADAPT_CHECK(n > 0 && A.cols() == n && B.rows() == n && C.rows() == m && C.cols() == n,
                  "the state-space formulation needs BezoutProblem::A (n x n), B (n x m), C (m x n)");
  const Eigen::VectorXd& a = problem.r_q;  // a[q] = 1
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  // L and N = [c_i r_m,i(A)] (Horner).
  Eigen::MatrixXd L(m, m), Nx(m, n);
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd& r = problem.r_m[i];
    const int rho = PolynomialDegree(r);
    Eigen::RowVectorXd row = C.row(i);
    for (int k = 0; k + 1 < rho; ++k) row = row * A;
    L.row(i) = row * B;
    Eigen::RowVectorXd horner = C.row(i) * r[rho];
    for (int k = rho - 1; k >= 0; --k) horner = horner * A + r[k] * C.row(i);
    Nx.row(i) = horner;
  }
  const double k0l_error = (K_0 * L - Eigen::MatrixXd::Identity(m, m)).norm() / std::sqrt(static_cast<double>(m));
  if (!(k0l_error < 1e-8)) {
    *message = "K_0 L differs from I by " + std::to_string(k0l_error) +
               " (L = [c_i A^(rho_i - 1) B]): K_0 is not the state-space K_p^-1";
    return false;
  }

  Eigen::MatrixXd W = q > 0 ? Eigen::MatrixXd(a[q] * I) : I;
  for (int k = q - 1; k >= 0; --k) W = W * A + a[k] * I;
  const Eigen::FullPivLU<Eigen::MatrixXd> w_lu(W.transpose());
  if (q > 0 && w_lu.rank() < n) {
    *message = "r_q(A) is singular: a filter pole (root of r_q) is an eigenvalue of the plant";
    return false;
  }
  // Phi = [X; C], rows (c, k) at c q + k, then C's m rows.
  const int unknowns = m * q + m;
  Eigen::MatrixXd Phi(unknowns, n);
  for (int c = 0; c < m; ++c) {
    if (q == 0) break;
    // c W^-1 from W^T y = c^T; since W^-1 and A commute, c A^k W^-1 = (c W^-1) A^k.
    Eigen::RowVectorXd row = w_lu.solve(Eigen::VectorXd(C.row(c).transpose())).transpose();
    for (int k = 0; k < q; ++k) {
      Phi.row(c * q + k) = row;
      row = row * A;
    }
  }
  Phi.bottomRows(m) = C;

  // Each row i of [Dt D_q] solves Phi^T z_i = -(K_0 N)_i^T. Equilibrate the unknowns (rows of
  // Phi span powers of A), minimum norm in the scaled unknowns.
  Eigen::VectorXd scale(unknowns);
  for (int r = 0; r < unknowns; ++r) scale[r] = Phi.row(r).norm() > 0.0 ? 1.0 / Phi.row(r).norm() : 1.0;
  const Eigen::MatrixXd PhiT_scaled = (scale.asDiagonal() * Phi).transpose();  // n x unknowns
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(PhiT_scaled);
  cod.setThreshold(rank_tolerance);
  const Eigen::MatrixXd rhs = -(K_0 * Nx).transpose();  // n x m
  const Eigen::MatrixXd Z = scale.asDiagonal() * cod.solve(rhs);  // unknowns x m
  *rank = static_cast<int>(cod.rank());
  {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(PhiT_scaled);
    const Eigen::VectorXd sv = svd.singularValues();
    *condition = sv.size() ? sv[0] / std::max(sv[sv.size() - 1], 1e-300) : 0.0;
  }
  const Eigen::Index nullity = unknowns - cod.rank();
  Eigen::MatrixXd Nz(unknowns, nullity);
  if (nullity > 0) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(PhiT_scaled.transpose());
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(unknowns, unknowns);
    Nz = scale.asDiagonal() * Q.rightCols(nullity);
  }

  // z (one column per output row i of Theta, or per null direction) -> Theta^T column in
  // SolveBezout's order [C_1 .. C_q, D_0 .. D_q], block b at rows b m .. b m + m - 1.
  const Eigen::MatrixXd XB = Phi.topRows(m * q) * B;  // m q x m
  const auto to_theta = [&](const Eigen::VectorXd& z) {
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(m * (2 * q + 1));
    const Eigen::VectorXd dq = z.tail(m);
    // Markov parameters M_j = Dt F^(j-1) X B (1 x m per row), F applied by channel block.
    std::vector<Eigen::RowVectorXd> markov;
    Eigen::MatrixXd Y = XB;
    for (int j = 1; j <= q; ++j) {
      markov.push_back(z.head(m * q).transpose() * Y);
      Eigen::MatrixXd FY(m * q, m);
      for (int c = 0; c < m; ++c) {
        for (int k = 0; k + 1 < q; ++k) FY.row(c * q + k) = Y.row(c * q + k + 1);
        Eigen::RowVectorXd last = Eigen::RowVectorXd::Zero(m);
        for (int k = 0; k < q; ++k) last -= a[k] * Y.row(c * q + k);
        FY.row(c * q + q - 1) = last;
      }
      Y = FY;
    }
    for (int k = 0; k < q; ++k) {  // C_(k+1) row = sum_(j=1)^(q-k) a_(k+j) M_j
      Eigen::RowVectorXd numerator = Eigen::RowVectorXd::Zero(m);
      for (int j = 1; j <= q - k; ++j) numerator += a[k + j] * markov[j - 1];
      theta.segment(k * m, m) = numerator.transpose();
    }
    for (int j = 0; j < q; ++j)  // D_j = Dt_j + a_j D_q; Dt_j's column c is z[c q + j]
      for (int c = 0; c < m; ++c) theta[(q + j) * m + c] = z[c * q + j] + a[j] * dq[c];
    theta.segment(2 * q * m, m) = dq;
    return theta;
  };
  X_p->resize(m * (2 * q + 1), m);
  for (int i = 0; i < m; ++i) X_p->col(i) = to_theta(Z.col(i));
  N_theta->resize(m * (2 * q + 1), nullity);
  for (Eigen::Index f = 0; f < nullity; ++f) N_theta->col(f) = to_theta(Nz.col(f));
  return true;
}

namespace {

/// Marks `solution` failed (termination, message, time since `start`); returns false for the
/// caller to pass on.
bool Fail(BezoutSolution* solution, const std::string& termination, const std::string& message,
          Clock::time_point start) {
  solution->summary.ok = false;
  solution->summary.termination = termination;
  solution->summary.message = message;
  solution->summary.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return false;
}

/// Eq. 23 as the linear system M Theta^T = F, as assembled and equilibrated.
struct BezoutSystem {
  int rows = 0, cols = 0;
  std::vector<Eigen::Triplet<double>> entries;      ///< M, equilibrated (after Equilibrate)
  Eigen::MatrixXd rhs;                              ///< F, row-scaled (after Equilibrate)
  std::vector<Eigen::Triplet<double>> raw_entries;  ///< M as assembled
  Eigen::MatrixXd raw_rhs;                          ///< F as assembled
  Eigen::VectorXd row_scale, col_scale;
};

/// Fills solution->K_p from the column degrees mu and the controller's K_0 (given, or K_p^-1);
/// false (solution failed) when W_m^-1 W_p is not proper or K_p is singular.
bool HighFrequencyGainAndK0(const BezoutProblem& problem, const std::vector<int>& mu, Clock::time_point start,
                            BezoutSolution* solution) {
  const int m = static_cast<int>(mu.size());
  std::vector<int> d(m);
  for (int i = 0; i < m; ++i) {
    d[i] = PolynomialDegree(problem.r_m[i]);
    HELIADAPT_CHECK(d[i] >= 0 && problem.r_m[i][d[i]] == 1.0, "r_m entries must be monic");
  }
  bool proper = true;
  solution->K_p = HighFrequencyGain(problem.Z_p, problem.R_p, mu, d, &proper);
  if (!proper) {
    return Fail(solution, "inconsistent",
                "W_m^-1 W_p is not proper: a reference-model row has a higher degree than the plant's "
                "relative degree",
                start);
  }
  if (problem.K_0.size() != 0) {
    solution->controller.K_0 = problem.K_0;
  } else {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(solution->K_p);
    const double smax = svd.singularValues().maxCoeff(), smin = svd.singularValues().minCoeff();
    if (!(smin > 1e-12 * smax)) {
      return Fail(solution, "singular_high_frequency_gain",
                  "K_p is singular (sigma_min / sigma_max = " + std::to_string(smax > 0 ? smin / smax : 0.0) +
                      "): the interactor is not diagonal for this W_m; add a precompensator (eq. 29)",
                  start);
    }
    solution->controller.K_0 = solution->K_p.inverse();
  }
  return true;
}

/// The right side F = r_q (R_p - K_0 R_m Z_p) with its two terms (*rqRp, *rqK0RmZp); fills
/// summary->leading_cancellation, what is left of the coefficients that must cancel (column c
/// of F must have degree <= q + mu_c - 1).
MatrixCoefficients RightSide(const BezoutProblem& problem, const Eigen::MatrixXd& K0, const std::vector<int>& mu,
                             MatrixCoefficients* rqRp, MatrixCoefficients* rqK0RmZp, BezoutSolveSummary* summary) {
  const int m = static_cast<int>(mu.size());
  const int q = problem.nu - 1;
  MatrixCoefficients K0RmZp = RowScale(problem.r_m, problem.Z_p);
  for (auto& coefficient : K0RmZp) coefficient = K0 * coefficient;
  *rqRp = ScalarTimes(problem.r_q, problem.R_p);
  *rqK0RmZp = ScalarTimes(problem.r_q, K0RmZp);
  const MatrixCoefficients F = Add(*rqRp, *rqK0RmZp, -1.0);
  const double f_scale = std::max({MaxAbs(*rqRp), MaxAbs(*rqK0RmZp), 1e-300});
  for (int c = 0; c < m; ++c)
    for (int k = q + mu[c]; k <= MaxDegree(F); ++k)
      summary->leading_cancellation = std::max(summary->leading_cancellation, F[k].col(c).cwiseAbs().maxCoeff() / f_scale);
  return F;
}

/// Assembles M (rows: (k, c) with k = 0..q + mu_c - 1; columns: b m + c' for block b of
/// Theta) and F into system->entries, rhs, rows and cols.
void AssembleSystem(const BezoutProblem& problem, const MatrixCoefficients& F, const std::vector<int>& mu,
                    BezoutSystem* system) {
  const int m = static_cast<int>(mu.size());
  const int q = problem.nu - 1;
  std::vector<int> row_offset(m + 1, 0);
  for (int c = 0; c < m; ++c) row_offset[c + 1] = row_offset[c] + q + mu[c];
  const int rows = row_offset[m], cols = m * (2 * q + 1);
  system->rows = rows;
  system->cols = cols;
  std::vector<Eigen::Triplet<double>>& entries = system->entries;
  entries.reserve(static_cast<std::size_t>(rows) * m * 4);
  Eigen::MatrixXd& rhs = system->rhs;
  rhs = Eigen::MatrixXd::Zero(rows, m);
  for (int c = 0; c < m; ++c) {
    for (int k = 0; k < q + mu[c]; ++k) {
      const int row = row_offset[c] + k;
      for (int i = 1; i <= q; ++i) {  // C_i s^(i-1) R_p
        const int power = k - i + 1;
        if (power < 0 || power > MaxDegree(problem.R_p)) continue;
        for (int cp = 0; cp < m; ++cp) {
          const double value = problem.R_p[power](cp, c);
          if (value != 0.0) entries.emplace_back(row, (i - 1) * m + cp, value);
        }
      }
      for (int j = 0; j <= q; ++j) {  // D_j s^j Z_p
        const int power = k - j;
        if (power < 0 || power > MaxDegree(problem.Z_p)) continue;
        for (int cp = 0; cp < m; ++cp) {
          const double value = problem.Z_p[power](cp, c);
          if (value != 0.0) entries.emplace_back(row, (q + j) * m + cp, value);
        }
      }
      if (k <= MaxDegree(F)) rhs.row(row) = F[k].col(c).transpose();
    }
  }
}

/// Equilibrates the system before factorizing (keeping the raw M and F for the residual): the
/// columns of M hold coefficients of R_p and Z_p, which on the helicopter differ by over four
/// decades (2e3 .. 8e7), and the rows powers of s. Unscaled, SPQR's threshold rank decision (a
/// column counts as dead below tol) dropped a direction the solution needs and the basic
/// solution came back with |Theta| ~ 1e85 (hover, nu = 4). Rows are scaled to unit norm, then
/// columns; the solve is in Y = D_c^-1 X, and the minimum norm below is that of Y (the
/// equilibrated unknowns).
void Equilibrate(BezoutSystem* system) {
  const int rows = system->rows, cols = system->cols;
  std::vector<Eigen::Triplet<double>>& entries = system->entries;
  system->raw_entries = entries;
  system->raw_rhs = system->rhs;
  Eigen::VectorXd& row_scale = system->row_scale;
  Eigen::VectorXd& col_scale = system->col_scale;
  row_scale = Eigen::VectorXd::Zero(rows);
  col_scale = Eigen::VectorXd::Zero(cols);
  for (const auto& e : entries) row_scale[e.row()] += e.value() * e.value();
  for (int r = 0; r < rows; ++r) row_scale[r] = row_scale[r] > 0.0 ? 1.0 / std::sqrt(row_scale[r]) : 1.0;
  for (const auto& e : entries) col_scale[e.col()] += std::pow(e.value() * row_scale[e.row()], 2);
  for (int c = 0; c < cols; ++c) col_scale[c] = col_scale[c] > 0.0 ? 1.0 / std::sqrt(col_scale[c]) : 1.0;
  for (auto& e : entries) e = Eigen::Triplet<double>(e.row(), e.col(), e.value() * row_scale[e.row()] * col_scale[e.col()]);
  system->rhs = row_scale.asDiagonal() * system->rhs;
}

/// SPQR of the equilibrated M: fills summary's rank, condition_estimate and rank_augmented
/// (the rank of [M, F] with F scaled to M's column norms, for consistency), *rank and the
/// basic solution *X; false (solution failed) when SPQR fails.
bool SpqrRankAndConsistency(const BezoutSystem& system, const BezoutSolveOptions& options, Clock::time_point start,
                            Long* rank_out, Eigen::MatrixXd* X, BezoutSolution* solution) {
  BezoutSolveSummary& summary = solution->summary;
  const int rows = system.rows, cols = system.cols;
  const int m = static_cast<int>(system.rhs.cols());
  const std::vector<Eigen::Triplet<double>>& entries = system.entries;
  const Eigen::MatrixXd& rhs = system.rhs;
  Cholmod cholmod;
  cholmod_common* cc = cholmod.common();
  const double column_scale = std::max(MaxColumnNorm(cols, entries), 1e-300);
  const double tol = options.rank_tolerance * column_scale;
  cholmod_sparse* M = cholmod.FromTriplets(rows, cols, entries);
  cholmod_dense* B = cholmod.FromDense(rhs);
  cholmod_dense* QtB = nullptr;
  cholmod_sparse* R = nullptr;
  Long* E = nullptr;
  const Long rank = SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, tol, 0, M, B, &QtB, &R, &E, cc);
  cholmod.Keep(QtB);
  cholmod.Keep(R);
  cholmod.Keep(E, static_cast<std::size_t>(cols));
  if (rank < 0 || QtB == nullptr || R == nullptr) {
    return Fail(solution, "spqr_failed", "SuiteSparseQR failed (status " + std::to_string(cc->status) + ")", start);
  }
  *rank_out = rank;
  summary.rank = static_cast<int>(rank);
  const Eigen::MatrixXd R_dense = Cholmod::ToDense(R);
  const Eigen::MatrixXd C_dense = Cholmod::ToDense(QtB);
  *X = Eigen::MatrixXd::Zero(cols, m);
  if (rank > 0) {
    const Eigen::MatrixXd R11 = R_dense.topLeftCorner(rank, rank);
    const Eigen::MatrixXd z = R11.triangularView<Eigen::Upper>().solve(C_dense.topRows(rank));
    for (Long j = 0; j < rank; ++j) X->row(E ? E[j] : j) = z.row(j);
    const Eigen::VectorXd diagonal = R11.diagonal().cwiseAbs();
    summary.condition_estimate = diagonal.maxCoeff() / std::max(diagonal.minCoeff(), 1e-300);
  }

  // Consistency: rank of [M, F] with F scaled to M's column norms.
  std::vector<Eigen::Triplet<double>> augmented = entries;
  const double f_norm = std::max(rhs.colwise().norm().maxCoeff(), 1e-300);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < m; ++c)
      if (rhs(r, c) != 0.0) augmented.emplace_back(r, cols + c, rhs(r, c) * column_scale / f_norm);
  cholmod_sparse* Maug = cholmod.FromTriplets(rows, cols + m, augmented);
  cholmod_sparse* Raug = nullptr;
  Long* Eaug = nullptr;
  const Long rank_aug = SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, tol, 0, Maug, &Raug, &Eaug, cc);
  cholmod.Keep(Raug);
  cholmod.Keep(Eaug, static_cast<std::size_t>(cols + m));
  summary.rank_augmented = static_cast<int>(rank_aug);
  return true;
}

/// The solution *X the options choose: the minimum-norm one (of the equilibrated unknowns, by
/// either formulation), or the point of X + N Z of minimum |Theta|, H2 cost or complementary
/// H2 cost; false (solution failed) when the state-space route or the H2 selection fails.
bool ChooseSolution(const BezoutProblem& problem, const BezoutSystem& system, const BezoutSolveOptions& options,
                    Long rank, Clock::time_point start, Eigen::MatrixXd* X_out, BezoutSolution* solution) {
  BezoutSolveSummary& summary = solution->summary;
  const int rows = system.rows, cols = system.cols;
  const Eigen::VectorXd& col_scale = system.col_scale;
  Eigen::MatrixXd& X = *X_out;
  // Minimum-norm solution (of the equilibrated unknowns) by a dense complete orthogonal
  // decomposition of the same equilibrated M. SPQR gives the rank, the consistency test and
  // the condition estimate; its basic solution projected onto the row space of M (Q of SPQR's
  // QR of M^T), the earlier route, was measured less accurate on the helicopter (hover,
  // nu = 5: closed-loop pole cluster error 7e-4 and W_m mismatch 4e-5 against 7e-7 and 8e-8
  // with the dense decomposition), and M is small (at most a few hundred entries a side).
  Eigen::MatrixXd dense(rows, cols);
  dense.setZero();
  for (const auto& e : system.entries) dense(e.row(), e.col()) += e.value();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(dense);
  cod.setThreshold(options.rank_tolerance);
  if (cod.rank() != rank) {
    summary.message = "dense rank " + std::to_string(cod.rank()) + " differs from SPQR's rank " + std::to_string(rank);
  }
  Eigen::Index nullity = cols - cod.rank();
  Eigen::MatrixXd N(cols, 0);
  const bool state_space = options.formulation == BezoutSolveOptions::Formulation::kStateSpace;
  if (state_space) {
    // The same solution set from A, B, C; the minimum equilibrated norm (the default choice)
    // is then taken over it with M's column scaling, so both formulations pick the same
    // controller when both are accurate.
    std::string problem_ss;
    if (!StateSpaceBezoutSolutions(problem, solution->controller.K_0, options.rank_tolerance, &X, &N,
                                   &summary.state_space_rank, &summary.state_space_condition, &problem_ss))
      return Fail(solution, "inconsistent", problem_ss, start);
    nullity = N.cols();
    if (nullity > 0 && options.free_parameters == BezoutSolveOptions::FreeParameters::kMinimumNormEquilibrated) {
      const Eigen::VectorXd inverse_scale = col_scale.cwiseInverse();
      const Eigen::MatrixXd scaled_N = inverse_scale.asDiagonal() * N;
      X -= N * scaled_N.completeOrthogonalDecomposition().solve(inverse_scale.asDiagonal() * X);
    }
  } else {
    X = col_scale.asDiagonal() * cod.solve(system.rhs);
    if (nullity > 0 && options.free_parameters != BezoutSolveOptions::FreeParameters::kMinimumNormEquilibrated) {
      // Null space of the equilibrated M from a QR of its transpose (the trailing columns of
      // Q), mapped to Theta's coordinates, N = D_c N_y: every solution is X + N Z.
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(dense.transpose());
      const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(cols, cols);
      N = col_scale.asDiagonal() * Q.rightCols(nullity);
    }
  }
  if (nullity > 0 && options.free_parameters != BezoutSolveOptions::FreeParameters::kMinimumNormEquilibrated) {
    if (options.free_parameters == BezoutSolveOptions::FreeParameters::kMinimumNormTheta) {
      X -= N * N.colPivHouseholderQr().solve(X);  // the point of X + N Z nearest 0
    } else {
      std::string problem_h2;
      const bool selected =
          options.free_parameters == BezoutSolveOptions::FreeParameters::kMinimumH2
              ? SelectH2FreeParameters(problem, solution->controller.K_0, N, &X, &summary.h2_cost, &problem_h2)
              : SelectComplementaryFreeParameters(problem, solution->controller.K_0, N, &X,
                                                  &summary.h2_complementary_cost, &problem_h2);
      if (!selected) return Fail(solution, "h2_selection_failed", problem_h2, start);
    }
  }
  return true;
}

/// Both H2 costs of the chosen solution X, for comparison (N with no columns: X unchanged);
/// NaN where they cannot be evaluated.
void CostsOfSolution(const BezoutProblem& problem, const BezoutSolveOptions& options, const Eigen::MatrixXd& X,
                     int cols, BezoutSolution* solution) {
  BezoutSolveSummary& summary = solution->summary;
  Eigen::MatrixXd unchanged = X;
  std::string ignored;
  const Eigen::MatrixXd none(cols, 0);
  if (options.free_parameters != BezoutSolveOptions::FreeParameters::kMinimumH2 &&
      !SelectH2FreeParameters(problem, solution->controller.K_0, none, &unchanged, &summary.h2_cost, &ignored))
    summary.h2_cost = std::numeric_limits<double>::quiet_NaN();
  if (options.free_parameters != BezoutSolveOptions::FreeParameters::kMinimumH2Complementary &&
      (problem.A.size() == 0 || !SelectComplementaryFreeParameters(problem, solution->controller.K_0, none, &unchanged,
                                                                    &summary.h2_complementary_cost, &ignored)))
    summary.h2_complementary_cost = std::numeric_limits<double>::quiet_NaN();
}

/// Fills summary's system_residual (of the assembled system) and bezout_residual (eq. 23
/// recomputed with polynomial products, relative to the size of its terms).
void Residuals(const BezoutProblem& problem, const BezoutSystem& system, const Eigen::MatrixXd& X,
               const MatrixCoefficients& F, const MatrixCoefficients& rqRp, const MatrixCoefficients& rqK0RmZp,
               BezoutSolution* solution) {
  BezoutSolveSummary& summary = solution->summary;
  const int q = problem.nu - 1;
  const Eigen::MatrixXd& raw_rhs = system.raw_rhs;
  Eigen::MatrixXd dense_M = Eigen::MatrixXd::Zero(system.rows, system.cols);
  for (const auto& e : system.raw_entries) dense_M(e.row(), e.col()) += e.value();
  summary.system_residual =
      (dense_M * X - raw_rhs).norm() / std::max(dense_M.norm() * X.norm() + raw_rhs.norm(), 1e-300);
  const MatrixCoefficients& lhs_d = solution->controller.D;
  const MatrixCoefficients ZcRp = q > 0 ? Multiply(solution->controller.C, problem.R_p) : MatrixCoefficients{};
  const MatrixCoefficients ZdZp = Multiply(lhs_d, problem.Z_p);
  const MatrixCoefficients lhs = ZcRp.empty() ? ZdZp : Add(ZcRp, ZdZp, 1.0);
  const MatrixCoefficients difference = Add(lhs, F, -1.0);
  summary.bezout_residual =
      FrobeniusNorm(difference) /
      std::max(FrobeniusNorm(ZcRp) + FrobeniusNorm(ZdZp) + FrobeniusNorm(rqRp) + FrobeniusNorm(rqK0RmZp), 1e-300);
}

}  // namespace

BezoutSolution SolveBezout(const BezoutProblem& problem, const BezoutSolveOptions& options) {
  const auto start = Clock::now();
  HELIADAPT_CHECK(options.Validate().empty(), options.Validate());
  HELIADAPT_CHECK(!problem.Z_p.empty() && !problem.R_p.empty(), "Z_p and R_p need coefficients");
  const int m = static_cast<int>(problem.R_p.front().rows());
  HELIADAPT_CHECK(problem.R_p.front().cols() == m && problem.Z_p.front().rows() == m &&
                      problem.Z_p.front().cols() == m, "Z_p and R_p must be m x m");
  HELIADAPT_CHECK(problem.nu >= 1, "nu must be >= 1");
  HELIADAPT_CHECK(PolynomialDegree(problem.r_q) == problem.nu - 1 && problem.r_q[problem.nu - 1] == 1.0,
                  "r_q must be monic of degree nu - 1");
  HELIADAPT_CHECK(static_cast<int>(problem.r_m.size()) == m, "one r_m per output");
  const int q = problem.nu - 1;
  BezoutSolution solution;
  BezoutSolveSummary& summary = solution.summary;
  solution.controller.nu = problem.nu;
  solution.controller.r_q = problem.r_q;
  summary.unknowns = m * m * (2 * q + 1);

  const std::vector<int> mu = problem.column_degrees.empty() ? ColumnDegrees(problem.R_p) : problem.column_degrees;
  HELIADAPT_CHECK(static_cast<int>(mu.size()) == m, "one column degree per column");
  if (!HighFrequencyGainAndK0(problem, mu, start, &solution)) return solution;

  // Right side F = r_q (R_p - K_0 R_m Z_p); its column c must have degree <= q + mu_c - 1.
  MatrixCoefficients rqRp, rqK0RmZp;
  const MatrixCoefficients F = RightSide(problem, solution.controller.K_0, mu, &rqRp, &rqK0RmZp, &summary);
  if (summary.leading_cancellation > options.cancellation_tolerance) {
    Fail(&solution, "inconsistent",
         "the right side of eq. 23 keeps its leading column coefficients (relative " +
             std::to_string(summary.leading_cancellation) +
             "): K_0 is not K_p^-1 or the reference-model degrees do not match the plant",
         start);
    return solution;
  }

  BezoutSystem system;
  AssembleSystem(problem, F, mu, &system);
  summary.equations = system.rows;
  const int cols = system.cols;
  Equilibrate(&system);
  Long rank = 0;
  Eigen::MatrixXd X;
  if (!SpqrRankAndConsistency(system, options, start, &rank, &X, &solution)) return solution;
  if (!ChooseSolution(problem, system, options, rank, start, &X, &solution)) return solution;
  CostsOfSolution(problem, options, X, cols, &solution);
  summary.free_parameters = m * (cols - summary.rank);
  summary.unique = summary.rank == cols;

  // Unpack Theta^T = X.
  solution.controller.C.clear();
  solution.controller.D.clear();
  for (int b = 0; b < q; ++b) solution.controller.C.push_back(X.middleRows(b * m, m).transpose());
  for (int b = q; b <= 2 * q; ++b) solution.controller.D.push_back(X.middleRows(b * m, m).transpose());

  Residuals(problem, system, X, F, rqRp, rqK0RmZp, &solution);
  summary.consistent = summary.rank_augmented == summary.rank && summary.bezout_residual < 1e-8;
  summary.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!summary.consistent) {
    summary.ok = false;
    summary.termination = "inconsistent";
    // Either the ranks differ, or they agree but the least-squares solution still leaves a
    // residual (the rank decisions did not see the inconsistency): say which.
    const std::string ranks =
        summary.rank_augmented != summary.rank
            ? "rank [M F] = " + std::to_string(summary.rank_augmented) + " > rank M = " + std::to_string(summary.rank)
            : "rank [M F] = rank M = " + std::to_string(summary.rank) + " but the best solution leaves";
    summary.message = "eq. 23 has no solution: " + ranks + " residual " + std::to_string(summary.bezout_residual) +
                      " (needs < 1e-8); nu too small, Z_p and R_p not coprime, or H_p not diagonal";
    return solution;
  }
  summary.ok = true;
  summary.termination = "solved";
  return solution;
}

// ---- Verification ---------------------------------------------------------------------------

BezoutControllerStateSpace RealizeBezoutController(const BezoutController& controller) {
  const int m = controller.num_channels();
  const int q = controller.nu - 1, nf = m * q;
  HELIADAPT_CHECK(static_cast<int>(controller.D.size()) == q + 1 && static_cast<int>(controller.C.size()) == q,
                  "the controller needs C_1..C_q and D_0..D_q");
  const Eigen::VectorXd& a = controller.r_q;
  const Eigen::MatrixXd& Dq = controller.D[q];
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(nf, nf), E = Eigen::MatrixXd::Zero(nf, m);
  Eigen::MatrixXd Gu = Eigen::MatrixXd::Zero(m, nf), Gy = Eigen::MatrixXd::Zero(m, nf);
  for (int c = 0; c < m; ++c) {
    const int base = c * q;
    for (int k = 0; k < q; ++k) {
      if (k + 1 < q) F(base + k, base + k + 1) = 1.0;
      F(base + q - 1, base + k) = -a[k];
      Gu.col(base + k) = controller.C[k].col(c);
      Gy.col(base + k) = controller.D[k].col(c) - a[k] * Dq.col(c);
    }
    if (q > 0) E(base + q - 1, c) = 1.0;
  }
  BezoutControllerStateSpace k;
  k.A = Eigen::MatrixXd::Zero(2 * nf, 2 * nf);
  k.A.topLeftCorner(nf, nf) = F + E * Gu;
  k.A.topRightCorner(nf, nf) = E * Gy;
  k.A.bottomRightCorner(nf, nf) = F;
  k.B_z = Eigen::MatrixXd(2 * nf, m);
  k.B_z.topRows(nf) = E * Dq;
  k.B_z.bottomRows(nf) = E;
  k.B_r = Eigen::MatrixXd::Zero(2 * nf, m);
  k.B_r.topRows(nf) = E * controller.K_0;
  k.C = Eigen::MatrixXd(m, 2 * nf);
  k.C.leftCols(nf) = Gu;
  k.C.rightCols(nf) = Gy;
  k.D_z = Dq;
  k.D_r = controller.K_0;
  return k;
}

ClosedLoopModel BuildClosedLoop(const linearize::LinearModel& plant, const BezoutController& controller) {
  const int n = plant.num_states(), m = plant.num_inputs();
  HELIADAPT_CHECK(plant.num_outputs() == m, "the Bezout design needs a square plant");
  HELIADAPT_CHECK(plant.D.size() == 0 || plant.D.cwiseAbs().maxCoeff() == 0.0, "plant D must be zero");
  HELIADAPT_CHECK(controller.num_channels() == m, "controller size does not match the plant");
  const BezoutControllerStateSpace k = RealizeBezoutController(controller);
  const int nk = static_cast<int>(k.A.rows());
  // x' = A x + B v, v = C_k xi + D_z C x + D_r r;  xi' = A_k xi + B_z C x + B_r r.
  ClosedLoopModel loop;
  loop.A = Eigen::MatrixXd(n + nk, n + nk);
  loop.A.topLeftCorner(n, n) = plant.A + plant.B * (k.D_z * plant.C);
  loop.A.topRightCorner(n, nk) = plant.B * k.C;
  loop.A.bottomLeftCorner(nk, n) = k.B_z * plant.C;
  loop.A.bottomRightCorner(nk, nk) = k.A;
  loop.B = Eigen::MatrixXd(n + nk, m);
  loop.B.topRows(n) = plant.B * k.D_r;
  loop.B.bottomRows(nk) = k.B_r;
  loop.C = Eigen::MatrixXd::Zero(m, n + nk);
  loop.C.leftCols(n) = plant.C;
  return loop;
}

Eigen::VectorXcd MatchPoles(const Eigen::VectorXcd& requested, const Eigen::VectorXcd& achieved) {
  Eigen::VectorXcd matched(requested.size());
  std::vector<bool> used(achieved.size(), false);
  for (Eigen::Index i = 0; i < requested.size(); ++i) {
    Eigen::Index best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < achieved.size(); ++j) {
      if (used[j]) continue;
      const double distance = std::abs(achieved[j] - requested[i]);
      if (distance < best_distance) best_distance = distance, best = j;
    }
    if (best < 0) {
      matched[i] = std::complex<double>(std::numeric_limits<double>::quiet_NaN(), 0.0);
    } else {
      used[best] = true;
      matched[i] = achieved[best];
    }
  }
  return matched;
}

BezoutVerification VerifyBezout(const linearize::LinearModel& plant, const BezoutController& controller,
                                const std::vector<Eigen::VectorXd>& r_m, const Eigen::VectorXcd& zeros,
                                std::vector<double> frequencies, double cluster_tolerance) {
  const int m = plant.num_inputs();
  HELIADAPT_CHECK(static_cast<int>(r_m.size()) == m, "one r_m per output");
  BezoutVerification result;
  std::vector<std::complex<double>> poles;
  const Eigen::VectorXcd rq_roots = PolynomialRoots(controller.r_q);
  for (int copy = 0; copy < 2 * m; ++copy)
    for (Eigen::Index k = 0; k < rq_roots.size(); ++k) poles.push_back(rq_roots[k]), result.requested.sources.push_back("r_q");
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXcd roots = PolynomialRoots(r_m[i]);
    for (Eigen::Index k = 0; k < roots.size(); ++k)
      poles.push_back(roots[k]), result.requested.sources.push_back("r_m[" + std::to_string(i) + "]");
  }
  for (Eigen::Index k = 0; k < zeros.size(); ++k) poles.push_back(zeros[k]), result.requested.sources.push_back("cancelled_zero");
  result.requested.poles = Eigen::Map<Eigen::VectorXcd>(poles.data(), static_cast<Eigen::Index>(poles.size()));

  const ClosedLoopModel loop = BuildClosedLoop(plant, controller);
  const Eigen::VectorXcd eigenvalues = loop.A.eigenvalues();
  result.max_closed_loop_real = eigenvalues.size() ? eigenvalues.real().maxCoeff() : 0.0;
  result.poles_achieved = MatchPoles(result.requested.poles, eigenvalues);
  for (Eigen::Index i = 0; i < result.requested.poles.size(); ++i) {
    const double error = std::abs(result.poles_achieved[i] - result.requested.poles[i]) /
                         std::max(1.0, std::abs(result.requested.poles[i]));
    result.max_individual_pole_error = std::isnan(error) ? std::numeric_limits<double>::infinity()
                                                         : std::max(result.max_individual_pole_error, error);
  }
  // Cluster check: every root of r_q is a 2m-fold closed-loop pole and shared reference poles
  // repeat per channel, so single eigenvalues of such a cluster move by up to eps^(1/k) (a
  // Jordan block of size k) and a greedy match mixes close clusters. The mean of the k
  // eigenvalues nearest a cluster is well conditioned (it is trace/k of the invariant
  // subspace), so it is compared with the cluster's requested mean.
  const Eigen::Index count = result.requested.poles.size();
  std::vector<int> cluster(count);
  for (Eigen::Index i = 0; i < count; ++i) cluster[i] = static_cast<int>(i);
  std::function<int(int)> root = [&](int i) { return cluster[i] == i ? i : cluster[i] = root(cluster[i]); };
  for (Eigen::Index i = 0; i < count; ++i)
    for (Eigen::Index j = i + 1; j < count; ++j) {
      const auto& a = result.requested.poles[i];
      const auto& b = result.requested.poles[j];
      if (std::abs(a - b) <= cluster_tolerance * std::max(1.0, std::abs(a))) cluster[root(static_cast<int>(j))] = root(static_cast<int>(i));
    }
  std::vector<bool> used(eigenvalues.size(), false);
  result.num_pole_clusters = 0;
  for (Eigen::Index i = 0; i < count; ++i) {
    if (root(static_cast<int>(i)) != i) continue;
    std::vector<Eigen::Index> members;
    std::complex<double> requested_mean = 0.0;
    for (Eigen::Index j = 0; j < count; ++j)
      if (root(static_cast<int>(j)) == i) members.push_back(j), requested_mean += result.requested.poles[j];
    requested_mean /= static_cast<double>(members.size());
    std::complex<double> achieved_mean = 0.0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      Eigen::Index best = -1;
      double best_distance = std::numeric_limits<double>::infinity();
      for (Eigen::Index e = 0; e < eigenvalues.size(); ++e)
        if (!used[e] && std::abs(eigenvalues[e] - requested_mean) < best_distance)
          best_distance = std::abs(eigenvalues[e] - requested_mean), best = e;
      if (best < 0) {
        achieved_mean = std::numeric_limits<double>::quiet_NaN();
        break;
      }
      used[best] = true;
      achieved_mean += eigenvalues[best] / static_cast<double>(members.size());
    }
    ++result.num_pole_clusters;
    const double error = std::abs(achieved_mean - requested_mean) / std::max(1.0, std::abs(requested_mean));
    result.max_pole_error = std::isnan(error) ? std::numeric_limits<double>::infinity() : std::max(result.max_pole_error, error);
  }
  if (result.requested.poles.size() != eigenvalues.size()) {
    result.max_pole_error = std::numeric_limits<double>::infinity();
    result.max_individual_pole_error = std::numeric_limits<double>::infinity();
  }

  if (frequencies.empty())
    for (int k = 0; k <= 60; ++k) frequencies.push_back(std::pow(10.0, -2.0 + 4.0 * k / 60.0));
  result.frequencies_rad_s = frequencies;
  const Eigen::Index total = loop.A.rows();
  for (double w : frequencies) {
    const std::complex<double> s(0.0, w);
    const Eigen::MatrixXcd pencil = s * Eigen::MatrixXcd::Identity(total, total) - loop.A.cast<std::complex<double>>();
    const Eigen::MatrixXcd T = loop.C.cast<std::complex<double>>() * pencil.partialPivLu().solve(loop.B.cast<std::complex<double>>());
    Eigen::MatrixXcd Wm = Eigen::MatrixXcd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
      std::complex<double> value = 0.0;
      for (Eigen::Index k = r_m[i].size() - 1; k >= 0; --k) value = value * s + r_m[i][k];
      Wm(i, i) = 1.0 / value;
    }
    const double wm_norm = Eigen::JacobiSVD<Eigen::MatrixXcd>(Wm).singularValues()(0);
    const double err_norm = Eigen::JacobiSVD<Eigen::MatrixXcd>(T - Wm).singularValues()(0);
    result.model_match_error = std::max(result.model_match_error, err_norm / std::max(wm_norm, 1e-300));
  }
  return result;
}

}  // namespace heliadapt::design
