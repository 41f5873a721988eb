#pragma once
// Dynamic inversion with integral action (paper IV.A, the "DI" baseline of task 1), on the
// linear model about the trim (x, u deviations), full state available.
//
// For each tracked output y_i = C_i x with relative degree rho_i (structure.h),
//   y_i^(rho_i) = C_i A^rho_i x + C_i A^(rho_i - 1) B u = M_i x + L_i u.
// The law inverts this for the desired dynamics nu_i with an integrator eta_i = int (r_i - y_i):
//   nu_i = c_i0 eta_i + c_i1 (r_i - y_i) - sum_{k=1}^{rho_i - 1} c_i(k+1) C_i A^k x,
//   u    = L^+ (nu - M x)          (L^+ = L^-1 when square, else the minimum-norm right inverse)
// so that each output obeys s^(rho_i + 1) + c_i rho_i s^rho_i + ... + c_i1 s + c_i0 = p_i(s)
// acting on the error, with p_i(s) the monic polynomial of the rho_i + 1 configured poles:
// zero steady-state error to constant commands, and the remaining n - sum rho_i closed-loop
// poles at the transmission zeros (internal dynamics, which must be stable).
// In matrix form (gain file kind "dynamic_inversion"):
//   u = K_x x + K_i eta + K_r r,   eta_dot = r - C_t x.
//
// Outer loop (time-scale separation, the usual helicopter speed loop): a tracked output y_i
// may be controlled through an inner output z_i (e.g. u through the pitch attitude theta).
// Then z_i is inverted at its own relative degree rho_z without integrator,
//   nu_i = c_0 (r_z - z_i) - sum_{k=1}^{rho_z - 1} c_k C_z A^k x,   (rho_z inner poles)
// and the inner command is a PI on the outer error,
//   r_z = k_p (r_i - y_i) + k_i eta_i,   eta_i = int (r_i - y_i),
// with k_p, k_i placing the two outer poles p1, p2 on the slow model y_dot = a y + b r_z of
// the inner closed loop (outer loops open) by singular perturbation: every state but y and
// eta_i is taken as quasi-steady, a = A_ss - A_sf A_ff^-1 A_fs, b = B_s - A_sf A_ff^-1 B_f in
// coordinates whose first one is y = C_y x; then k_p = (a - p1 - p2) / b, k_i = p1 p2 / b. The
// exact closed loop is checked, not assumed (poles reported, unstable refused). The gain file
// keeps the form above (eta still integrates r_i - y_i).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "linearize/linear_model.h"

namespace heliadapt::design {

struct DynamicInversionOptions {
  std::vector<std::string> tracked_outputs;      ///< names in the model's outputs, <= inputs
  /// Desired poles per tracked output (rho_i + 1 of them, 1/s), complex in conjugate pairs.
  std::vector<Eigen::VectorXcd> poles;
  /// Per tracked output: a relative degree to invert at instead of the structural one (0:
  /// structural). A larger degree neglects the smaller, faster input paths of the lower
  /// Markov parameters (e.g. collective on u through the thrust tilt, while the pitch cyclic
  /// acts through the flapping one integration later), the usual engineering DI when L at the
  /// structural degrees is singular; the closed loop is then checked, not assumed: its
  /// eigenvalues are reported against the requested poles and an unstable loop fails.
  std::vector<int> relative_degrees;
  /// Per tracked output: the inner output it is controlled through ("" = none, then
  /// `poles` has rho_i + 1 entries; otherwise `poles` has rho_z entries for the inner loop
  /// and `outer_poles` the two poles of the outer PI loop). Empty vector: no outer loops.
  std::vector<std::string> inner_outputs;
  std::vector<Eigen::VectorXcd> outer_poles;  ///< per tracked output, 2 poles (1/s) or empty
  std::string Validate() const;
};

struct DynamicInversionSummary {
  bool ok = false;
  std::string termination;  ///< "designed", "singular_decoupling_matrix", "unstable_internal_dynamics", ...
  std::string message;
  double decoupling_condition = 0.0;
  double max_closed_loop_real = 0.0;
  double max_pole_error = 0.0;  ///< designed poles vs eigenvalues of the closed loop (relative)
  std::string BriefReport() const;
};

struct DynamicInversionDesign {
  std::vector<int> relative_degrees;  ///< of the inverted rows (the inner output's for an outer loop)
  /// Per tracked output with an outer loop: the PI gains k_p (inner unit per outer unit) and
  /// k_i (per s), and the slow model's a (1/s) and b (outer unit / s per inner unit); zeros
  /// elsewhere.
  Eigen::VectorXd outer_kp, outer_ki, outer_a, outer_b;
  Eigen::MatrixXd C_t;  ///< p_t x n
  Eigen::MatrixXd K_x;  ///< m x n
  Eigen::MatrixXd K_i;  ///< m x p_t
  Eigen::MatrixXd K_r;  ///< m x p_t
  Eigen::MatrixXd A_cl; ///< (n + p_t) x (n + p_t), state [x; eta]
  Eigen::MatrixXd B_cl; ///< (n + p_t) x p_t, input r
  Eigen::VectorXcd poles_requested;  ///< designed poles, then the transmission zeros (square case)
  Eigen::VectorXcd poles_achieved;   ///< eig(A_cl) matched to poles_requested, rest appended
  DynamicInversionSummary summary;
};

/// Sizes: needs options.poles[i].size() == rho_i + 1 (throws InputError-free: the mismatch is
/// reported as termination "wrong_pole_count" naming the output and rho_i).
DynamicInversionDesign DesignDynamicInversion(const linearize::LinearModel& model,
                                              const DynamicInversionOptions& options);

}  // namespace heliadapt::design
