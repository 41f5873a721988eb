#include "mfd/mfd.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "core/error.h"
#include "mfd/internal.h"

// SLICOT (Debian libslicot-dev) ships no C header: the Fortran entry points are declared
// here, all arguments by pointer, arrays column-major; gfortran appends one hidden length
// argument per CHARACTER argument.
extern "C" {
// Balances the system matrix [A B; C 0] by a diagonal state scaling D: A <- D^-1 A D,
// B <- D^-1 B, C <- C D (SCALE = diag(D)).
void tb01id_(const char* job, const int* n, const int* m, const int* p, double* maxred, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* scale,
             int* info, long job_len);
}

namespace heliadapt::mfd {
namespace internal {

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Eigen::MatrixXd ZeroIfEmpty(const Eigen::MatrixXd& D, Eigen::Index rows, Eigen::Index cols) {
  if (D.size() == 0) return Eigen::MatrixXd::Zero(rows, cols);
  HELIADAPT_CHECK(D.rows() == rows && D.cols() == cols, "D has the wrong size");
  return D;
}

// Why TB01ID and not LAPACK dgebal: dgebal balances A alone, but the rank scans below work on
// the Krylov vectors A^k B and the numerator on C A^k B, so the scaling must also keep the rows
// of B and the columns of C commensurate; TB01ID balances the whole system matrix
// [A B; C 0] with one diagonal state scaling (no permutations, so the MFD is untouched: it is
// invariant under state similarity).
Balanced Balance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                 bool enabled) {
  Balanced result{A, B, C, Eigen::VectorXd::Ones(A.rows())};
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int p = static_cast<int>(C.rows());
  if (!enabled || n == 0) return result;
  double maxred = 0.0;  // default maximum reduction (10)
  int info = 0;
  const int lda = std::max(1, n);
  const int ldc = std::max(1, p);
  tb01id_("A", &n, &m, &p, &maxred, result.A.data(), &lda, result.B.data(), &lda,
          result.C.data(), &ldc, result.scale.data(), &info, 1);
  HELIADAPT_CHECK(info == 0, "TB01ID rejected its arguments");
  return result;
}

// The smallest singular value of `columns` relative to its largest (columns of unit norm).
double RelativeSmallestSingularValue(const Eigen::MatrixXd& columns) {
  if (columns.cols() == 0) return 1.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(columns);
  const auto& sv = svd.singularValues();
  if (sv[0] == 0.0) return 0.0;
  if (columns.cols() > columns.rows()) return 0.0;
  return sv[sv.size() - 1] / sv[0];
}

void AddFailure(MfdSummary* summary, MfdTermination failure, const std::string& message) {
  if (summary == nullptr) return;
  if (std::find(summary->failures.begin(), summary->failures.end(), failure) !=
      summary->failures.end()) {
    return;
  }
  if (summary->failures.empty()) summary->termination = failure;
  summary->failures.push_back(failure);
  if (!summary->message.empty()) summary->message += "; ";
  summary->message += std::string(TerminationName(failure)) + ": " + message;
}

}  // namespace internal

namespace {

using internal::Clock;
using internal::SecondsSince;
using internal::ZeroIfEmpty;
using internal::Balanced;
using internal::Balance;
using internal::RelativeSmallestSingularValue;
using internal::AddFailure;

// The rank-raising scan of method.md step 3.1: candidates g_1..g_q, A g_1..A g_q, ...; a
// candidate is kept when [kept | candidate] (columns normalised) stays of full rank by the
// relative SVD test; a chain stops at its first dependent vector (the later ones depend too).
// Returns the indices and fills `chains[j]` with the kept vectors of generator j.
RankScan ScanKrylov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& generators, double tolerance,
                    std::vector<std::vector<Eigen::VectorXd>>* chains) {
  const int n = static_cast<int>(A.rows());
  const int q = static_cast<int>(generators.cols());
  RankScan scan;
  scan.indices.assign(q, 0);
  chains->assign(q, {});
  std::vector<bool> alive(q, true);
  std::vector<Eigen::VectorXd> current(q);
  for (int j = 0; j < q; ++j) current[j] = generators.col(j);
  Eigen::MatrixXd kept(n, 0);
  for (int k = 0; k < n && scan.rank < n; ++k) {
    for (int j = 0; j < q && scan.rank < n; ++j) {
      if (!alive[j]) continue;
      const double norm = current[j].norm();
      double sigma = 0.0;
      if (norm > 0.0 && std::isfinite(norm)) {
        Eigen::MatrixXd trial(n, kept.cols() + 1);
        trial << kept, current[j] / norm;
        sigma = RelativeSmallestSingularValue(trial);
        if (sigma > tolerance) {
          kept = std::move(trial);
          (*chains)[j].push_back(current[j]);
          ++scan.indices[j];
          ++scan.rank;
          scan.min_kept_singular_value = std::min(scan.min_kept_singular_value, sigma);
          current[j] = A * current[j];
          continue;
        }
      }
      scan.max_rejected_singular_value = std::max(scan.max_rejected_singular_value, sigma);
      alive[j] = false;
    }
  }
  return scan;
}

