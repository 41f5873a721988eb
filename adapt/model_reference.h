#pragma once
// Pieces the model-reference laws of seeds 002-004 share (adapt/cmrac.h, adapt/sliding_mrac.h,
// adapt/binary_mrac.h): where a law designed on a linear model meets the plant, the two kinds
// of reference model, SISO transfer functions and their realization, the matching conditions
// and ideal parameters, and the positivity tests (SPR, PDJ) the laws' assumptions rest on.
//
// Conventions. A law is designed on a linearize::LinearModel (A, B, C; D = 0) about its
// operating point (x0, u0): x_p = x - x0, u_p = u - u0, y_p = C x_p are deviations. The plant
// side is named: the design's states and outputs are looked up among the plant's measured
// outputs by name, the design's inputs among the plant's inputs (the other plant inputs stay at
// their trim value). Commands are absolute values of the design's outputs (the tracked
// outputs); the law works with r = y_c - C x0.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "adapt/filters.h"
#include "core/signals.h"
#include "heli_model/plant.h"
#include "linearize/linear_model.h"

namespace heliadapt::adapt {

/// The plant a law drives: its measured outputs (what Update() receives), its inputs (what
/// Update() writes) and the trim value of every input.
struct PlantInterface {
  SignalLayout outputs;
  SignalLayout inputs;
  Eigen::VectorXd u0;  ///< one entry per plant input (empty: zero)
  /// From a plant and its trim input (all plant inputs).
  static PlantInterface Of(const model::Plant& plant, const Eigen::VectorXd& u0);
};

/// Index plumbing between a design model and the plant (see the file comment). Throws
/// InputError naming `law` and the design signal the plant does not have.
class DesignPlumbing {
 public:
  DesignPlumbing() = default;
  /// `need_states`: every design state must be a measured plant output (state feedback).
  /// Outputs that the plant does not measure are computed as C x_p when the states are
  /// measured; otherwise they are an error. `trim_input`: false drives the design's inputs from
  /// zero instead of from u0 (a law that learns the trim itself).
  DesignPlumbing(const linearize::LinearModel& design, const PlantInterface& plant, bool need_states,
                 bool trim_input, const std::string& law);

  int num_states() const { return static_cast<int>(x0_.size()); }
  int num_inputs() const { return static_cast<int>(input_indices_.size()); }
  int num_outputs() const { return static_cast<int>(y0_.size()); }
  int num_plant_outputs() const { return num_plant_outputs_; }
  int num_plant_inputs() const { return static_cast<int>(u0_.size()); }
  const SignalLayout& tracked() const { return tracked_; }
  const Eigen::VectorXd& x0() const { return x0_; }
  const Eigen::VectorXd& y0() const { return y0_; }

  /// x_p = y[state] - x0 (needs the states). No allocation.
  void States(const Eigen::VectorXd& y, Eigen::VectorXd* x_p) const;
  /// y_p = y[output] - y0, or C x_p for an unmeasured output. No allocation.
  void Outputs(const Eigen::VectorXd& y, Eigen::VectorXd* y_p) const;
  /// u = u0 with u_p added at the driven inputs (resized to the plant's inputs once).
  void Write(const Eigen::VectorXd& u_p, Eigen::VectorXd* u) const;

