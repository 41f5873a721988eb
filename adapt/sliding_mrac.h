#pragma once
// Variable-structure MRAC (VS-MRAC, Hsu and Costa 1989, Hsu, Araujo and Costa 1994, Hsu,
// Lizarralde and Araujo 1997) and its multivariable unit-vector form (UV-MRAC, Hsu, Cunha,
// Costa and Lizarralde 2002-2006), with the averaging/lead-filter cascade for relative degree
// n* > 1 and the smooth sliding control (SSC, Hsu 1997) variant: seeds 002 and 003 (Hsu's
// tutorial slides, 002_a0d72aa32d8890ff.txt sections 4, 4.6 and 9, 003_60561689f279a2c3.txt
// sections 4.3-4.5, 6.1-6.2). One class: for one channel the unit vector e/||e|| is the relay
// sign(e), so VS-MRAC is the m = 1 case of UV-MRAC.
//
// Plant and model (output feedback, deviations from the design's trim):
//   y = G(s) u,  G square m x m, uniform relative degree n*, minimum phase, high-frequency
//   gain K_p = C A^(n*-1) B nonsingular (the design's: K_nom);
//   y_M = W_M(s) r,  W_M = diag(k_i Z_i / R_i) of relative degree n* per channel.
// With the MRC regressor omega (adapt/model_reference.h: filters of u and y, then r) there is
// Theta* with u* = Theta*^T omega making y = y_M (matching), and the output error is
//   e = y - y_M = W_M K_p (u - u*)                                         (seed 003, 3.2.2)
// Control (seed 003 6.1.1 IV, seed 002 4.6):
//   u = u_nom + S_p v,  u_nom = Theta_nom^T omega,
// S_p known with -K_p S_p Hurwitz (assumption A1 of seed 003 6.1.1; default S_p = K_nom^-1, so
// K = K_p S_p = I on the design). With K = K_p S_p and u_bar* = S_p^-1 (u* - u_nom),
// e = W_M K (v - u_bar*).
//
// n* = 1 (seed 003 4.4, compact form of Hsu and Araujo 1990; 6.1.1 IV):
//   v = U_0 = -rho_0 e / ||e||  (sign(e) for m = 1),
//   rho = delta + ||S_p^-1|| (sum_j theta_bar_j |phi_j| + c_omega ||phi||) + c_e ||e||,
// theta_bar_j >= |theta*_j - theta_nom,j| (parameter_bounds, or bound_scale |theta*_j| +
// bound_offset from the design's Theta*), phi = omega. W_M SPR makes e = 0 an ideal sliding
// mode reached in finite time for delta > 0 (seed 003 4.4.1 and the Lemma of 6.1.1, eqs.
// 22-25: the UV law is stable iff -K is Hurwitz and rho dominates the disturbance).
//
// n* > 1, N = n* - 1 (seed 003 4.4.1 block diagram and 6.2.3; seed 002 4.4.1a):
//   L(s) = (s + alpha_1) ... (s + alpha_N) with W_M L SPR (per channel), F^-1 = 1/(tau s + 1)
//   the averaging filters;
//   prediction        e_hat = W_M L K_nom (L^-1 v - U_0)
//   auxiliary errors  eps_0 = e - e_hat,  eps_i = F^-1 U_(i-1) - L_i^-1 U_i   (i = 1..N)
//   relays            U_0 = -rho_0 eps_0/||eps_0||,  U_i = rho_i eps_i/||eps_i||,  v = U_N.
// With K_nom = K: eps_0 = W_M L K (U_0 - L^-1 u_bar*), an ideal sliding loop through the SPR
// W_M L, and each stage i makes L_i^-1 U_i track the average of U_(i-1), so L^-1 v ~ U_0 and
// e -> a residual set of order tau (seed 003 4.4.4, Theorems 1-2). The seed's diagram writes
// e_hat = W_M L K_nom (U_0 - L^-1 U_N); the summing-junction signs are not in our copy, and
// with eps_0 = e - e_hat the prediction above is the one that gives the ideal loop (the sign of
// U_0 there follows). Modulations (Theorem 1: f_i >= |F^-1 L^-1_(i+1..N) * U_bar|):
//   rho_i as rho above with phi_i = L^-1_(i+1..N) omega (phi_N = omega), the averaging filters
//   neglected (tau small).
//
// Smooth sliding control (seed 002 9.2, SSC): v = F_av^-1 U_N (the switching part through an
// averaging filter before it reaches the plant); the prediction above uses the applied v, so
// for n* = 1, eps_0 = e - W_M K_nom (v - U_0) = W_M K (U_0 - u_bar*): the relay keeps an ideal
// sliding loop that no plant dynamics are in, and only the averaged, smooth v drives the plant
// and its unmodelled dynamics (the chattering-alleviation mechanism of seed 002 9.1-9.4).
//
// Assumptions, checked on the design (InputError naming the one that fails): square design
// (m inputs, m outputs); uniform relative degree n* (every output row the same), K_nom
// nonsingular; minimum phase (every transmission zero in the open left half-plane); reference
// channels of relative degree n* with W_M L SPR; N = n* - 1 lead poles; -K_nom S_p Hurwitz
// (the sign of the high-frequency gain). The nominal Theta_nom = Theta* of the design needs a
// SISO design or a MIMO design with n = m (states = outputs, adapt/model_reference.h);
// otherwise use nominal: zero and give the bounds. Output feedback only (no state measurement).
//
// Discretization: every filter is an exact ZOH step at the controller period; the relays are
// sampled, so the ideal sliding becomes a switching at the sample rate (its amplitude is of
// order rho dt): run the law fast (seed 003: 100 Hz for the ROV, kHz in simulation).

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

