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

#include <optional>
#include <string>
#include <utility>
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
  /// kHermite: W_m = H_p = diag(1/pi_i(s)), pi_i monic of degree rho_i with the first rho_i
  /// of `hermite_poles` as roots (eq. 43); kCustom: W_m = diag(1/r_m,i), r_m,i from
  /// reference_poles[i] (eq. 21), rho_i poles each.
  enum class ReferenceModel { kHermite, kCustom };
  ReferenceModel reference_model = ReferenceModel::kHermite;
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

/// design.kind.
enum class DesignKind { kLq, kDynamicInversion, kBezout, kFixedPp };
/// "lq", "dynamic_inversion", "bezout", "fixed_pp" (the configuration's and gain files' names).
const char* DesignKindName(DesignKind kind);

struct DesignOptions {
  DesignKind kind = DesignKind::kLq;
  LqOptions lq;
  DynamicInversionOptions dynamic_inversion;
  BezoutDesignOptions bezout;
  /// The tracked outputs of a full-state design (lq, dynamic_inversion; empty for bezout).
  const std::vector<std::string>& tracked_outputs() const;
};

/// Values per signal name as a configuration gives them ({default: w, NAME: w, ...}), kept
/// with their locations until the model's signal names are known.
struct NamedValues {
  std::optional<double> default_value;
  std::vector<std::pair<std::string, double>> values;
  std::vector<ConfigLocation> where;  ///< one per entry of `values`
  ConfigLocation location;            ///< the map itself
};

/// Signal names as a configuration lists them, with their locations.
struct NamedList {
  std::vector<std::string> names;
  std::vector<ConfigLocation> where;
  ConfigLocation location;
};

/// A matrix as rows of numbers, its size checked once the model is known.
struct RawMatrix {
  std::vector<std::vector<double>> rows;
  std::vector<ConfigLocation> where;  ///< one per row
  ConfigLocation location;
};

/// The `design:` section as read, before there is a linear model: everything that does not
/// depend on the model's signals is final (the Bezout options entirely); names and sizes are
/// checked by ResolveDesignOptions.
struct DesignSpec {
  DesignKind kind = DesignKind::kLq;
  struct Lq {
    std::optional<NamedValues> state_weights, input_weights;
    std::optional<RawMatrix> cross_weights, input_scaling;
    NamedList tracked_outputs;
    bool cross_check = true;
    ConfigLocation location;
  } lq;
  struct DynamicInversion {
    NamedList tracked_outputs;
    /// Desired poles per tracked output (one list for all, or one per output, in tracked order).
    std::vector<Eigen::VectorXcd> poles;
    std::vector<int> relative_degrees;       ///< per tracked output (0: structural; empty: all)
    std::vector<std::string> inner_outputs;  ///< per tracked output ("" none; empty: none)
    std::vector<ConfigLocation> inner_output_where;
    std::vector<Eigen::VectorXcd> outer_poles;
    ConfigLocation location;
  } dynamic_inversion;
  BezoutDesignOptions bezout;  ///< without mfd options and postcompensator (the `mfd:` section)
  ConfigLocation reference_poles_location;
  ConfigLocation location;
  /// The tracked outputs of a full-state design (lq, dynamic_inversion; empty for bezout).
  const std::vector<std::string>& tracked_outputs() const;
};

/// Reads `design:` (kind, lq, dynamic_inversion, bezout; docs/design.md). Throws InputError.
DesignSpec ReadDesignSpec(const ConfigNode& node);

/// The options for a model with these signals (state and input names for the weights, output
/// names for tracked outputs). bezout.postcompensator / bezout.mfd stay as `spec` has them:
/// the caller sets them from the `mfd:` section. Throws InputError at the spec's locations.
DesignOptions ResolveDesignOptions(const DesignSpec& spec, const linearize::LinearModel& model);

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
  /// A design that passed with a caveat: a verification check relaxed by the configuration
  /// that the default would have failed, an uncompensated plant that is not coprime. In
  /// report["warnings"] and one "warning: ..." line each at the end of `summary`.
  std::vector<std::string> warnings;
  std::string summary;  ///< for humans: the solver's brief report and the verification
};

/// Designs one point. Never throws on a numerical failure (ok = false, failure, message).
PointDesign DesignPoint(const linearize::LinearModel& model, const DesignOptions& options);

}  // namespace heliadapt::design
