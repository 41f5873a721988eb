#pragma once
// Full-state controllers of the comparison (paper IV.A-B):
//   "full_state_adaptive"  eqs. 44-47: u_p = Q (K x_p + r_m + d_hat), K, Q, d_hat adapted
//                          against the reference model xdot_m = A_m x_m + B_m r_m (the LQ
//                          closed loop), starting from the LQ gains;
//   "lq"                   the same structure, fixed, d_hat = 0;
//   "di"                   dynamic inversion with integral action (design/dynamic_inversion.h):
//                          u_p = K_x x_p + K_i eta + K_r r, eta_dot = r - C_t x_p.
// All in deviations from the trim; r_m = N_r (y_c - C_t x0) and r = y_c - C_t x0.
//
// Adaptive laws with e = x_p - x_m and A_m^T P + P A_m = -Q_e (Lyapunov, adapt/filters.h):
//   K_dot = -gamma_1 [B_m^T P e x_p^T + sigma_1 (K - K_0)]                         (45)
//   Q_dot = -gamma_2 [Q B_m^T P e u_p^T Q + sigma_2 (Q - Q_0)]                     (46)
//   d_dot = -gamma_3 [B_m^T P e + sigma_3 d_hat]                                    (47)
// Eq. 46 is written with the applied input u_p = Q u_n: with Psi = Q^-1 the Lyapunov
// derivation gives Psi_dot = gamma B_m^T P e u_p^T, hence Q_dot = -Q Psi_dot Q; the paper's
// "- Gamma_r2 Q" leakage term has the sign of an anti-leakage and is taken as a leakage toward
// Q_0 here, like the other two (the paper's d_hat term multiplies d_hat_dot, read as d_hat).
//
// Robust modifications (each off by default; docs/adapt.md "Robust modifications"), with
// s = B_m^T P e (e = x_p - x_m, or e_u below):
//   dead zone:       the s terms of eqs. 45-47 are dropped while |e|_2 <= e_0;
//   e-modification:  - sigma_e |s| (K - K_0), (Q - Q_0), d_hat added inside the brackets of
//                    eqs. 45-47 (Narendra & Annaswamy 1987);
//   projection:      Lavretsky-Gibson on K - K_0, Q - Q_0 and d_hat, each in its own Frobenius
//                    ball of radius b_K, b_Q, b_d (scalar gains, so Gamma drops out):
//                    f = ((1 + eps) |X~|^2 - b^2) / (eps b^2), and when f > 0 and <X~, X_dot> > 0,
//                    X_dot <- X_dot - f <X~, X_dot> / |X~|^2 X~;
//   saturation-aware error (Karason & Annaswamy 1994): with the deficit Delta = U_applied -
//                    U_commanded on the driven inputs,
//                    e_D_dot = A_m e_D + B_m Lambda Delta,  e_u = e - e_D,
//                    Lambda_dot = gamma_D B_m^T P e_u Delta^T,  Lambda(0) = Q_0^-1 (or 0),
//                    since B = B_m Q*^-1 carries the deficit into the plant; the laws use e_u.
//
// Composite option (CMRAC, adapt/cmrac.h; `composite`, off by default). The plant
// x_dot = A x + B Lambda (u_p + d_0) with B_m = B Q_0 and A_m = A + B_m K* gives, with
// Psi = Q^-1, Psi* = Q_0^-1 Lambda and d* = -Psi* d_0,
//   B_m^+ (x_dot - A_m x - B_m r_m) = Psi* u_p - K* x - d* - r_m,   B_m^+ = (B_m^T B_m)^-1 B_m^T,
// so with the filters lambda_f / (s + lambda_f) (x_f, u_f; lambda_f (x - x_f) the filtered
// x_dot; the filtered r_m cancels) the prediction error of the current estimates is
//   e_Y = Psi_hat u_f - K x_f - d_hat - B_m^+ (lambda_f (x_p - x_f) - A_m x_f)
//       = dPsi u_f - dK x_f - dd,
// and the laws above gain the composite terms (s = B_m^T P e)
//   K_dot += gamma_1 gamma_c e_Y x_f^T,   d_dot += gamma_3 gamma_c e_Y,
//   Psi_dot += -gamma_2 gamma_c e_Y u_f^T   (Q_dot += gamma_2 gamma_c Q e_Y u_f^T Q),
// which turn the Lyapunov derivative of eqs. 45-47, -e^T Q_e e, into -e^T Q_e e - 2 gamma_c
// |e_Y|^2 (same derivation as adapt/cmrac.h (c); here Lambda sits inside Psi, so no weighting).
// They are integrated after the tracking terms, in substeps of their own rate (as
// adapt/cmrac.h), and are not combined with the robust modifications above.

