#pragma once
// Bezout / Diophantine pole placement (paper eqs. 20-25 and 43).
//
// Controller of eq. 22, nu >= 1, filters of order q = nu - 1 with the monic Hurwitz r_q(s):
//   u = K_0 r + sum_{i=1}^{q} C_i [s^(i-1)/r_q(s)] u + sum_{j=0}^{q} D_j [s^j/r_q(s)] y,
// i.e. (r_q I - Z_c) u = r_q K_0 r + Z_d y with Z_c = sum C_i s^(i-1), Z_d = sum D_j s^j (25).
// With the plant y = Z_p R_p^-1 u (right coprime, eq. 24), the closed loop from r to y is
// W_m = R_m^-1 (eq. 21; R_m = H_p^-1 for eq. 43) when
//   Z_c R_p + Z_d Z_p = r_q (R_p - K_0 R_m Z_p)                                  (23)/(43)
// (the paper's R_q = diag(1/r_q) multiplies eq. 23 through). Here R_m = diag(r_m,i(s)) with
// monic Hurwitz r_m,i of degree equal to the relative degree of row i, and K_0 = K_p^-1 with
// K_p = lim_{s->inf} R_m(s) W_p(s) the high-frequency gain: only then does the right side
// lose its leading column coefficients so that both sides have the same column degrees.
//
// Coefficient matching turns (23) into M Theta^T = F: M is the block Sylvester (resultant)
// matrix of R_p and Z_p, one row per (power k, column c) of the identity, one column per
// entry of a row of Theta = [C_1 .. C_q, D_0 .. D_q] (m x m(2 nu - 1)); the m rows of Theta
// share M, so the m^2 (2 nu - 1) unknowns are solved as one sparse M with m right-hand sides
// (the block-diagonal I_m (x) M system, without repeating M). The system has m q + n
// equations per right-hand side (n = sum of the column degrees mu_j of R_p) and is square,
// with a unique solution, only when m nu = n.
//
// Coefficient lists are lowest power first, like mfd::PolynomialMatrix (mfd/polynomial_matrix.h).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "linearize/linear_model.h"

