#pragma once
// The linear model of a plant at an operating point (paper eq. 11, method.md step 2):
//   xi_dot = A xi + B u,  y = C xi  (D = 0)
// in linearization coordinates (Euler angles for the quaternion), exact through model::Jet,
// checked against central differences, and reduced:
//  1. attitude: quaternion -> (phi, theta, psi) exactly (coordinates.h);
//  2. drop position (x, y, z) and fuel (lambda_f) where they do not feed back: a candidate
//     state j is dropped when max_i |A_ij| over the kept rows i is <= decoupling_tol (its
//     column is zero in the kept dynamics, so the kept subsystem is exact without it);
//     altitude feeding back through ground effect keeps z (reported). Fuel is a slow parameter
//     (time scale m_f / mdot_max, minutes): by default it is frozen at its operating value and
//     the neglected coupling is reported;
//  3. optional quasi-steady elimination of fast states F (xi_F_dot = 0):
//       A_r = A_SS - A_SF A_FF^-1 A_FS,  B_r = B_S - A_SF A_FF^-1 B_F;
//  4. optional state/input subset (e.g. "longitudinal": u, w, q, theta, Omega [, a1, a1_fb]
//     with U_pcyc, U_col, U_thr, the paper's tasks 1-2); unselected states are frozen at trim;
//  5. controllable/observable/minimal orders by SLICOT TB01PD with balancing (realization.h)
//     and optional removal of the uncontrollable/unobservable part.

#include <complex>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "heli_model/plant.h"
#include "linearize/jacobian.h"
#include "linearize/linear_model.h"
#include "linearize/realization.h"