bool NearTolerance(const RankScan& scan, const MfdOptions& options) {
  return scan.min_kept_singular_value < options.rank_tolerance * options.rank_margin_factor ||
         scan.max_rejected_singular_value > options.rank_tolerance / options.rank_margin_factor;
}

// ||M||_2 as the square root of the largest eigenvalue of the smaller Gram matrix: relative
// accuracy eps in sigma_max (all the checks need), at a fraction of a complex SVD's cost.
double SpectralNorm(const Eigen::MatrixXcd& matrix) {
  if (matrix.size() == 0) return 0.0;
  const Eigen::MatrixXcd gram = matrix.cols() <= matrix.rows()
                                     ? Eigen::MatrixXcd(matrix.adjoint() * matrix)
                                     : Eigen::MatrixXcd(matrix * matrix.adjoint());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eigen(gram, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eigen.eigenvalues().maxCoeff()));
}

// Steps 2-4 of the structure-theorem construction (method.md step 3): T, A_c = T^-1 A T,
// B_c = T^-1 B (the controllable part when r < n: T is n x r and the least-squares solve
// projects onto its span, which is A-invariant), the selectors, eq. 26 and the
// Markov-parameter numerator.
void BuildByStructureTheorem(const Balanced& bal, const Eigen::MatrixXd& D,
                             const std::vector<std::vector<Eigen::VectorXd>>& chains,
                             RightCoprimeMfd* mfd) {
  const int n = static_cast<int>(bal.A.rows());
  const int m = static_cast<int>(bal.B.cols());
  const int p = static_cast<int>(bal.C.rows());
  const int r = mfd->controllable_rank;
  int K = 0;
  for (int mu : mfd->controllability_indices) K = std::max(K, mu);
  StructureTheoremData& st = mfd->structure;
  st.T.resize(n, r);
  std::vector<int> sigma(m);  // sigma_j (0-based column of the last vector of chain j)
  std::vector<int> chain_start(m);
  {
    int col = 0;
    for (int j = 0; j < m; ++j) {
      chain_start[j] = col;
      for (const auto& v : chains[j]) st.T.col(col++) = v;
      sigma[j] = col - 1;
    }
  }
  // Equilibrate the columns of T before the solve (their norms can differ by decades), then
  // undo it: T^-1 X = N^-1 (T N^-1)^-1 X with N = diag(column norms).
  const Eigen::VectorXd column_norms = st.T.colwise().norm().transpose();
  const Eigen::MatrixXd T_unit = st.T * column_norms.cwiseInverse().asDiagonal();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(T_unit);
  auto solve_T = [&](const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
    return column_norms.cwiseInverse().asDiagonal() * qr.solve(X);
  };
  st.Ac = solve_T(bal.A * st.T);
  st.Bc = solve_T(bal.B);

  // 3. Selectors and eq. 26.
  st.S_a = Eigen::MatrixXd::Zero(r, m);
  st.S_li = Eigen::MatrixXd::Zero(m * (K + 1), r);
  st.S_ld = Eigen::MatrixXd::Zero(m * (K + 1), m);
  for (int j = 0; j < m; ++j) {
    st.S_a(sigma[j], j) = 1.0;
    for (int k = 0; k < mfd->controllability_indices[j]; ++k) st.S_li(k * m + j, chain_start[j] + k) = 1.0;
    st.S_ld(mfd->controllability_indices[j] * m + j, j) = 1.0;
  }
  st.R_prc = st.S_ld - st.S_li * st.Ac * st.S_a;
  std::vector<Eigen::MatrixXd> R(K + 1);
  for (int k = 0; k <= K; ++k) R[k] = st.R_prc.middleRows(k * m, m);
  mfd->Rp = PolynomialMatrix(R);

  // 4. Z_j = sum_{i=1}^{K-j} C A^(i-1) B R_(j+i) + D R_j, j = 0..K.
  const std::vector<Eigen::MatrixXd> markov = MarkovParameters(bal.A, bal.B, bal.C, D, K + 1);
  std::vector<Eigen::MatrixXd> Z(K + 1, Eigen::MatrixXd::Zero(p, m));
  for (int j = 0; j <= K; ++j) {
    Z[j] = D * R[j];
    for (int i = 1; i <= K - j; ++i) Z[j].noalias() += markov[i] * R[j + i];
  }
  mfd->Zp = PolynomialMatrix(Z);
}

