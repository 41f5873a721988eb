#pragma once
// Right coprime matrix fraction description of a linear model and the compensators of the
// paper's section III.B.2-5 (eqs. 19, 24, 26-33):
//   W_p(s) = C (sI - A)^-1 B + D = Z_p(s) R_p(s)^-1                       (eqs. 19, 24)
// with the controllability indices mu_j of method.md step 3 (Krylov rank scan) and R_p, Z_p
// by either
//  - (default) an orthonormal basis of the same Krylov spaces, Q^T A Q block Hessenberg, and
//    the right kernel [X; R_p] of [sI - A, -B] by back substitution on its subdiagonal
//    pivots (Z_p = C X + D R_p), or
//  - the structure-theorem construction of method.md step 3 (Bingulac & VanLandingham):
//    T = [b_1 .. A^(mu_1-1) b_1 | b_2 ...], A_c = T^-1 A T, selectors S_a, S_li, S_ld,
//    R_prc = S_ld - S_li A_c S_a (eq. 26), and the numerator from Markov parameters
//    Z_j = sum_{i=1}^{K-j} C A^(i-1) B R_(j+i) (+ D R_j), which replaces eqs. 27-28.
// Both give the same W and det R_p; the first avoids T's geometric ill-conditioning.
//
// Then, for the square plant z = T y (T the postcompensator of eq. 32, identity when the
// model is already square): relative degrees, the Wolovich-Falb interactor xi(s) with
// high-frequency gain K_p = lim xi(s) W(s), the Hermite normal form H_p = xi^-1 (eq. 36),
// the diagonal precompensator W_c = diag(1/pi(s)^k_i) (eq. 29) and K_p-bar of
// W_p W_c (eq. 31), and the transmission zeros.

#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "linearize/linear_model.h"
#include "mfd/polynomial_matrix.h"

namespace heliadapt::mfd {

/// How R_p and Z_p are built once the controllability indices are known (both give R_p column
/// reduced with column degrees mu_j and a unit upper-triangular Gamma_c, so det R_p is monic).
enum class MfdConstruction {
  /// Orthonormal basis of the same nested Krylov spaces (block Arnoldi in the scan order,
  /// Gram-Schmidt twice), Q^T A Q block Hessenberg; the right kernel [X; R_p] of
  /// [sI - A, -B] by back substitution on the subdiagonal pivots (see mfd.cc). Default:
  /// backward stable, no Krylov-matrix conditioning.
  kOrthogonal,
  /// The structure-theorem construction of method.md step 3 (T of Krylov chains, eq. 26,
  /// Markov-parameter numerator); fills RightCoprimeMfd::structure. Its accuracy falls with
  /// the condition of T (single input: a companion basis, 1e-10 at n = 20).
  kStructureTheorem,
};

struct MfdOptions {
  MfdConstruction construction = MfdConstruction::kOrthogonal;
  /// Balance the state coordinates of (A, B, C) before the rank scans (SLICOT TB01ID; see
  /// mfd.cc for why a system balancing and not LAPACK dgebal).
  bool balance = true;
  /// Relative tolerance of every rank decision: a Krylov vector A^k b_i (normalised) is kept
  /// when it raises the rank, i.e. its distance to the span of the kept ones is above
  /// rank_tolerance. Same rule for the observability scan and for the interactor rows.
  double rank_tolerance = 1e-9;
  /// A rank decision whose singular value lies within this factor of rank_tolerance (either
  /// side) is reported as "rank_decision_near_tolerance".
  double rank_margin_factor = 100.0;
  /// Relative tolerance for a Markov-parameter column/row to count as zero (relative degrees).
  double markov_zero_tolerance = 1e-9;
  /// Frequency grid for the checks: s = j omega, omega log-spaced over
  /// [grid_low_factor, grid_high_factor] x max(1, spectral radius of A), in rad/s.
  int grid_points = 41;
  double grid_low_factor = 1e-3;
  double grid_high_factor = 1e3;
  /// Root of the precompensator filter pi(s) = s + precompensator_pole_rad_s (eq. 29), 1/s.
  double precompensator_pole_rad_s = 1.0;
  /// K_p-bar counts as singular when its reciprocal condition number is below this.
  double singular_gain_rcond = 1e-10;
  /// A transmission zero with real part above -minimum_phase_margin_rad_s makes the square
  /// plant "not strictly minimum phase", 1/s.
  double minimum_phase_margin_rad_s = 0.0;
  /// The MFD counts as coprime when the coprimeness margin (see MfdChecks) is above this.
  double coprimeness_tolerance = 1e-8;