namespace heliadapt::linearize {

/// One output: y = sum_k weight_k * xi[name_k] over the model's (reduced) states.
struct OutputSpec {
  std::string name;
  std::vector<std::pair<std::string, double>> terms;
  std::string unit;  ///< empty: the unit of the single state, or "mixed"
};

struct ReduceOptions {
  bool euler = true;                         ///< quaternion -> Euler angles
  std::string position = "auto";             ///< auto | drop | keep (x, y, z)
  std::string fuel = "freeze";               ///< freeze | auto | keep (lambda_f)
  double decoupling_tol = 1e-9;              ///< max |A(kept, j)| for "does not feed back", SI per unit of j
  std::vector<std::string> residualize;      ///< states eliminated quasi-steadily
  std::vector<std::string> subset_states;    ///< empty: all remaining, in coordinate order
  std::vector<std::string> subset_inputs;    ///< empty: all inputs
  bool longitudinal = false;                 ///< subset preset (overrides the two lists)
  std::string minimal = "check";             ///< off | check | remove
  double minimal_tol = 1e-10;                ///< TB01PD TOL (<= 0: SLICOT default)
  bool balance = true;                       ///< TB01ID balancing before rank decisions
};

struct LinearizeOptions {
  ReduceOptions reduce;
  std::vector<OutputSpec> outputs;          ///< empty: the plant's measured outputs that remain
  double fd_relative_step = 6.0e-6;         ///< central differences, ~ eps^(1/3)
  double check_floor = 1e-5;                ///< CompareJacobians floor
  double check_tolerance = 1e-4;            ///< jacobian_check_max_rel_err above this fails
  /// Largest |g(xi0, u0)| (SI per row, LinearizeSummary::equilibrium_residual) of a point still
  /// called an equilibrium; above it the result carries a warning. Trims reach 1e-10.
  double equilibrium_tolerance = 1e-6;
  /// Empty when valid, else "field: problem".
  std::string Validate() const;
};

/// The "longitudinal" subset preset for `plant_states` (coordinate names that exist).
std::vector<std::string> LongitudinalStates(const SignalLayout& coordinates);
std::vector<std::string> LongitudinalInputs(const SignalLayout& inputs);

/// How the final model's states relate to the full coordinates (for the trim error model).
struct ReductionMap {
  std::vector<int> kept;          ///< coordinate index of each model state (when !renamed)
  std::vector<int> residualized;  ///< coordinate indices eliminated quasi-steadily
  std::vector<int> inputs;        ///< plant input index of each model input
  Eigen::MatrixXd residual_gain;  ///< -A_SF A_FF^-1 (kept x residualized); empty if none
  bool renamed = false;           ///< minimal realization applied: new state coordinates
  /// d_S + residual_gain d_F for a vector over all coordinates.
  Eigen::VectorXd ReduceVector(const Eigen::VectorXd& full) const;
};

struct LinearizeSummary {
  /// "ok", or a failure name: "jacobian_check_failed", "gimbal_lock",
  /// "residualize_singular", "nonfinite_jacobian".
  std::string termination = "ok";
  std::string message;
  bool ok() const { return termination == "ok"; }
  JacobianCheck jacobian_check;
  double attitude_kinematics_mismatch = 0.0;  ///< NaN without Euler coordinates
  nlohmann::json reductions = nlohmann::json::array();
  RealizationCheck realization;
  std::vector<std::complex<double>> eigenvalues;
  /// Eigenvalues of A with Re > 1e-8 max(1, |lambda|) (an open-loop unstable point).
  std::vector<std::complex<double>> unstable_eigenvalues;
  /// max |g(xi0, u0)| over the rows that must be at rest at an equilibrium (SI of each row's
  /// rate), and that row. Rows taken: the coordinates kept after the position and fuel drops,
  /// except those whose column of A is zero in the kept rows (heading in a steady turn,
  /// feeding nothing back, may drift at a constant rate) and the fuel fraction (it always burns).
  double equilibrium_residual = 0.0;
  std::string equilibrium_worst_row;
  /// Caveats of a model that was still computed: e.g. a point that is not an equilibrium (the
  /// linear model is then that of a moving point). One "warning: ..." line each in BriefReport().
  std::vector<std::string> warnings;
  double time_jacobian_s = 0.0;
  double time_check_s = 0.0;
  double time_reduce_s = 0.0;
  std::string BriefReport() const;
};

struct LinearizeResult {
  LinearModel model;                ///< the final model
  Eigen::MatrixXd A_full, B_full;   ///< in all coordinates, before drops/subsets
  SignalLayout coordinates;         ///< names of the full coordinates
  Eigen::VectorXd xi0;              ///< operating point in full coordinates
  Eigen::VectorXd xi_dot0;          ///< g(xi0, u0) in full coordinates
  ReductionMap map;
  LinearizeSummary summary;
};

/// Linearizes `plant` at plant state x0 (n) and input u0 (m). Throws InputError for names in
/// `options` that do not exist; numerical problems end up in summary.termination.
LinearizeResult Linearize(const model::Plant& plant, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0,
                          const LinearizeOptions& options);

/// C (p x n) for `outputs` over the state layout `states`; throws InputError naming a missing
/// state. Also returns the output layout.
std::pair<Eigen::MatrixXd, SignalLayout> OutputMatrix(const SignalLayout& states,
                                                      const std::vector<OutputSpec>& outputs);

/// Reads a `linearize:` section: {reduce: {attitude, position, fuel, decoupling_tol,
/// residualize, subset, minimal: {mode, tol, balance}}, outputs: [NAME | {name, terms: {...},
/// unit}], jacobian_check: {relative_step, floor, tolerance}, equilibrium_tolerance}.
LinearizeOptions ReadLinearizeOptions(const ConfigNode& node);

/// Reads `operating_point: {state: {NAME: value}, input: {NAME: value}}` (SI; phi/theta/psi in
/// rad are accepted for the quaternion). Unnamed entries take the plant's NominalState() /
/// NominalInput(). Returns {x0, u0}.
std::pair<Eigen::VectorXd, Eigen::VectorXd> ReadOperatingPoint(const ConfigNode& node, const model::Plant& plant);

/// {"A","B","C","D","state_names","input_names","output_names","eigenvalues",
///  "jacobian_check_max_rel_err","jacobian_check","operating_point","reductions",
///  "realization", "summary"} (matrices row-major).
nlohmann::json LinearizeResultToJson(const LinearizeResult& result, const model::Plant& plant,
                                     const Eigen::VectorXd& x0, const Eigen::VectorXd& u0);

}  // namespace heliadapt::linearize