#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "adapt/controller.h"
#include "adapt/filters.h"
#include "adapt/gains.h"
#include "core/config.h"

namespace heliadapt::adapt {

struct FullStateOptions {
  bool adaptive = true;             ///< false: the fixed "lq" controller
  double controller_period_s = 0.01;
  Eigen::MatrixXd Q_e;              ///< n x n symmetric > 0 of the Lyapunov equation (empty: weight I)
  double lyapunov_weight = 1.0;     ///< Q_e = lyapunov_weight I when Q_e is empty, > 0
  double gamma_K = 1.0;             ///< gamma_1 of eq. 45
  double gamma_Q = 0.0;             ///< gamma_2 of eq. 46 (0: Q fixed)
  double gamma_d = 1.0;             ///< gamma_3 of eq. 47
  double sigma_K = 0.0, sigma_Q = 0.0, sigma_d = 0.0;  ///< leakage, 1/s
  bool adapt_trim_estimate = true;  ///< false: d_hat stays 0 (the paper's fig. 3 variant)
  double stop_time_s = std::numeric_limits<double>::infinity();
  double e_modification = 0.0;      ///< sigma_e >= 0
  double dead_zone = 0.0;           ///< e_0 >= 0 on |e|_2 (design-state units)
  /// Projection radii of K - K_0, Q - Q_0, d_hat (infinity: none) and eps of f.
  double projection_bound_K = std::numeric_limits<double>::infinity();
  double projection_bound_Q = std::numeric_limits<double>::infinity();
  double projection_bound_d = std::numeric_limits<double>::infinity();
  double projection_tolerance = 0.1;
  bool saturation_aware_error = false;  ///< adapt on e_u = e - e_D
  double deficit_gain_rate = 0.0;       ///< gamma_D of the Lambda law (0: Lambda fixed)
  bool deficit_gain_from_design = true;  ///< Lambda(0) = Q_0^-1 (false: zero)
  bool composite = false;           ///< add the CMRAC prediction-error terms (see above)
  double gamma_c = 4.0;             ///< prediction-error weight (seed 004: 4)
  double lambda_f = 10.0;           ///< composite filter lambda_f / (s + lambda_f), 1/s (seed 004: 10)
  std::string Validate(int n, int m) const;
};

class FullStateController : public Controller {
 public:
  /// `tracked` names the m tracked outputs (rows of C_t). Throws InputError.
  FullStateController(FullStateGains gains, FullStateOptions options, SignalLayout tracked,
                      int num_plant_outputs, int num_plant_inputs);

  std::string name() const override { return options_.adaptive ? "full_state_adaptive" : "lq"; }
  const SignalLayout& commanded_outputs() const override { return tracked_; }
  /// K (m n) + Q (m m), plus d_hat (m) when it is adapted.
  int num_parameters() const override;
  /// The reference model's n states (the adaptive controller; LQ has none).
  int num_filter_states() const override { return options_.adaptive ? n_ : 0; }
  void Reset() override;
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;
  void SetAdaptation(bool enabled) override { adaptation_enabled_ = enabled; }
  void SetAdaptationWeight(double weight) override { adaptation_weight_ = weight; }
  void SetInputLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) override;
  void ObserveAppliedInput(const Eigen::VectorXd& commanded, const Eigen::VectorXd& applied) override;
  bool adaptive() const override { return options_.adaptive; }
  bool adapting() const { return options_.adaptive && adaptation_enabled_ && !auto_stopped_; }
  const Eigen::VectorXd& deficit_error() const { return e_D_; }
  const Eigen::MatrixXd& deficit_gain() const { return Lambda_; }
  Eigen::VectorXd ReferenceOutputs() const override;  ///< C_t (x_m + x0)
  Eigen::VectorXd TrimEstimate() const override { return d_hat_; }
  double ParameterNorm() const override;
  nlohmann::json ParametersJson() const override;

