#pragma once
// Numerical kernels of the margin analysis (margins.h): a plain state space, its frequency
// response (SLICOT TB05AD), L-infinity norm (SLICOT AB13DD), the complex structured singular
// value of a matrix with scalar blocks (upper bound SLICOT AB13MD, lower bound by a search
// over destabilizing phases with NLopt), and a bracketed scalar root refinement.
// Internal to the design module; sizes in each comment.

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace heliadapt::design::margins_internal {

/// x' = A x + B u, y = C x + D u (n states, m inputs, p outputs; D always p x m).
struct System {
  Eigen::MatrixXd A, B, C, D;
  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(D.cols()); }
  int outputs() const { return static_cast<int>(D.rows()); }
};

/// `second` after `first` (first's outputs feed second's inputs). State [x_first; x_second].
System Series(const System& first, const System& second);
/// Sign of the output changed.
System Negated(System system);
/// The rows and columns at `rows`, `cols`.
System Select(const System& system, const std::vector<int>& rows, const std::vector<int>& cols);
/// S = (I + L)^-1 for square L (feedback u = e - L u); false when I + D is singular.
bool Sensitivity(const System& L, System* S);

/// G(jw) = C (jw I - A)^-1 B + D for many w: A is balanced and reduced to Hessenberg form once
/// (SLICOT TB05AD, Laub 1986), each frequency then costs O(n^2 (m + p)). A frequency on a pole
/// returns a matrix of infinities.
class FrequencyResponse {
 public:
  explicit FrequencyResponse(const System& system);
  Eigen::MatrixXcd At(double w_rad_s);
  const Eigen::VectorXcd& poles() const { return poles_; }

 private:
  System hessenberg_;
  Eigen::VectorXcd poles_;
  Eigen::MatrixXcd g_, hinvb_;
  std::vector<double> dwork_;
  std::vector<std::complex<double>> zwork_;
  std::vector<int> iwork_;
};

/// ||G||_inf = max_w sigma_max(G(jw)) of a system without imaginary-axis poles (SLICOT AB13DD,
/// Bruinsma-Steinbuch); `peak_rad_s` the frequency (+inf when the peak is at w = inf). False
/// with `message` when AB13DD fails.
bool LinfNorm(const System& system, double* norm, double* peak_rad_s, std::string* message);

/// Upper bound of mu_Delta(Z), Delta = diag(delta_1..delta_n) complex scalars (SLICOT AB13MD):
/// inf_D sigma_max(D Z D^-1). `d` (n) receives the scaling; `x` (n - 1) carries the warm start
/// between calls for nearby matrices (empty: cold start). False with `message` on failure.
bool MuUpperBound(const Eigen::MatrixXcd& Z, double* bound, Eigen::VectorXd* d, std::vector<double>* x,
                  std::string* message);

/// A cheap upper bound of the same mu: sigma_max(D Z D^-1) with D from Osborne's balancing
/// (the D of least ||D Z D^-1||_F), never above sigma_max(Z).
double BalancedSigmaBound(const Eigen::MatrixXcd& Z);

/// A lower bound of mu_Delta(Z): max over diagonal unitary Q of the spectral radius of Q Z
/// (each such Q gives a destabilizing Delta = Q / rho), searched from the phases of the
/// D-scaled singular vectors (exact when the upper bound is tight) and `starts` - 1 other
/// points by NLopt (Subplex over the n - 1 relative phases: derivative-free, as the spectral
/// radius is not smooth where eigenvalues of equal modulus cross).
double MuLowerBound(const Eigen::MatrixXcd& Z, const Eigen::VectorXd& d, int starts);

/// A root of f in [a, b] (f(a), f(b) of opposite signs) by the Illinois variant of regula
/// falsi, to |b - a| <= tol (a few lines: no library root finder is among the dependencies).
double RefineRoot(const std::function<double(double)>& f, double a, double fa, double b, double fb, double tol);

/// Finite invariant zeros of a system (SLICOT AB08ND via mfd::TransmissionZeros).
Eigen::VectorXcd Zeros(const System& system);

}  // namespace heliadapt::design::margins_internal