 private:
  std::vector<int> state_indices_, output_indices_, input_indices_;
  Eigen::MatrixXd C_;
  Eigen::VectorXd x0_, y0_, u0_;
  SignalLayout tracked_;
  int num_plant_outputs_ = 0;
  mutable Eigen::VectorXd x_scratch_;
};

// ---------------------------------------------------------------------------------------------
// State reference model (seed 004 eq. 16):  x_r_dot = A_r x_r + B_r r.

struct StateReferenceModel {
  Eigen::MatrixXd A_r;  ///< n x n, Hurwitz
  Eigen::MatrixXd B_r;  ///< n x m
  /// Empty when valid for n states and m commands, else the problem.
  std::string Validate(int n, int m) const;
};

/// Seed 004 eqs. 31-32 for every tracked output of `design`: output i must be a single state
/// j whose derivative is a single other state k (x_j_dot = x_k: a position and its rate); row k
/// of A_r becomes -omega_n^2 e_j - 2 zeta omega_n e_k and B_r(k, i) = omega_n^2, every other row
/// of A_r is A's. Throws InputError when an output is not such a chain.
StateReferenceModel SecondOrderChainReference(const linearize::LinearModel& design, double omega_n_rad_s,
                                              double zeta);

/// The matching condition (seed 004 eq. 18) with Lambda = I: A_r = A + B K_x^T, B_r = B K_r^T,
/// solved in least squares (K_x^T = B^+ (A_r - A), K_r^T = B^+ B_r), with the relative
/// residuals of both equations (zero when the condition holds).
struct MatchingGains {
  Eigen::MatrixXd K_x;  ///< n x m
  Eigen::MatrixXd K_r;  ///< m x m
  double residual_A = 0.0;  ///< ||A + B K_x^T - A_r||_F / max(||A_r - A||_F, ||A_r||_F)
  double residual_B = 0.0;  ///< ||B K_r^T - B_r||_F / ||B_r||_F
};
MatchingGains SolveMatching(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const StateReferenceModel& ref);

// ---------------------------------------------------------------------------------------------
// SISO transfer functions and the output reference model  y_m = W_M(s) r, W_M diagonal.

/// num(s) / den(s), coefficients lowest power first, den monic after Normalized().
struct TransferFunction {
  Eigen::VectorXd num;
  Eigen::VectorXd den;
  int RelativeDegree() const;  ///< deg den - deg num
  /// Leading coefficient of num over that of den (the high-frequency gain).
  double HighFrequencyGain() const;
  double DcGain() const;
  /// Empty when proper with a nonzero numerator and a Hurwitz denominator, else the problem.
  std::string Validate() const;
  TransferFunction Normalized() const;  ///< den monic, trailing zero coefficients dropped
};
/// k / (s + a) ... convenience: gain * prod (s - z) / prod (s - p) for real zeros and poles.
TransferFunction TransferFunctionFromRoots(double gain, const std::vector<double>& zeros,
                                           const std::vector<double>& poles);

/// W_M(s) = diag(channels): one SISO transfer function per tracked output.
struct OutputReferenceModel {
  std::vector<TransferFunction> channels;
  /// Empty when every channel is valid, there are m of them and all have relative degree
  /// `relative_degree` (> 0), else the problem.
  std::string Validate(int m, int relative_degree) const;
};

/// Realization of diag(tf_i) with one input and one output per channel (controllable
/// canonical form per channel, D for a proper channel).
ZohStateSpace DiagonalTransferFilter(const std::vector<TransferFunction>& channels);
/// Every channel's transfer function times the same polynomial `factor` (lowest power first).
std::vector<TransferFunction> MultiplyChannels(const std::vector<TransferFunction>& channels,
                                               const Eigen::VectorXd& factor);

/// Strictly positive real test of a stable SISO transfer function of relative degree 0 or 1:
/// Re G(j w) > 0 on a log grid 1e-4 .. 1e4 times the largest pole magnitude and at w = 0,
/// and, for relative degree 1, lim w^2 Re G(j w) > 0. Returns the smallest Re G found (scaled
/// by 1 + w^2 for relative degree 1); positive means SPR.
double SprMargin(const TransferFunction& tf);

/// Positive diagonal Jordan form (seed 003 eq. 32): real positive eigenvalues and a diagonal
/// Jordan form (a full set of eigenvectors, condition below 1e8). Empty when it holds, else why.
std::string PdjProblem(const Eigen::MatrixXd& K);

// ---------------------------------------------------------------------------------------------
// Output feedback MRC: the SISO plant from the design, the regressor and the ideal parameters.

/// The SISO structure of a design (one input, one output): G(s) = k_p N_p(s) / D_p(s) with
/// N_p, D_p monic, n* = deg D_p - deg N_p, the zeros (transmission zeros) for the minimum-phase
/// assumption.
struct SisoPlant {
  TransferFunction tf;     ///< k_p N_p / D_p
  double k_p = 0.0;        ///< high-frequency gain C A^(n*-1) B
  int relative_degree = 0;
  Eigen::VectorXcd zeros;
};
/// Throws InputError (key "design") when the design is not SISO or has no relative degree.
SisoPlant SisoPlantFromDesign(const linearize::LinearModel& design, const std::string& law);

/// The regressor of the output-feedback laws, omega = [filter bank (u, y); r]: the filters of
/// adapt/filters.h RegressorFilterBank (omega_i = s^(i-1)/r_q u, i < nu; s^(j-nu)/r_q y,
/// j = nu .. 2 nu - 1) for m channels with r_q of degree nu - 1, then the m commands; size
/// m (2 nu - 1) + m. With nu = 1 it is [y; r].
/// The ideal control u* = Theta*^T omega of a SISO plant (Theta* a column of that size): the
/// MRC matching identity
///   D_p (r_q - C) - k_p N_p D = N_p Lambda_0 R_m,   r_q = Lambda_0 Z_m,   theta_r = k_m / k_p,
/// solved for C(s) = sum c_k s^k (the u filters) and D(s) = sum d_k s^k (the y filters), with
/// W_M = k_m Z_m / R_m (Z_m, R_m monic) of the plant's relative degree. Needs N_p, D_p coprime
/// and Z_m dividing r_q. Throws InputError (key "design" or "reference_model") otherwise.
Eigen::VectorXd SisoIdealParameters(const SisoPlant& plant, const TransferFunction& reference,
                                    const Eigen::VectorXd& r_q);

/// The MIMO ideal parameters when the design's outputs are its states up to an invertible C
/// (n = m) and W_M = diag(b_i / (s + a_i)): u* = (C B)^-1 [(A_M - C A C^-1) y + B_M r], the
/// regressor [y; r] (nu = 1), Theta* = [(C B)^-1 (A_M - C A C^-1), (C B)^-1 B_M]^T (2m x m).
/// Returns false (and leaves *theta untouched) when C is not square and invertible or a
/// channel is not first order.
bool StaticIdealParameters(const linearize::LinearModel& design, const OutputReferenceModel& reference,
                           Eigen::MatrixXd* theta);

/// r_q(s) = Z(s) (s + a)^(nu - 1 - deg Z) (lowest power first): the regressor filter
/// polynomial of degree nu - 1 containing the reference model's zeros Z (monic). Throws
/// InputError when deg Z > nu - 1.
Eigen::VectorXd FilterPolynomial(int nu, double pole_rad_s, const Eigen::VectorXd& reference_zeros);

/// A SISO design model from a transfer function (strictly proper, den of degree n >= 1): the
/// observable canonical realization (states x1..xn, x1 the output), named `input` and
/// `output`, at a zero operating point. Throws InputError when the transfer function is not
/// strictly proper or its denominator is zero.
linearize::LinearModel DesignFromTransferFunction(const TransferFunction& tf, const std::string& input,
                                                  const std::string& output);

/// x / ||x|| (zero when x = 0): the unit vector of seed 003's UV control (the relay sign() for
/// one channel).
void UnitVector(const Eigen::VectorXd& x, Eigen::VectorXd* unit);

}  // namespace heliadapt::adapt