// The orthogonal construction (MfdConstruction::kOrthogonal). The kept Krylov directions of
// the scan, in scan order (b_1..b_m, then A b_j for the chains still alive, ...), are
// orthonormalised one by one: q_l is the part of b_j (level 0) or of A q_prev(l) (level >= 1,
// prev(l) the direction one level below on the same chain) orthogonal to q_0..q_(l-1),
// classical Gram-Schmidt applied twice (orthogonal to working precision). Then
// B = Q_m B1 with B1 upper triangular, and H = Q^T A Q has H(l, i) = 0 for i < prev(l): row
// l's first nonzero is the pivot H(l, prev(l)) = ||part of A q_prev(l) orthogonal to the
// earlier q|| > 0. (When r < n, span Q is A-invariant and everything lives on it.)
// The right kernel of [sI - H, -Q^T B]: with x = Q xi, (sI - A) x = B R_p(s) becomes
//   row l >= m:  H(l, prev) xi_prev = s xi_l - sum_{i > prev} H(l, i) xi_i
//   rows 0..m-1: B1 R_p(s) = (s xi - H xi)_(0..m-1).
// Column j seeds xi = e_(last(j)) (the top of chain j); rows l = r-1 down to m each give one
// xi_prev(l) from entries with larger index, which are known (prev is increasing in l), then
// R_p by one triangular solve. Column j of xi has degree <= mu_j - 1 and of R_p exactly mu_j;
// Gamma_c is upper triangular with diagonal 1 / (B1(j, j) prod H(l, prev(l)) along chain j),
// so scaling column j by that product makes it unit upper triangular (det R_p monic).
// Z_p = C Q xi + D R_p. Every step is an orthogonal transformation or a division by a
// pivot that is a distance between subspaces, never a power of A: this replaces the
// structure theorem's T^-1 A T, whose condition grows geometrically along a chain.
// Hand-written rather than SLICOT TB01MD/AB01ND: their staircase pivots with rank-revealing
// QR, which reorders the inputs' chains, while R_p's column degrees must stay mu_j in the
// input order of the scan; the recursion needs the scan order exactly.
void BuildByOrthogonalRecursion(const Balanced& bal, const Eigen::MatrixXd& D, RightCoprimeMfd* mfd) {
  const int n = static_cast<int>(bal.A.rows());
  const int m = static_cast<int>(bal.B.cols());
  const int r = mfd->controllable_rank;
  const std::vector<int>& mu = mfd->controllability_indices;
  int K = 0;
  for (int mu_j : mu) K = std::max(K, mu_j);
  // Scan order: chain[l], level[l]; prev[l] (-1 at level 0); last[j] = top of chain j.
  std::vector<int> chain, level, prev, last(m, -1);
  {
    std::vector<int> at(m, -1);  // index of the latest direction of chain j
    for (int k = 0; k < K; ++k) {
      for (int j = 0; j < m; ++j) {
        if (mu[j] <= k) continue;
        chain.push_back(j);
        level.push_back(k);
        prev.push_back(at[j]);
        at[j] = static_cast<int>(chain.size()) - 1;
      }
    }
    last = at;
  }
  HELIADAPT_CHECK(static_cast<int>(chain.size()) == r, "scan order does not match the controllable rank");
  OrthogonalBasisData& ob = mfd->orthogonal;
  ob.Q = Eigen::MatrixXd::Zero(n, r);
  ob.min_relative_pivot = 1.0;
  for (int l = 0; l < r; ++l) {
    Eigen::VectorXd w = level[l] == 0 ? Eigen::VectorXd(bal.B.col(chain[l]))
                                      : Eigen::VectorXd(bal.A * ob.Q.col(prev[l]));
    const double w_norm = w.norm();
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::VectorXd c = ob.Q.leftCols(l).transpose() * w;
      w.noalias() -= ob.Q.leftCols(l) * c;
    }
    const double pivot = w.norm();
    HELIADAPT_CHECK(pivot > 0.0 && std::isfinite(pivot), "a kept Krylov direction has no new component");
    ob.min_relative_pivot = std::min(ob.min_relative_pivot, pivot / w_norm);
    ob.Q.col(l) = w / pivot;
  }
  ob.H = ob.Q.transpose() * (bal.A * ob.Q);
  ob.B1 = Eigen::MatrixXd((ob.Q.leftCols(m).transpose() * bal.B).triangularView<Eigen::Upper>());

  // The recursion in extended precision (long double: a 64-bit significand on x86-64, binary128
  // on AArch64; equal to double where the compiler maps it so). Q and H are backward stable in
  // double (their rounding acts like a perturbation of A of size eps ||A||, harmless here),
  // but the back substitution divides by pivots down to ~3e-3 relative on the hover model and
  // its coefficient sums cancel: in double, det R_p deviated from det(sI - A) by 1.6e-10
  // there, with this recursion in long double by 8e-13 (the rounding of the final
  // coefficients to double alone costs up to 1e-11 near its lightly damped poles). The cost is
  // O(r^2 m K) scalar operations.
  using Extended = long double;
  using MatrixE = Eigen::Matrix<Extended, Eigen::Dynamic, Eigen::Dynamic>;
  const MatrixE H = ob.H.cast<Extended>();
  const MatrixE B1 = ob.B1.cast<Extended>();
  // xi as coefficient matrices Xi[t] (r x m, power t = 0..K-1).
  std::vector<MatrixE> Xi(std::max(K, 1), MatrixE::Zero(r, m));
  for (int j = 0; j < m; ++j) Xi[0](last[j], j) = 1.0L;
  for (int l = r - 1; l >= m; --l) {
    const int q = prev[l];
    const int tail = r - q - 1;
    const Extended pivot = H(l, q);
    for (int t = 0; t < K; ++t) {
      Eigen::Matrix<Extended, 1, Eigen::Dynamic> value =
          -H.row(l).segment(q + 1, tail) * Xi[t].middleRows(q + 1, tail);
      if (t >= 1) value += Xi[t - 1].row(l);
      Xi[t].row(q) = value / pivot;
    }
  }
  // Column scaling to a unit diagonal of Gamma_c.
  Eigen::Matrix<Extended, Eigen::Dynamic, 1> column_scale(m);
  for (int j = 0; j < m; ++j) {
    Extended product = B1(j, j);
    for (int l = last[j]; level[l] > 0; l = prev[l]) product *= H(l, prev[l]);
    column_scale[j] = product;
  }
  std::vector<MatrixE> R_raw(K + 1);
  for (int t = 0; t <= K; ++t) {
    MatrixE Y = MatrixE::Zero(m, m);
    if (t >= 1) Y += Xi[t - 1].topRows(m);
    if (t < K) Y.noalias() -= H.topRows(m) * Xi[t];
    R_raw[t] = B1.triangularView<Eigen::Upper>().solve(Y);
  }
  const MatrixE F = column_scale.asDiagonal();
  const MatrixE CQ = (bal.C * ob.Q).cast<Extended>();
  const MatrixE DE = D.cast<Extended>();
  std::vector<Eigen::MatrixXd> R(K + 1), Z(K + 1);
  for (int t = 0; t <= K; ++t) {
    const MatrixE Rt = R_raw[t] * F;
    MatrixE Zt = DE * Rt;
    if (t < K) Zt.noalias() += CQ * (Xi[t] * F);
    R[t] = Rt.cast<double>();
    Z[t] = Zt.cast<double>();
  }
  mfd->Rp = PolynomialMatrix(R);
  mfd->Zp = PolynomialMatrix(Z);
}