  const Eigen::MatrixXd& K() const { return K_; }
  const Eigen::MatrixXd& Q() const { return Q_; }
  const LyapunovSolution& lyapunov() const { return lyapunov_; }
  /// x_m of the reference model (deviations) after the last sample.
  const Eigen::VectorXd& reference_state() const { return x_m_; }
  /// ||e_Y|| at the last sample (0 unless composite).
  double prediction_error_norm() const { return e_Y_.norm(); }

 private:
  void Discretize(double dt_s);

  FullStateGains gains_;
  FullStateOptions options_;
  SignalLayout tracked_;
  int n_ = 0, m_ = 0, p_ = 0, num_plant_inputs_ = 0;
  std::vector<int> input_indices_;
  Eigen::VectorXd x0_, u0_, yt0_;
  Eigen::MatrixXd K_, Q_, PB_, Phi_m_, Gamma_m_;
  LyapunovSolution lyapunov_;
  Eigen::VectorXd d_hat_;
  double period_s_ = 0.0, adaptation_weight_ = 1.0;
  bool adaptation_enabled_ = true, auto_stopped_ = false;
  // Work vectors.
  Eigen::VectorXd x_p_, x_m_, e_, r_m_, u_n_, u_p_, s_, qs_, scratch_n_, scratch_m_;
  Eigen::MatrixXd dK_, dQ_;
  Eigen::VectorXd dd_;
  // Saturation-aware error.
  Eigen::VectorXd e_D_, deficit_, lower_, upper_;
  Eigen::MatrixXd Lambda_0_, Lambda_;
  bool deficit_pending_ = false, deficit_adapt_ = false;
  void ApplyDeficit(double dt_s);
  // Composite terms: B_m^+, Q^-1 (cached while Q is fixed), filters and the prediction error.
  Eigen::MatrixXd B_m_pinv_, Q_inverse_;
  Eigen::PartialPivLU<Eigen::MatrixXd> Q_lu_;
  Eigen::VectorXd x_f_, u_f_, e_Y_, psi_u_;
  double filter_a_ = 0.0;
  bool filters_started_ = false;
  void PredictionError();
  void CompositeSteps(double g);
  void AdvanceFilters();
};

/// Reads the composite keys of a full_state_adaptive adaptation section into `options`
/// (ReadFullStateOptions of adapt/options_config.h calls it): composite (bool), gamma_c,
/// lambda_f (the last two only when composite is true, so the caller's CheckAllKeysUsed()
/// refuses them otherwise). Throws InputError.
void ReadFullStateCompositeOptions(const ConfigNode& node, FullStateOptions* options);

class DynamicInversionController : public Controller {
 public:
  DynamicInversionController(DynamicInversionGains gains, double controller_period_s, SignalLayout tracked,
                             int num_plant_outputs, int num_plant_inputs);
  std::string name() const override { return "di"; }
  const SignalLayout& commanded_outputs() const override { return tracked_; }
  int num_parameters() const override;
  int num_filter_states() const override { return static_cast<int>(gains_.C_t.rows()); }  ///< integrators
  void Reset() override { eta_.setZero(); }
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;
  nlohmann::json ParametersJson() const override;

 private:
  DynamicInversionGains gains_;
  SignalLayout tracked_;
  int num_plant_inputs_ = 0;
  std::vector<int> input_indices_;
  Eigen::VectorXd x0_, u0_, yt0_, eta_, x_p_, r_, u_p_, error_;
};

}  // namespace heliadapt::adapt