  /// Empty string when valid, otherwise "field: problem".
  std::string Validate() const;
};

/// One rank scan (controllability or observability): the kept vectors and how close the
/// closest decision came to the tolerance.
struct RankScan {
  std::vector<int> indices;  ///< mu_j (or nu_i), one per input (output)
  int rank = 0;              ///< sum of the indices
  /// Smallest relative singular value of a kept vector and largest of a rejected one.
  double min_kept_singular_value = 1.0;
  double max_rejected_singular_value = 0.0;
};

/// The orthogonal construction's pieces (balanced coordinates, r = controllable rank).
struct OrthogonalBasisData {
  Eigen::MatrixXd Q;   ///< n x r orthonormal, column l spans the l-th kept Krylov direction
  Eigen::MatrixXd H;   ///< r x r, Q^T A Q (block upper Hessenberg: A q_l in span q_0..q_next(l))
  Eigen::MatrixXd B1;  ///< m x m, upper triangular with B = Q.leftCols(m) B1
  /// Smallest pivot |H(l, prev(l))| / ||A q_prev(l)|| (or |B1(j, j)| / ||b_j||) of the
  /// recursion: the relative distance of a new Krylov direction to the ones before it.
  double min_relative_pivot = 1.0;
};

/// The structure-theorem pieces of method.md step 3 (in the balanced coordinates).
struct StructureTheoremData {
  Eigen::MatrixXd T;     ///< n x n, chains [b_j, A b_j, ..., A^(mu_j-1) b_j]
  Eigen::MatrixXd Ac;    ///< T^-1 A T, n x n
  Eigen::MatrixXd Bc;    ///< T^-1 B, n x m
  Eigen::MatrixXd S_a;   ///< n x m, 1 at (sigma_j, j)
  Eigen::MatrixXd S_li;  ///< m(K+1) x n, A^k b_i -> stacked row k m + i
  Eigen::MatrixXd S_ld;  ///< m(K+1) x m, 1 at (mu_j m + j, j)
  Eigen::MatrixXd R_prc; ///< m(K+1) x m = S_ld - S_li A_c S_a = [R_0; ...; R_K] (eq. 26)
  Eigen::VectorXd state_scaling;  ///< balancing: x = diag(state_scaling) x_balanced
};

/// W_p = Z_p R_p^-1 with R_p column reduced (Gamma_c unit upper triangular; structure theorem:
/// column j holds the coefficients of A^mu_j b_j on the chains scanned before it), column
/// degrees mu_j, and det R_p = det(sI - A) when (A, B) is controllable.
struct RightCoprimeMfd {
  PolynomialMatrix Zp;  ///< p x m, column j of degree < mu_j (== mu_j when D != 0)
  PolynomialMatrix Rp;  ///< m x m
  std::vector<int> controllability_indices;  ///< mu_j, sum = controllable rank
  std::vector<int> observability_indices;    ///< nu_i (outputs), sum = observable rank
  int observability_index = 0;               ///< nu = max nu_i
  int controllable_rank = 0;
  int observable_rank = 0;
  RankScan controllability_scan;
  RankScan observability_scan;
  MfdConstruction construction = MfdConstruction::kOrthogonal;
  StructureTheoremData structure;  ///< filled by kStructureTheorem (state_scaling always)
  OrthogonalBasisData orthogonal;  ///< filled by kOrthogonal
};

/// Checks of one MFD against its state-space model.
struct MfdChecks {
  /// max over the grid of ||Z_p - W_p R_p||_2 / (||W_p||_2 ||R_p||_2).
  double reconstruction_residual = 0.0;
  /// max over the grid of |det R_p(s) - det(sI - A)| / |det(sI - A)|.
  double det_Rp_vs_charpoly_rel_err = 0.0;
  /// min over the eigenvalues lambda of A of sigma_min / sigma_max of [R_p(lambda); Z_p(lambda)]
  /// (0: a common right factor, not coprime).
  double coprimeness_margin = 0.0;
  bool coprime = false;
};

/// Relative degrees from the Markov parameters M_0 = D, M_k = C A^(k-1) B: the relative
/// degree of a column (row) is the smallest k with a nonzero column (row) of M_k; -1 for a
/// zero column (row). elementwise(i, j) is n*_ij (-1 for a zero entry).
struct RelativeDegrees {
  std::vector<int> column;
  std::vector<int> row;
  Eigen::MatrixXi elementwise;
};

/// The Wolovich-Falb interactor of a square, invertible W: xi(s) lower triangular with
/// xi_ii = s^f_i, xi_ij divisible by s, such that K_p = lim_{s->inf} xi(s) W(s) is
/// nonsingular. H_p = xi^-1 is the Hermite normal form of eq. 36.
struct Interactor {
  bool exists = false;       ///< false: W singular (no interactor of degree <= n)
  PolynomialMatrix xi;       ///< m x m
  Eigen::MatrixXd Kp;        ///< m x m
  double det_Kp = 0.0;
  bool diagonal = false;     ///< all off-diagonal entries of xi are zero
  std::vector<int> degrees;  ///< f_i
  double min_kept_singular_value = 1.0;  ///< closest rank decision (relative)
  double max_rejected_singular_value = 0.0;
};

/// The diagonal precompensator of eq. 29, W_c = diag(1/pi(s)^k_i), pi(s) = s + a, with
/// k_i = max_j d_j - d_i (d the column relative degrees), and the high-frequency gain of
/// W_p W_c (eq. 31): column i of K_p-bar is column i of M_(d_i).
struct Precompensator {
  std::vector<int> k;  ///< exponents k_i
  double pole_rad_s = 1.0;
  Eigen::MatrixXd Kp_bar;  ///< m x m
  double det_Kp_bar = 0.0;
  double rcond_Kp_bar = 0.0;
  bool singular = true;
  int common_relative_degree = 0;  ///< max_j d_j: every column of W_p W_c has it
};

/// A transmission zero list with its least stable element.
struct ZeroSet {
  Eigen::VectorXcd zeros;  ///< finite transmission zeros (SLICOT AB08ND pencil)
  double max_real_part = -std::numeric_limits<double>::infinity();  ///< -inf when none
  int num_infinite_zeros = 0;
  int normal_rank = 0;
};

enum class MfdTermination {
  kOk,
  kInvalidOptions,
  kNotControllable,               ///< sum mu_j < n
  kInputRankDeficient,            ///< B has dependent columns (some mu_j = 0)
  kRankDecisionNearTolerance,
  kNotCoprime,
  kNotSquare,                     ///< p != m and no postcompensator
  kInteractorMissing,             ///< the square plant is singular
  kSingularKpBar,
  kNonMinimumPhase,
};
/// "ok", "invalid_options", "not_controllable", "input_rank_deficient",
/// "rank_decision_near_tolerance", "not_coprime", "not_square", "interactor_missing",
/// "singular_Kp_bar", "non_minimum_phase".
const char* TerminationName(MfdTermination termination);

struct MfdSummary {
  MfdTermination termination = MfdTermination::kOk;
  /// Every failure found, in the order of the analysis (termination is the first).
  std::vector<MfdTermination> failures;
  std::string message;
  MfdChecks checks;
  double time_mfd_s = 0.0;
  double time_compensators_s = 0.0;
  bool ok() const { return termination == MfdTermination::kOk; }
  std::string BriefReport() const;
};

/// The whole analysis of one linear model.
struct MfdAnalysis {
  RightCoprimeMfd mfd;             ///< of the model as given (p x m)
  Eigen::MatrixXd postcompensator; ///< T, m x p (identity when none was given and p == m)
  PolynomialMatrix TZp;            ///< T Z_p, m x m
  RelativeDegrees relative_degrees;  ///< of T W_p
  Interactor interactor;             ///< of T W_p
  Precompensator precompensator;     ///< for T W_p
  bool compensated_hermite_form_diagonal = false;  ///< interactor of T W_p W_c is diagonal
  ZeroSet transmission_zeros;        ///< of (A, B, T C, T D)
  MfdSummary summary;
};

/// Markov parameters M_0 = D, M_k = C A^(k-1) B for k = 1..count-1, each p x m.
std::vector<Eigen::MatrixXd> MarkovParameters(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                              int count);

/// Right coprime MFD of (A, B, C, D) (eq. 24) by options.construction (see MfdConstruction;
/// eq. 26 for the structure theorem). A n x n,
/// B n x m, C p x n, D p x m (D may be empty = zero). `summary` (optional) receives
/// the termination (not_controllable, input_rank_deficient, rank_decision_near_tolerance).
RightCoprimeMfd ComputeRightCoprimeMfd(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                       const MfdOptions& options = {},
                                       MfdSummary* summary = nullptr);

/// Reconstruction residual, det R_p vs det(sI - A), coprimeness (see MfdChecks).
MfdChecks CheckMfd(const RightCoprimeMfd& mfd, const Eigen::MatrixXd& A,
                   const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                   const Eigen::MatrixXd& D, const MfdOptions& options = {});

/// The frequency grid s = j omega of MfdOptions for a matrix A.
std::vector<std::complex<double>> FrequencyGrid(const Eigen::MatrixXd& A,
                                                const MfdOptions& options);

/// Relative degrees of W = C (sI-A)^-1 B + D from its Markov parameters. Column j of
/// M_k = C A^(k-1) B counts as zero when ||C x|| <= zero_tolerance ||C|| ||x||, x = A^(k-1) b_j
/// (rows and entries alike), so the test does not depend on the scale of the states.
RelativeDegrees ComputeRelativeDegrees(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                       double zero_tolerance);

/// Wolovich-Falb interactor of a square W from its Markov parameters (M_0 .. M_(n+1) at
/// least, n the state dimension), rank decisions with `rank_tolerance` (relative).
Interactor ComputeInteractor(const std::vector<Eigen::MatrixXd>& markov, double rank_tolerance);

/// W_c and K_p-bar (eqs. 29-31) from the column relative degrees and Markov parameters.
Precompensator ComputePrecompensator(const RelativeDegrees& degrees,
                                     const std::vector<Eigen::MatrixXd>& markov,
                                     const MfdOptions& options);

/// W_c(s) = diag(1/pi(s)^k_i) as numerator/denominator: returns diag(pi(s)^k_i) (the
/// denominator; the numerator is I).
PolynomialMatrix PrecompensatorDenominator(const Precompensator& precompensator);

/// A state-space model (A, B, C, D) of z = T W_p(s) W_c(s) v: the plant in series after the
/// precompensator filters (k_i first-order sections 1/(s + a) on input i), states ordered
/// [plant; filters]. Its inputs are named v_<input name>.
linearize::LinearModel CompensatedModel(const linearize::LinearModel& model,
                                        const Eigen::MatrixXd& postcompensator,
                                        const Precompensator& precompensator);

/// Finite transmission zeros of (A, B, C, D) (square or not): the generalized eigenvalues
/// of the reduced Rosenbrock pencil computed by SLICOT AB08ND (see mfd.cc for the choice).
ZeroSet TransmissionZeros(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& C, const Eigen::MatrixXd& D);

/// Empty when z = T y can be square for a model with `num_outputs` outputs and `num_inputs`
/// inputs: without T (empty) the counts must be equal, with T it needs one row per input (and
/// one column per output). Otherwise what is wrong, e.g. "10 outputs for 5 inputs and no
/// postcompensator T: give one row of T (a postcompensator entry) per input". This is a
/// property of the configuration, so callers that read one report it as an input error before
/// the analysis (which reports it as kNotSquare).
std::string PostcompensatorProblem(int num_outputs, int num_inputs, const Eigen::MatrixXd& postcompensator);

/// The full analysis: MFD of `model`, checks, and for z = T y (T = `postcompensator`,
/// m x p; empty means identity, allowed only when p == m): relative degrees, interactor,
/// W_c, K_p-bar and transmission zeros. Failures are recorded in the summary, never thrown.
MfdAnalysis AnalyzeLinearModel(const linearize::LinearModel& model,
                               const Eigen::MatrixXd& postcompensator,
                               const MfdOptions& options = {});

/// Polynomial matrix as a JSON list of coefficient matrices (row-major), lowest power first.
nlohmann::json PolynomialMatrixToJson(const PolynomialMatrix& matrix);

}  // namespace heliadapt::mfd