std::string FormatIndices(const std::vector<int>& indices) {
  std::ostringstream out;
  out << "[";
  for (std::size_t i = 0; i < indices.size(); ++i) out << (i ? ", " : "") << indices[i];
  out << "]";
  return out.str();
}

}  // namespace

const char* TerminationName(MfdTermination termination) {
  switch (termination) {
    case MfdTermination::kOk: return "ok";
    case MfdTermination::kInvalidOptions: return "invalid_options";
    case MfdTermination::kNotControllable: return "not_controllable";
    case MfdTermination::kInputRankDeficient: return "input_rank_deficient";
    case MfdTermination::kRankDecisionNearTolerance: return "rank_decision_near_tolerance";
    case MfdTermination::kNotCoprime: return "not_coprime";
    case MfdTermination::kNotSquare: return "not_square";
    case MfdTermination::kInteractorMissing: return "interactor_missing";
    case MfdTermination::kSingularKpBar: return "singular_Kp_bar";
    case MfdTermination::kNonMinimumPhase: return "non_minimum_phase";
  }
  return "unknown";
}

std::string MfdOptions::Validate() const {
  if (construction != MfdConstruction::kOrthogonal && construction != MfdConstruction::kStructureTheorem) {
    return "construction: must be kOrthogonal or kStructureTheorem";
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) return "rank_tolerance: must be in (0, 1)";
  if (!(rank_margin_factor >= 1.0)) return "rank_margin_factor: must be >= 1";
  if (!(markov_zero_tolerance > 0.0 && markov_zero_tolerance < 1.0)) {
    return "markov_zero_tolerance: must be in (0, 1)";
  }
  if (grid_points < 2) return "grid_points: must be at least 2";
  if (!(grid_low_factor > 0.0 && grid_low_factor < grid_high_factor)) {
    return "grid_low_factor: must be positive and below grid_high_factor";
  }
  if (!(precompensator_pole_rad_s > 0.0)) {
    return "precompensator_pole_rad_s: must be positive (a stable filter pole)";
  }
  if (!(singular_gain_rcond > 0.0 && singular_gain_rcond < 1.0)) {
    return "singular_gain_rcond: must be in (0, 1)";
  }
  if (!std::isfinite(minimum_phase_margin_rad_s) || minimum_phase_margin_rad_s < 0.0) {
    return "minimum_phase_margin_rad_s: must be >= 0";
  }
  if (!(coprimeness_tolerance > 0.0 && coprimeness_tolerance < 1.0)) {
    return "coprimeness_tolerance: must be in (0, 1)";
  }
  return "";
}