enum class NominalControl {
  kDesign,  ///< u_nom = Theta*^T omega of the design model
  kZero     ///< u_nom = 0 (Hsu and Costa 1989: the relays carry the whole control)
};

struct SlidingMracOptions {
  double controller_period_s = 1e-3;
  /// nu of the regressor filters (degree nu - 1): 0 means the design's state dimension for a
  /// SISO design, 1 (omega = [y; r]) for a MIMO design with n = m.
  int filter_order = 0;
  double filter_pole_rad_s = 1.0;  ///< r_q(s) = Z_M(s) (s + a)^(nu - 1 - deg Z_M), rad/s
  NominalControl nominal = NominalControl::kDesign;
  double delta = 0.1;                 ///< delta > 0 of the modulation (covers input disturbances)
  std::vector<double> parameter_bounds;  ///< theta_bar per regressor entry (empty: from the design)
  double bound_scale = 1.0;           ///< theta_bar = bound_scale |theta*| + bound_offset
  double bound_offset = 0.1;
  double norm_gain = 0.0;             ///< c_omega of the modulation
  double error_gain = 0.0;            ///< c_e of the modulation
  std::vector<double> lead_poles_rad_s;  ///< alpha_1..alpha_N (N = n* - 1), > 0
  double averaging_time_constant_s = 0.01;  ///< tau of F^-1 = 1/(tau s + 1), s
  bool smooth = false;                ///< SSC: v = F_av^-1 U_N
  Eigen::MatrixXd S_p;                ///< m x m (empty: K_nom^-1)
  std::string Validate() const;
};

class SlidingMracController final : public Controller {
 public:
  /// `design`: square A, B, C (outputs tracked), states/inputs/outputs, x0 (trim); `reference`
  /// one channel per output. Throws InputError naming the failed assumption.
  SlidingMracController(const SlidingMracOptions& options, const linearize::LinearModel& design,
                        const OutputReferenceModel& reference, const PlantInterface& plant);

  /// "vs_mrac" (one channel), "uv_mrac" (several), "smooth_sliding" (SSC).
  std::string name() const override;
  const SignalLayout& commanded_outputs() const override { return plumbing_.tracked(); }
  /// Theta_nom (q m) and the modulation bounds (q) and gains.
  int num_parameters() const override;
  int num_filter_states() const override;
  void Reset() override;
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;
  bool adaptive() const override { return true; }
  Eigen::VectorXd ReferenceOutputs() const override { return y_m_ + plumbing_.y0(); }
  Eigen::VectorXd TrackedOutputs() const override { return y_p_ + plumbing_.y0(); }
  /// rho_0 at the last sample (the relay amplitude).
  double ParameterNorm() const override { return rho_.size() ? rho_[0] : 0.0; }
  nlohmann::json ParametersJson() const override;

  int relative_degree() const { return relative_degree_; }
  const Eigen::MatrixXd& theta_nominal() const { return theta_nom_; }
  const Eigen::MatrixXd& theta_design() const { return theta_star_; }
  const Eigen::VectorXd& bounds() const { return bounds_; }
  const Eigen::MatrixXd& K_nom() const { return K_nom_; }
  /// The switching part v applied at the last sample (S_p v is added to u_nom).
  const Eigen::VectorXd& switching() const { return v_; }
  /// eps_0 at the last sample.
  const Eigen::VectorXd& prediction_error() const { return eps_[0]; }

 private:
  void Discretize(double dt_s);
  double Modulation(const Eigen::VectorXd& phi, const Eigen::VectorXd& e) const;

  SlidingMracOptions options_;
  DesignPlumbing plumbing_;
  int m_ = 0, nu_ = 1, q_ = 0, relative_degree_ = 1, N_ = 0;
  Eigen::MatrixXd K_nom_, S_p_, theta_star_, theta_nom_;
  Eigen::VectorXd bounds_, lead_;
  double s_inv_norm_ = 1.0, period_s_ = 0.0;
  RegressorFilterBank bank_;
  ZohStateSpace reference_, predict_v_, predict_u0_;
  // First-order vector filters: z <- a z + b input.
  double avg_a_ = 0.0, avg_b_ = 0.0;
  Eigen::VectorXd lead_a_, lead_b_;
  std::vector<Eigen::VectorXd> avg_, lead_state_, phi_, eps_, U_;
  Eigen::VectorXd smooth_state_, rho_;
  // Work.
  Eigen::VectorXd y_p_, r_, omega_, y_m_, e_, e_hat_, v_, u_p_, unit_, kv_, ku_, scratch_m_, scratch_q_;
};

/// Reads a VS/UV-MRAC section (keys in docs/mrac_family.md). Throws InputError.
SlidingMracOptions ReadSlidingMracOptions(const ConfigNode& node, double controller_rate_hz);

/// Reads an output reference model: a list, one entry per tracked output, of
/// {num: [...], den: [...]} (coefficients highest power first, as MATLAB's tf) or
/// {first_order: a} for a / (s + a). Throws InputError.
OutputReferenceModel ReadOutputReferenceModel(const ConfigNode& node, int num_outputs);

}  // namespace heliadapt::adapt
