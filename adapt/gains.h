#pragma once
// Plain gain structs the controllers are built from, with converters from the design
// module's result types (design/bezout.h, design/lq.h, design/dynamic_inversion.h) and the
// compensators of mfd/mfd.h. All signals are deviations from the trim (paper eqs. 7, 13):
// y_p = Y - y0 with y0 = C X0, u_p = U - U0, x_p = X - X0.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/signals.h"
#include "design/bezout.h"
#include "design/dynamic_inversion.h"
#include "design/gain_file.h"
#include "design/lq.h"
#include "mfd/mfd.h"

namespace heliadapt::adapt {

/// The pole-placement controller of eq. 22 for the square, compensated plant
/// z_p = T W_p(s) W_c(s) v (eqs. 29-33) with reference model H_p = diag(1 / pi_i(s)) (eq. 36).
struct PolePlacementGains {
  int nu = 1;                       ///< controller order (filters of degree nu - 1)
  Eigen::VectorXd r_q;              ///< monic Hurwitz, degree nu - 1, lowest power first
  Eigen::MatrixXd K_0;              ///< m x m
  std::vector<Eigen::MatrixXd> C;   ///< C_1 .. C_(nu-1), m x m each
  std::vector<Eigen::MatrixXd> D;   ///< D_0 .. D_(nu-1), m x m each
  /// pi_i(s) of H_p = diag(1/pi_i) (monic, degree = relative degree of row i, lowest first).
  std::vector<Eigen::VectorXd> reference_denominators;
  Eigen::MatrixXd K_p;              ///< high-frequency gain of the compensated plant, m x m
  Eigen::MatrixXd postcompensator;  ///< T of eq. 32, m x p (empty: identity, p == m)
  std::vector<int> precompensator_orders;  ///< k_i of eq. 29 (empty: no W_c)
  double precompensator_pole_rad_s = 1.0;  ///< pi(s) = s + a of W_c, 1/s
  /// Which plant inputs the m controller outputs drive (empty: all, plant has m inputs);
  /// the others are held at their trim value.
  std::vector<int> input_indices;
  Eigen::VectorXd y0;               ///< plant outputs at trim, p (empty: zero)
  Eigen::VectorXd u0;               ///< plant inputs at trim, all plant inputs (empty: zero)

  int num_channels() const { return static_cast<int>(K_0.rows()); }
  /// Theta_c = [K_0, C_1 .. C_(nu-1), D_0 .. D_(nu-1)], m x 2 m nu (eq. 22).
  Eigen::MatrixXd Theta() const;
  /// Empty when consistent, else "field: problem".
  std::string Validate() const;
};

/// From design's Bezout solution (eq. 43) of the compensated plant z = T W_p W_c v:
/// `reference_denominators` are the pi_i of H_p (the BezoutProblem's r_m), `postcompensator`
/// T (empty: identity), `precompensator` W_c (nullptr or all k_i = 0: none).
PolePlacementGains PolePlacementGainsFromBezout(const design::BezoutSolution& solution,
                                                const std::vector<Eigen::VectorXd>& reference_denominators,
                                                const Eigen::MatrixXd& postcompensator,
                                                const mfd::Precompensator* precompensator);

/// From a gain-file point of kind "bezout" or "fixed_pp" (matrices K_0, C_i, D_j, T, K_p;
/// controller scalars nu, r_q, r_m, precompensator {k, pole_rad_s}; design/design.cc writes
/// them). y0 = T-free plant outputs are not in the file: set y0 from the trim afterwards.
/// Throws InputError naming the missing key.
PolePlacementGains PolePlacementGainsFromGainPoint(const design::GainFile& file, const design::GainPoint& point,
                                                   const std::string& file_label);

/// The same for a plant with more inputs than the design drove (paper task 3: 4 of 5 inputs,
/// the throttle held): input_indices are the gain point's input names looked up in
/// `plant_inputs`, and u0 = plant_u0 (every plant input at its trim value; the inputs the
/// controller does not drive stay there). Throws InputError when a name is not a plant input
/// or plant_u0 has the wrong size.
PolePlacementGains PolePlacementGainsFromGainPoint(const design::GainFile& file, const design::GainPoint& point,
                                                   const std::string& file_label, const SignalLayout& plant_inputs,
                                                   const Eigen::VectorXd& plant_u0);

/// u_p = Q (K x_p + r_m + d_hat) with the reference model xdot_m = A_m x_m + B_m r_m (eq. 44),
/// r_m = N_r (y_c - C_t x0) for the tracked outputs y_t = C_t x.
struct FullStateGains {
  Eigen::MatrixXd K;    ///< m x n
  Eigen::MatrixXd Q;    ///< m x m
  Eigen::MatrixXd A_m;  ///< n x n
  Eigen::MatrixXd B_m;  ///< n x m
  Eigen::MatrixXd C_t;  ///< m x n tracked outputs
  Eigen::MatrixXd N_r;  ///< m x m command prefilter
  /// Plant output index of each design state (the states must be measured), n entries.
  std::vector<int> state_output_indices;
  std::vector<int> input_indices;   ///< as in PolePlacementGains
  Eigen::VectorXd x0;               ///< trim state in the design coordinates, n (empty: zero)
  Eigen::VectorXd u0;               ///< plant inputs at trim (empty: zero)
  int num_states() const { return static_cast<int>(K.cols()); }
  int num_channels() const { return static_cast<int>(K.rows()); }
  std::string Validate() const;
};

/// From a gain-file point of kind "lq" (matrices K, Q, A_m, B_m, N_r, C_t) for a controller
/// that receives the design states themselves (state_output_indices 0..n-1); input_indices
/// from the point's input names in `plant_inputs`, u0 = plant_u0. Throws InputError naming a
/// missing matrix (N_r and C_t exist only when the design had tracked outputs).
FullStateGains FullStateGainsFromGainPoint(const design::GainPoint& point, const std::string& file_label,
                                           const SignalLayout& plant_inputs, const Eigen::VectorXd& plant_u0);

/// From design's LQ export. `plant_outputs` names the plant's outputs; each design state is
/// looked up there by name (InputError-free: a missing state is a HELIADAPT_CHECK failure;
/// check with FindStateOutputs first).
FullStateGains FullStateGainsFromLq(const design::LqDesign& lq, const linearize::LinearModel& model,
                                    const SignalLayout& plant_outputs);

/// Plant output index of each name in `states` (-1 when the plant does not measure it).
std::vector<int> FindStateOutputs(const SignalLayout& states, const SignalLayout& plant_outputs);

/// u_p = K_x x_p + K_i eta + K_r r, eta_dot = r - C_t x_p, r = y_c - C_t x0.
struct DynamicInversionGains {
  Eigen::MatrixXd K_x, K_i, K_r, C_t;
  std::vector<int> state_output_indices;
  std::vector<int> input_indices;
  Eigen::VectorXd x0, u0;
  std::string Validate() const;
};

/// From a gain-file point of kind "dynamic_inversion" (K_x, K_i, K_r, C_t); as
/// FullStateGainsFromGainPoint otherwise.
DynamicInversionGains DynamicInversionGainsFromGainPoint(const design::GainPoint& point, const std::string& file_label,
                                                         const SignalLayout& plant_inputs,
                                                         const Eigen::VectorXd& plant_u0);
DynamicInversionGains DynamicInversionGainsFromDesign(const design::DynamicInversionDesign& di,
                                                      const linearize::LinearModel& model,
                                                      const SignalLayout& plant_outputs);

}  // namespace heliadapt::adapt
