#pragma once
// Binary MRAC (B-MRAC, Hsu and Costa 1991/1994; multivariable form with passivation, Hsu,
// Teixeira, Costa and Assuncao 2015): seed 003 section 7 (003_60561689f279a2c3.txt, "Binary
// MIMO MRAC and Passivation", eqs. 26-32) and seed 002 section 6. A conventional MRAC with a
// high adaptation gain and the parameter vector projected onto a sphere; as gamma -> infinity it
// becomes unit-vector control (UVC).
//
// Plant and error (relative degree one, output feedback): e = y - y_M = W_M(s) K_p (u - u*),
// u* = Theta*^T omega, W_M diagonal of relative degree one (adapt/model_reference.h for omega).
// Passivation (seed 003 7.2, "Determining the passifying multiplier L"): with the design's
// high-frequency gain factored K_nom = L_p D_p U_p (unit lower, diagonal, unit upper), the
// lower-triangular multiplier L = D_0 (L_p D_p)^-1 makes L K_nom = D_0 U_p, whose eigenvalues
// are the (positive) diagonal of D_0: L K_p has a positive diagonal Jordan form (PDJ, seed 003
// eq. 32) and e_L = L e = W_M L K_p (u - u*) is WSPR (eqs. 30-31).
// Control and adaptation (seed 003 7.2, "B-MRAC MIMO"):
//   u = Theta^T omega = Omega^T theta,   Omega = I_m (x) omega,  theta = vec(Theta),
//   theta_dot = -sigma theta - gamma Omega e_L,
//   sigma = 0 if ||theta|| < M_theta or sigma_eq < 0, else sigma_eq = -gamma theta^T Omega e_L / ||theta||^2,
// M_theta > ||theta*||: the projection keeps theta in the ball of radius M_theta (sigma_eq makes
// d||theta||^2/dt = 0 on the sphere when the gradient points out). Omega e_L = vec(omega e_L^T),
// so Theta_dot = -gamma omega e_L^T inside the ball.
// Relay limit (seed 003 7.2, "Connection between B-MRAC and Unit Control Vector"): as
// gamma -> infinity theta stays on the sphere collinear with -Omega e_L, theta =
// -M_theta Omega e_L / ||Omega e_L||, and u = -M_theta ||omega|| e_L / ||e_L|| (UVC); the
// `relay_limit` option runs that law directly.
//
// Discretization: theta <- theta - dt gamma Omega e_L, then, when ||theta|| > M_theta, theta <-
// M_theta theta / ||theta|| (the projection onto the ball: the sampled form of the sigma_eq
// switching, exact on the sphere). Filters are ZOH.
//
// Assumptions, checked on the design (InputError naming the one that fails): square design,
// relative degree one for every output, K_nom = C B nonsingular; minimum phase; reference
// channels of relative degree one and SPR; the passifying L exists (the leading principal
// minors of K_nom are nonzero) and L K_nom is PDJ (require_pdj: the seed's "without passivation"
// runs set it false to show what happens when it is not); M_theta > ||theta*|| of the design
// when Theta* is known (SISO, or n = m). Output feedback only.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "adapt/controller.h"
#include "adapt/filters.h"
#include "adapt/model_reference.h"
#include "core/config.h"
#include "linearize/linear_model.h"

namespace heliadapt::adapt {

enum class Passivation {
  kNone,  ///< L = I
  kLdu    ///< L = D_0 (L_p D_p)^-1 from K_nom = L_p D_p U_p
};
enum class BinaryRegressor {
  kFilterBank,        ///< omega = [filters of u and y; r] (adapt/model_reference.h)
  kCommandMinusOutput ///< omega = r - y (seed 003 7.3: the visual servo's u* = lambda K_p^-1 (r - x_c))
};
enum class InitialParameters { kZero, kDesign };

struct BinaryMracOptions {
  double controller_period_s = 1e-3;
  double gamma = 5.0;     ///< adaptation gain (seed 003 7.3: 5, 20, 100)
  double M_theta = 3.0;   ///< projection radius (seed 003 7.3: 3 > ||theta*|| = sqrt 2)
  bool relay_limit = false;  ///< gamma = infinity: u = -M_theta ||omega|| e_L / ||e_L||
  Passivation passivation = Passivation::kLdu;
  std::vector<double> D0;    ///< diagonal of D_0 (empty: ones); > 0 (seed 003 7.3: 5, 1)
  bool require_pdj = true;   ///< refuse a design whose L K_nom is not PDJ
  BinaryRegressor regressor = BinaryRegressor::kFilterBank;
  int filter_order = 0;             ///< as SlidingMracOptions::filter_order
  double filter_pole_rad_s = 1.0;
  InitialParameters initial = InitialParameters::kZero;
  std::string Validate() const;
};

class BinaryMracController final : public Controller {
 public:
  /// Throws InputError naming the failed assumption.
  BinaryMracController(const BinaryMracOptions& options, const linearize::LinearModel& design,
                       const OutputReferenceModel& reference, const PlantInterface& plant);

  /// "b_mrac", or "uvc" for the relay limit.
  std::string name() const override { return options_.relay_limit ? "uvc" : "b_mrac"; }
  const SignalLayout& commanded_outputs() const override { return plumbing_.tracked(); }
  int num_parameters() const override { return q_ * m_; }
  int num_filter_states() const override;
  void Reset() override;
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;
  void SetAdaptation(bool enabled) override { adapting_ = enabled; }
  void SetAdaptationWeight(double weight) override { weight_ = weight; }
  bool adaptive() const override { return true; }
  Eigen::VectorXd ReferenceOutputs() const override { return y_m_ + plumbing_.y0(); }
  Eigen::VectorXd TrackedOutputs() const override { return y_p_ + plumbing_.y0(); }
  double ParameterNorm() const override { return Theta_.norm(); }  ///< ||theta|| (Frobenius of Theta)
  nlohmann::json ParametersJson() const override;

  const Eigen::MatrixXd& Theta() const { return Theta_; }
  const Eigen::MatrixXd& theta_design() const { return theta_star_; }
  bool have_design_theta() const { return have_ideal_; }
  const Eigen::MatrixXd& L() const { return L_; }
  /// The UVC law's control for the current regressor and error (what the relay limit applies).
  const Eigen::VectorXd& relay_control() const { return u_relay_; }
  /// omega and e_L = L e at the last sample.
  const Eigen::VectorXd& regressor() const { return omega_; }
  const Eigen::VectorXd& error_L() const { return e_L_; }

 private:
  BinaryMracOptions options_;
  DesignPlumbing plumbing_;
  int m_ = 0, q_ = 0;
  Eigen::MatrixXd L_, theta_star_, Theta_;
  bool have_ideal_ = false, adapting_ = true;
  double weight_ = 1.0, period_s_ = 0.0;
  RegressorFilterBank bank_;
  ZohStateSpace reference_;
  Eigen::VectorXd y_p_, r_, omega_, y_m_, e_, e_L_, u_p_, u_relay_;
};

/// Lower-triangular passifying multiplier L = D_0 (L_p D_p)^-1 of K = L_p D_p U_p (Doolittle
/// factorization without pivoting). Returns false when a leading principal minor vanishes.
bool PassifyingMultiplier(const Eigen::MatrixXd& K, const Eigen::VectorXd& D0, Eigen::MatrixXd* L);

/// Reads a B-MRAC section (keys in docs/mrac_family.md). Throws InputError.
BinaryMracOptions ReadBinaryMracOptions(const ConfigNode& node, double controller_rate_hz);

}  // namespace heliadapt::adapt