namespace heliadapt::design {

/// P_0, P_1, ..., P_d of P(s) = sum P_k s^k, all of one size.
using MatrixCoefficients = std::vector<Eigen::MatrixXd>;

/// Monic polynomial prod (s - root) from roots (complex ones in conjugate pairs), lowest
/// power first.
Eigen::VectorXd PolynomialFromRoots(const Eigen::VectorXcd& roots);
/// Roots of p (lowest power first) from its companion matrix.
Eigen::VectorXcd PolynomialRoots(const Eigen::VectorXd& coefficients);

struct BezoutProblem {
  MatrixCoefficients Z_p;            ///< m x m numerator, column j of degree < mu_j
  MatrixCoefficients R_p;            ///< m x m denominator, column reduced
  std::vector<int> column_degrees;   ///< mu_j of R_p (empty: computed from R_p)
  int nu = 1;                        ///< controller order, >= 1
  Eigen::VectorXd r_q;               ///< monic Hurwitz, degree nu - 1 (lowest power first)
  std::vector<Eigen::VectorXd> r_m;  ///< m monic Hurwitz r_m,i: W_m = diag(1/r_m,i)
  Eigen::MatrixXd K_0;               ///< m x m; empty: K_p^-1 from HighFrequencyGain
  /// Optional state space of the same plant, y = C (sI - A)^-1 B u (n x n, n x m, m x n);
  /// needed only by FreeParameters::kMinimumH2Complementary.
  Eigen::MatrixXd A, B, C;
};

struct BezoutSolveOptions {
  /// Rank decisions: a direction counts when it is above this times the largest column
  /// norm of the matrix (SPQR's tol is set to the product).
  double rank_tolerance = 1e-11;
  /// Leading coefficients of the right side that must cancel are accepted up to this
  /// relative size (else the system is inconsistent: wrong W_m degrees or K_0).
  double cancellation_tolerance = 1e-9;
  /// Which of the solutions when M has a null space (m nu > n); all give the same nominal
  /// loop r -> y = W_m, and every right coprime MFD of the plant gives the same solution set.
  /// kMinimumNormEquilibrated (the default): the minimum-norm solution of the equilibrated
  /// unknowns D_c^-1 Theta^T, D_c from M's column norms (each parameter weighted by the size
  /// of the R_p or Z_p coefficients it multiplies); these follow the MFD's normalisation, so
  /// another MFD construction selects another controller. kMinimumNormTheta: the minimum-norm
  /// Theta, independent of the MFD. kMinimumH2: the solution minimising the H2 norm of the
  /// output's response to unit white input disturbances and output noise (SelectH2FreeParameters),
  /// independent of the MFD. kMinimumH2Complementary: the solution minimising the H2 norms
  /// of the complementary sensitivities at the plant input and output
  /// (SelectComplementaryFreeParameters; needs BezoutProblem::A, B, C), independent of the MFD.
  /// docs/design.md has the measured robustness of each.
  enum class FreeParameters { kMinimumNormEquilibrated, kMinimumNormTheta, kMinimumH2, kMinimumH2Complementary };
  FreeParameters free_parameters = FreeParameters::kMinimumNormEquilibrated;
  /// How the solution set of eq. 23 is computed. kPolynomial (the default): coefficient
  /// matching on the MFD, M Theta^T = F above. kStateSpace: the same identity written on
  /// BezoutProblem::A, B, C without the MFD (StateSpaceBezoutSolutions); the MFD is still used
  /// for K_p, the residual of eq. 23 and the equilibration of kMinimumNormEquilibrated.
  enum class Formulation { kPolynomial, kStateSpace };
  Formulation formulation = Formulation::kPolynomial;
  std::string Validate() const;
};

struct BezoutSolveSummary {
  bool ok = false;
  std::string termination;  ///< "solved", "inconsistent", "singular_high_frequency_gain", ...
  std::string message;
  int equations = 0;        ///< rows of M (per right-hand side)
  int unknowns = 0;         ///< m^2 (2 nu - 1) controller parameters C_i, D_j
  int rank = 0;             ///< rank of M (per right-hand side)
  int rank_augmented = 0;   ///< rank of [M F]
  int free_parameters = 0;  ///< m (columns of M - rank)
  bool unique = false;
  bool consistent = false;
  double condition_estimate = 0.0;  ///< max |R_ii| / min |R_ii| of SPQR's R (an estimate)
  /// kStateSpace only: rank and 2-norm condition number of the row-equilibrated [X; C]
  /// (StateSpaceBezoutSolutions); 0 with kPolynomial.
  int state_space_rank = 0;
  double state_space_condition = 0.0;
  double system_residual = 0.0;     ///< ||M X - F||_F / (||M||_F ||X||_F + ||F||_F)
  double bezout_residual = 0.0;     ///< eq. 23 as polynomials, relative (see docs/design.md)
  double leading_cancellation = 0.0;  ///< largest dropped leading coefficient, relative
  /// ||W_m K_0^-1 (I - Z_c / r_q)||_2^2 + ||W_m K_0^-1 Z_d / r_q||_2^2 of the chosen solution
  /// (the cost kMinimumH2 minimises; NaN when a Gramian failed).
  double h2_cost = 0.0;
  /// ||T_i||_2^2 + ||T_o||_2^2 of the chosen solution (the cost kMinimumH2Complementary
  /// minimises; NaN without the state space or when a Gramian failed).
  double h2_complementary_cost = 0.0;
  double solve_time_s = 0.0;
  std::string BriefReport() const;
};

/// The controller of eq. 22.
struct BezoutController {
  int nu = 1;
  Eigen::VectorXd r_q;        ///< filter polynomial, degree nu - 1
  Eigen::MatrixXd K_0;        ///< m x m
  MatrixCoefficients C;       ///< C_1 .. C_(nu-1), m x m each
  MatrixCoefficients D;       ///< D_0 .. D_(nu-1), m x m each
  int num_channels() const { return static_cast<int>(K_0.rows()); }
  /// Theta_c = [K_0, C_1, ..., C_(nu-1), D_0, ..., D_(nu-1)], m x m (2 nu).
  Eigen::MatrixXd Theta() const;
};

struct BezoutSolution {
  BezoutController controller;
  Eigen::MatrixXd K_p;  ///< high-frequency gain used
  BezoutSolveSummary summary;
};

/// K_p = lim R_m(s) Z_p(s) R_p(s)^-1 from coefficients: with d_i = deg r_m,i and Gamma_c the
/// highest-column-degree coefficient of R_p, K_p = L Gamma_c^-1, L(i, j) = coefficient of
/// s^(mu_j - d_i) in Z_p(i, j). `proper` is false when R_m W_p is not proper (some entry of
/// R_m Z_p column j exceeds degree mu_j beyond `tol`).
Eigen::MatrixXd HighFrequencyGain(const MatrixCoefficients& Z_p, const MatrixCoefficients& R_p,
                                  const std::vector<int>& column_degrees,
                                  const std::vector<int>& reference_degrees, bool* proper,
                                  double tol = 1e-10);

/// Column degrees of P with entries |x| <= relative_tol * max |P| counted as zero.
std::vector<int> ColumnDegrees(const MatrixCoefficients& P, double relative_tol = 1e-13);

/// Solves eq. 23/43 for C_i, D_j (minimum-norm when not unique) with SuiteSparse SPQR.
/// SPQR is used rather than a dense QR because M is sparse and block-structured and SPQR's
/// rank-revealing factorization gives the rank used by the consistency check.
BezoutSolution SolveBezout(const BezoutProblem& problem, const BezoutSolveOptions& options = {});

/// The solution of eq. 23 with the smallest H2 norm of the output's response to unit white
/// input disturbances d and output noise n. Eq. 23 makes the closed-loop operator fixed,
///   y = W_m K_0^-1 (I - Z_c / r_q) d + W_m K_0^-1 (Z_d / r_q) n,
/// so the cost is quadratic in Theta: with X = Theta^T (m (2 nu - 1) x m, rows [C_1 .. C_q,
/// D_0 .. D_q] by channel) and the solutions X + N Z (N: null space of M, m (2 nu - 1) x f),
/// the minimiser is found column by column of X K_0^-T. The H2 inner products of
/// (1/r_m,i) s^j / r_q come from controllability Gramians (SolveContinuousLyapunov).
/// Returns false with `message` when a Gramian fails. `cost` is the minimised value. With N of
/// no columns X is kept and `cost` is its value.
bool SelectH2FreeParameters(const BezoutProblem& problem, const Eigen::MatrixXd& K_0, const Eigen::MatrixXd& N,
                            Eigen::MatrixXd* X, double* cost, std::string* message);

/// The solution of eq. 23 with the smallest ||T_i||_2^2 + ||T_o||_2^2, the complementary
/// sensitivities at the plant input and output (robust stability against multiplicative
/// uncertainty there): T_i = (I - G) + G Z_c / r_q with G = W_p^-1 W_m K_0^-1, T_o =
/// W_m K_0^-1 Z_d / r_q, both affine in Theta (docs/design.md). Same arguments as
/// SelectH2FreeParameters; needs problem.A, B, C (a realisation of Z_p R_p^-1).
bool SelectComplementaryFreeParameters(const BezoutProblem& problem, const Eigen::MatrixXd& K_0,
                                       const Eigen::MatrixXd& N, Eigen::MatrixXd* X, double* cost,
                                       std::string* message);

/// The solutions of eq. 23 from the plant's state space, y = C (sI - A)^-1 B u (n states,
/// m inputs and outputs, no direct term), without the MFD. Eq. 23 divided by r_q and
/// multiplied by R_p^-1 reads: the controller's feedback terms map u to u - K_0 W_m^-1 y, i.e.
///   e = sum_i C_i [s^(i-1)/r_q] u + sum_j D_j [s^j/r_q] y + K_0 N x  vanishes for every u,
/// where N = [c_i r_m,i(A)] (m x n) and K_0 = L^-1, L = [c_i A^(rho_i-1) B]. With the filter
/// states xi_y (channel c, power k: [s^k/r_q] y_c) and X (m q x n) solving X A - F X = G C
/// (F, G: the filters' companion realisation; row (c, k) of X is c_c A^k r_q(A)^-1), the
/// error splits into parts with the poles of A and of F, each of which must vanish:
///   [Dt D_q] [X; C] = -K_0 N                 (m x m nu unknowns, n equations per row)
///   Z_c = numerator of Dt (sI - F)^-1 X B    (C_1 .. C_q from the Markov parameters)
/// with Dt_j = D_j - a_j D_q (a: r_q's coefficients). So the unknowns are m nu per row
/// instead of m (2 nu - 1), and [X; C] is the only matrix factorised. Needs r_q's roots
/// distinct from A's eigenvalues. Outputs: X_p (m (2 nu - 1) x m, Theta^T in SolveBezout's
/// row order, the minimum-norm solution of the row-equilibrated system) and N_theta (m (2 nu -
/// 1) x f, every solution is X_p + N_theta Z). Returns false with `message` when r_q(A) is
/// singular or K_0 L != I.
bool StateSpaceBezoutSolutions(const BezoutProblem& problem, const Eigen::MatrixXd& K_0, double rank_tolerance,
                               Eigen::MatrixXd* X_p, Eigen::MatrixXd* N_theta, int* rank, double* condition,
                               std::string* message);

// ---- Independent verification: the closed loop as a state-space model ----------------------

/// The controller of eq. 22 on its own, from the plant output z and the command r to the
/// controller output v, with the filters in companion form: state xi = [xi_u (m q); xi_y (m q)],
/// xi_u channel c holds [s^k / r_q] v_c and xi_y channel c holds [s^k / r_q] z_c, k = 0..q-1
/// (q = nu - 1). With D_q [s^q / r_q] = D_q - sum_k a_k D_q [s^k / r_q] (a: r_q's coefficients),
///   v = G_u xi_u + G_y xi_y + D_q z + K_0 r,   G_u = [C_1 .. C_q],  G_y = [D_k - a_k D_q],
///   xi_u' = F xi_u + E v,   xi_y' = F xi_y + E z   (F, E: the companion filter of 1/r_q),
/// so that xi' = A xi + B_z z + B_r r, v = C xi + D_z z + D_r r with
///   A = [F + E G_u, E G_y; 0, F], B_z = [E D_q; E], B_r = [E K_0; 0], C = [G_u, G_y],
///   D_z = D_q, D_r = K_0.
/// Sizes: A 2 m q square, B_z and B_r 2 m q x m, C m x 2 m q, D_z and D_r m x m.
struct BezoutControllerStateSpace {
  Eigen::MatrixXd A, B_z, B_r, C, D_z, D_r;
};
BezoutControllerStateSpace RealizeBezoutController(const BezoutController& controller);

/// Linear plant (A, B, C, D = 0) closed with the controller of RealizeBezoutController, v = u:
/// state [x (n); xi_u (m q); xi_y (m q)]. Input r (m), output y (m). Sizes n + 2 m q.
struct ClosedLoopModel {
  Eigen::MatrixXd A, B, C;
};
ClosedLoopModel BuildClosedLoop(const linearize::LinearModel& plant, const BezoutController& controller);

/// Requested poles of the closed loop: each root of r_q 2m times (m from eq. 23, m more from
/// the non-minimal filter realisation), the roots of every r_m,i, and the plant's
/// transmission zeros (cancelled by design). `sources` names each.
struct RequestedPoles {
  Eigen::VectorXcd poles;
  std::vector<std::string> sources;  ///< "r_q", "r_m[i]", "cancelled_zero"
};

struct BezoutVerification {
  Eigen::VectorXcd poles_achieved;   ///< eig(A_cl), matched to `requested` order
  RequestedPoles requested;
  /// Over clusters of requested poles (poles within cluster_tolerance of each other, relative,
  /// e.g. the 2m copies of each root of r_q): |mean of the cluster's k nearest eigenvalues -
  /// mean of the requested| / max(1, |mean requested|); a simple pole is a cluster of one.
  double max_pole_error = 0.0;
  /// max |p_a - p_r| / max(1, |p_r|) over the greedy pairs of MatchPoles (ill-conditioned for
  /// repeated poles: a k-fold pole can move by eps^(1/k)).
  double max_individual_pole_error = 0.0;
  int num_pole_clusters = 0;
  double model_match_error = 0.0;    ///< max over the grid of ||T(jw) - W_m(jw)||_2 / ||W_m(jw)||_2
  double max_closed_loop_real = 0.0; ///< 1/s
  std::vector<double> frequencies_rad_s;
};

/// Eigenvalues of the closed loop against the requested poles (cluster means and greedy nearest
/// pairs, see BezoutVerification) and its transfer matrix against W_m = diag(1/r_m,i) on
/// `frequencies_rad_s` (empty: 61 points log-spaced over 1e-2..1e2 rad/s).
BezoutVerification VerifyBezout(const linearize::LinearModel& plant, const BezoutController& controller,
                                const std::vector<Eigen::VectorXd>& r_m,
                                const Eigen::VectorXcd& transmission_zeros,
                                std::vector<double> frequencies_rad_s = {}, double cluster_tolerance = 1e-3);

/// Greedy matching: for each requested pole (in order) the nearest unused achieved one.
Eigen::VectorXcd MatchPoles(const Eigen::VectorXcd& requested, const Eigen::VectorXcd& achieved);

}  // namespace heliadapt::design