std::string MfdSummary::BriefReport() const {
  std::ostringstream out;
  out << "mfd: " << TerminationName(termination);
  if (!message.empty()) out << " (" << message << ")";
  out << "; reconstruction residual " << checks.reconstruction_residual << ", det R_p vs det(sI-A) "
      << checks.det_Rp_vs_charpoly_rel_err << ", coprimeness margin " << checks.coprimeness_margin
      << (checks.coprime ? " (coprime)" : " (NOT coprime)") << "; " << time_mfd_s * 1e3
      << " ms MFD, " << time_compensators_s * 1e3 << " ms compensators";
  return out.str();
}

std::vector<Eigen::MatrixXd> MarkovParameters(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                              int count) {
  std::vector<Eigen::MatrixXd> markov;
  if (count <= 0) return markov;
  markov.push_back(ZeroIfEmpty(D, C.rows(), B.cols()));
  Eigen::MatrixXd power_times_b = B;  // A^(k-1) B
  for (int k = 1; k < count; ++k) {
    markov.push_back(C * power_times_b);
    power_times_b = A * power_times_b;
  }
  return markov;
}

RightCoprimeMfd ComputeRightCoprimeMfd(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& C, const Eigen::MatrixXd& D_in,
                                       const MfdOptions& options, MfdSummary* summary) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int p = static_cast<int>(C.rows());
  HELIADAPT_CHECK(A.cols() == n && B.rows() == n && C.cols() == n, "inconsistent (A, B, C) sizes");
  const Eigen::MatrixXd D = ZeroIfEmpty(D_in, p, m);
  const auto start = Clock::now();

  const Balanced bal = Balance(A, B, C, options.balance);
  RightCoprimeMfd mfd;
  mfd.construction = options.construction;
  mfd.structure.state_scaling = bal.scale;

  // 1. Controllability indices and the chains b_j, A b_j, ..., A^(mu_j-1) b_j.
  std::vector<std::vector<Eigen::VectorXd>> chains;
  mfd.controllability_scan = ScanKrylov(bal.A, bal.B, options.rank_tolerance, &chains);
  mfd.controllability_indices = mfd.controllability_scan.indices;
  mfd.controllable_rank = mfd.controllability_scan.rank;
  {
    std::vector<std::vector<Eigen::VectorXd>> rows;
    mfd.observability_scan =
        ScanKrylov(bal.A.transpose(), bal.C.transpose(), options.rank_tolerance, &rows);
    mfd.observability_indices = mfd.observability_scan.indices;
    mfd.observable_rank = mfd.observability_scan.rank;
    mfd.observability_index = 0;
    for (int nu : mfd.observability_indices) mfd.observability_index = std::max(mfd.observability_index, nu);
  }
  if (mfd.controllable_rank < n) {
    AddFailure(summary, MfdTermination::kNotControllable,
               "controllable rank " + std::to_string(mfd.controllable_rank) + " < n = " +
                   std::to_string(n) + " (controllability indices " +
                   FormatIndices(mfd.controllability_indices) + ")");
  }
  if (mfd.observable_rank < n) {
    AddFailure(summary, MfdTermination::kNotCoprime,
               "observable rank " + std::to_string(mfd.observable_rank) + " < n = " +
                   std::to_string(n) + ": R_p and Z_p share the unobservable modes");
  }
  if (NearTolerance(mfd.controllability_scan, options) || NearTolerance(mfd.observability_scan, options)) {
    std::ostringstream message;
    message << "a rank decision lies within a factor " << options.rank_margin_factor << " of rank_tolerance "
            << options.rank_tolerance << " (controllability: smallest kept "
            << mfd.controllability_scan.min_kept_singular_value << ", largest rejected "
            << mfd.controllability_scan.max_rejected_singular_value << "; observability: "
            << mfd.observability_scan.min_kept_singular_value << ", "
            << mfd.observability_scan.max_rejected_singular_value << ")";
    AddFailure(summary, MfdTermination::kRankDecisionNearTolerance, message.str());
  }
  const bool input_rank_deficient =
      std::any_of(mfd.controllability_indices.begin(), mfd.controllability_indices.end(),
                  [](int mu) { return mu == 0; });
  if (input_rank_deficient) {
    AddFailure(summary, MfdTermination::kInputRankDeficient,
               "B has dependent columns (controllability indices " +
                   FormatIndices(mfd.controllability_indices) + ")");
    mfd.Rp = PolynomialMatrix(m, m);
    mfd.Zp = PolynomialMatrix(p, m);
    if (summary) summary->time_mfd_s = SecondsSince(start);
    return mfd;
  }

  if (options.construction == MfdConstruction::kStructureTheorem) {
    BuildByStructureTheorem(bal, D, chains, &mfd);
  } else {
    BuildByOrthogonalRecursion(bal, D, &mfd);
  }
  if (summary) summary->time_mfd_s = SecondsSince(start);
  return mfd;
}

