#pragma once
// One design at one operating point, from a linear model to a gain-file point and a report
// (the body of `heliadapt design`, also used per point of a gain schedule).
//
// Kinds (design.kind):
//   lq                 LQ baseline, full state (lq.h), exported for eq. 44 (K, Q, A_m, B_m)
//   dynamic_inversion  DI with integral action (dynamic_inversion.h)
//   bezout             the adaptive controller's initial parameters: eq. 43 with W_m = H_p
//   fixed_pp           the fixed pole-placement baseline: the same controller with its
//                      parameters frozen (W_m = H_p by default, or a custom R_m^-1 of eq. 21)
// For bezout/fixed_pp the plant is z = T W_p W_c v (mfd.h: postcompensator T of eq. 32 and
// precompensator W_c of eq. 29 when K_p is singular), its right coprime MFD Z_p R_p^-1 is
// computed on the compensated state-space model, and the closed loop is verified on that
// state-space model (bezout.h).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "design/bezout.h"
#include "design/dynamic_inversion.h"
#include "design/gain_file.h"
#include "design/lq.h"
#include "linearize/linear_model.h"
#include "mfd/mfd.h"

namespace heliadapt::design {

struct BezoutDesignOptions {
  int nu = 0;                        ///< controller order; 0: observability index of the plant
  Eigen::VectorXcd filter_poles;     ///< roots of r_q (the first nu - 1 are used), 1/s
  /// "hermite": W_m = H_p = diag(1/pi_i(s)), pi_i monic of degree rho_i with the first rho_i
  /// of `hermite_poles` as roots (eq. 43); "custom": W_m = diag(1/r_m,i), r_m,i from
  /// reference_poles[i] (eq. 21), rho_i poles each.
  std::string reference_model = "hermite";
  Eigen::VectorXcd hermite_poles;
  std::vector<Eigen::VectorXcd> reference_poles;
  Eigen::MatrixXd postcompensator;   ///< T, m x p (empty: identity, p == m)
  bool precompensate = true;         ///< insert W_c when K_p of T W_p is singular
  mfd::MfdOptions mfd;
  BezoutSolveOptions solve;
  /// Verification thresholds (relative). The pole check compares cluster means of 2m-fold
  /// roots, which scatter between 1e-7 and 2e-6 over equivalent MFDs of the hover plant
  /// (docs/design.md); a wrong design misses by 1e-2 or more. The model match is the sharp check.
  double max_pole_error = 1e-5;
  double max_model_match_error = 1e-6;
};

struct DesignOptions {
  std::string kind;  ///< lq | dynamic_inversion | bezout | fixed_pp
  LqOptions lq;
  DynamicInversionOptions dynamic_inversion;
  BezoutDesignOptions bezout;
};

/// Reads `design:` for a model with these signals (state and input names for the weights,
/// output names for tracked outputs). The postcompensator and MFD options come from the
/// `mfd:` section (set bezout.postcompensator / bezout.mfd from it). Throws InputError.
DesignOptions ReadDesignOptions(const ConfigNode& node, const linearize::LinearModel& model);

/// The outcome at one operating point.
struct PointDesign {
  bool ok = false;
  std::string failure;  ///< machine name, e.g. "singular_Kp_bar", "non_minimum_phase", "inconsistent"
  std::string message;
  GainPoint point;      ///< gains (filled as far as the design got)
  nlohmann::json controller = nlohmann::json::object();  ///< kind-specific scalars for the file
  /// design.json fields: bezout_residual, poles_requested, poles_achieved, max_pole_error,
  /// model_match_error, lq: {K, P_residual}, and details per kind.
  nlohmann::json report = nlohmann::json::object();
  std::string summary;  ///< one line for humans
};

/// Designs one point. Never throws on a numerical failure (ok = false, failure, message).
PointDesign DesignPoint(const linearize::LinearModel& model, const DesignOptions& options);

}  // namespace heliadapt::design