std::vector<std::complex<double>> FrequencyGrid(const Eigen::MatrixXd& A, const MfdOptions& options) {
  double radius = 1.0;
  if (A.size() > 0) radius = std::max(1.0, A.eigenvalues().cwiseAbs().maxCoeff());
  const double low = std::log10(options.grid_low_factor * radius);
  const double high = std::log10(options.grid_high_factor * radius);
  std::vector<std::complex<double>> grid(options.grid_points);
  for (int k = 0; k < options.grid_points; ++k) {
    const double omega = std::pow(10.0, low + (high - low) * k / (options.grid_points - 1));
    grid[k] = std::complex<double>(0.0, omega);
  }
  return grid;
}

MfdChecks CheckMfd(const RightCoprimeMfd& mfd, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                   const Eigen::MatrixXd& C, const Eigen::MatrixXd& D_in, const MfdOptions& options) {
  MfdChecks checks;
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd D = ZeroIfEmpty(D_in, C.rows(), B.cols());
  // W(s) and det(sI - A) are similarity invariant: evaluate them on the balanced triple, where
  // the LU of sI - A does not suffer from states scaled over many decades.
  const Balanced bal = Balance(A, B, C, options.balance);
  if (mfd.Rp.rows() == 0 || mfd.Rp.degree() < 0) {
    checks.reconstruction_residual = std::numeric_limits<double>::infinity();
    checks.det_Rp_vs_charpoly_rel_err = std::numeric_limits<double>::infinity();
    return checks;
  }
  const Eigen::MatrixXcd A_c = bal.A.cast<std::complex<double>>();
  const Eigen::MatrixXcd B_c = bal.B.cast<std::complex<double>>();
  const Eigen::MatrixXcd C_c = bal.C.cast<std::complex<double>>();
  const Eigen::MatrixXcd D_c = D.cast<std::complex<double>>();
  for (const auto& s : FrequencyGrid(A, options)) {
    // One LU of sI - A gives both W(s) and the reference det(sI - A) (backward stable: its
    // error on the hover model is 3e-15 against the same LU in long double).
    const Eigen::PartialPivLU<Eigen::MatrixXcd> pencil(s * Eigen::MatrixXcd::Identity(n, n) - A_c);
    const Eigen::MatrixXcd W = C_c * pencil.solve(B_c) + D_c;
    const Eigen::MatrixXcd Rs = mfd.Rp.Evaluate(s);
    const Eigen::MatrixXcd Zs = mfd.Zp.Evaluate(s);
    const double scale = SpectralNorm(W) * SpectralNorm(Rs);
    if (scale > 0.0) {
      checks.reconstruction_residual = std::max(checks.reconstruction_residual, SpectralNorm(Zs - W * Rs) / scale);
    }
    const std::complex<double> det_r = Rs.partialPivLu().determinant();
    const std::complex<double> det_a = pencil.determinant();
    checks.det_Rp_vs_charpoly_rel_err =
        std::max(checks.det_Rp_vs_charpoly_rel_err, std::abs(det_r - det_a) / std::abs(det_a));
  }
  // Coprimeness: [R_p; Z_p] must keep full column rank at every root of det R_p, which are the
  // eigenvalues of A when (A, B) is controllable (more accurate than polynomial roots).
  Eigen::VectorXcd roots =
      mfd.controllable_rank == n ? Eigen::VectorXcd(bal.A.eigenvalues()) : mfd.Rp.Determinant().Roots();
  checks.coprimeness_margin = 1.0;
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    const Eigen::MatrixXcd Rs = mfd.Rp.Evaluate(roots[i]);
    const Eigen::MatrixXcd Zs = mfd.Zp.Evaluate(roots[i]);
    const double r_norm = SpectralNorm(Rs);
    const double z_norm = SpectralNorm(Zs);
    Eigen::MatrixXcd stacked(Rs.rows() + Zs.rows(), Rs.cols());
    stacked << (r_norm > 0 ? Rs / r_norm : Rs), (z_norm > 0 ? Zs / z_norm : Zs);
    // Rank is invariant under row and column scaling: equilibrate so that outputs and inputs
    // in different units (rad/s next to m/s) do not pass for a rank loss.
    for (Eigen::Index r = 0; r < stacked.rows(); ++r) {
      const double norm = stacked.row(r).norm();
      if (norm > 0.0) stacked.row(r) /= norm;
    }
    for (Eigen::Index c = 0; c < stacked.cols(); ++c) {
      const double norm = stacked.col(c).norm();
      if (norm > 0.0) stacked.col(c) /= norm;
    }
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(stacked);
    const auto& sv = svd.singularValues();
    const double ratio = sv[0] > 0 ? sv[sv.size() - 1] / sv[0] : 0.0;
    checks.coprimeness_margin = std::min(checks.coprimeness_margin, ratio);
  }
  checks.coprime = checks.coprimeness_margin > options.coprimeness_tolerance;
  return checks;
}

nlohmann::json PolynomialMatrixToJson(const PolynomialMatrix& matrix) {
  nlohmann::json list = nlohmann::json::array();
  for (int k = 0; k < matrix.num_coefficients(); ++k) {
    const Eigen::MatrixXd c = matrix.coefficient(k);
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < c.cols(); ++j) row.push_back(c(i, j));
      rows.push_back(std::move(row));
    }
    list.push_back(std::move(rows));
  }
  return list;
}

}  // namespace heliadapt::mfd
