#pragma once
// Two-stage trim for general maneuvers (paper section II.C and III.B.1, eqs. 8 and 14-16;
// docs/trim.md; ../shared/docs/method.md step 1).
//
// A maneuver fixes part of the state (X_c1, eq. 16, selector T1 of eq. 15) and part of the
// state derivative (Xdot_c3, selector T2); every other state and input is an unknown with
// bounds. The solve is
//   stage 1: attitude and rates X_a = [phi, theta, psi, p, q, r] held at their commanded (or
//            guessed) values, a bounded simplex search (NLopt Sbplx or Nelder-Mead) on the
//            weighted squared residual of f(X, U, Theta_0) - Xdot_c finds the rest;
//   stage 2: from there, Ceres Levenberg-Marquardt with exact Jacobians (model::Jet) over
//            every free unknown drives the residual to round-off.
//
// Trim coordinates. The attitude unknowns are the Euler angles (phi, theta, psi; ZYX, body
// to NED), mapped to the plant's unit quaternion; every other state and every input is an
// unknown under its own name. The attitude rows of the residual are the Euler-angle rates
// from the body rates (exact kinematics):
//   phi_dot   = p + (q sin phi + r cos phi) tan theta
//   theta_dot = q cos phi - r sin phi
//   psi_dot   = (q sin phi + r cos phi) / cos theta
// so a turn rate psi_dot can be commanded and the kinematics set p, q, r (the exact steady
// turn has p = -psi_dot sin theta; holding p = 0 as the paper does forces theta = 0 and the
// residual cannot reach round-off: method.md's turn trap). The other residual rows are the
// plant's own state derivatives under the state names.
//
// Units: SI inside (m/s, rad, rad/s). The configuration accepts any speed, angle or rate
// either as a bare number in SI or as {value: V, unit: U} with U one of m/s, ft/s, kn,
// km/h, rad, deg, rad/s, deg/s, rpm (see docs/trim.md).

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "heli_model/plant.h"

namespace heliadapt::trim {

/// One trim unknown (Euler angle, non-quaternion state or input), by name.
struct TrimVariable {
  std::string name;       ///< "phi", "theta", "psi", a state name or an input name
  std::string unit;       ///< SI unit
  bool fixed = false;     ///< true: part of X_c1 (or a held input), value is the command
  bool attitude = false;  ///< part of X_a (phi, theta, psi, p, q, r): held in stage 1
  double value = 0.0;     ///< command when fixed, initial guess when free
  double lower = -1e30;   ///< bounds on a free unknown (SI)
  double upper = 1e30;
  std::string bound_source;  ///< where the bounds come from ("input limit", "default", "config")
};

/// One residual row: an Euler-angle rate (rows "phi", "theta", "psi") or a state derivative
/// (row named after the state; the quaternion rows are replaced by the Euler rates).
struct ResidualRow {
  std::string name;         ///< state (or Euler angle) whose derivative this is
  std::string unit;         ///< unit of the derivative, e.g. "m/s^2"
  bool constrained = true;  ///< part of Xdot_c3; false: excluded (fuel, free position)
  double commanded = 0.0;   ///< Xdot_c3 value (SI)
  double weight = 1.0;      ///< stage-1 weight of this row's squared residual
};

/// A maneuver (eqs. 15-16): which unknowns are fixed (X_c1) and which derivatives are
/// commanded (Xdot_c3), with bounds on every free unknown. Variables are ordered [phi, theta,
/// psi, states without the quaternion..., inputs...]; rows [phi, theta, psi, states without
/// the quaternion...]. Build with MakeManeuver()/ReadManeuver(); edit by name with Variable()
/// and Row().
struct Maneuver {
  std::string kind;         ///< "hover", "straight", "turn" or "general"
  std::string description;  ///< one line for reports, e.g. "coordinated turn 5 deg/s at 1.52 m/s"
  std::vector<TrimVariable> variables;
  std::vector<ResidualRow> rows;
  int num_plant_states = 0;  ///< sizes of the plant this maneuver was built for
  int num_plant_inputs = 0;
  /// Notes the solver passes into the report (e.g. "p = 0 is approximate").
  std::vector<std::string> notes;

  /// Variable / row by name; aborts (invariant) if absent. Find*() return nullptr instead.
  TrimVariable& Variable(const std::string& name);
  const TrimVariable& Variable(const std::string& name) const;
  ResidualRow& Row(const std::string& name);
  const ResidualRow& Row(const std::string& name) const;
  TrimVariable* FindVariable(const std::string& name);
  ResidualRow* FindRow(const std::string& name);
  int NumFree() const;
  int NumConstrainedRows() const;
};

/// The unconstrained maneuver for `plant`: every state and input free with default bounds
/// (inputs: the plant's limits; angles, speeds, rates: see docs/trim.md), every derivative
/// commanded to zero except position (excluded) and the fuel fraction lambda_f (held at its
/// nominal value, derivative excluded: a slow parameter). Initial guesses from
/// NominalState()/NominalInput(). Throws InputError if the plant has no unit quaternion or no
/// body rates that can be found by name.
Maneuver MakeGeneralManeuver(const model::Plant& plant);

/// Hover: body velocity u = v = w = 0 and heading psi fixed, phi and theta free, all rates
/// zero in the residual, rotor speed held at nominal with the throttle free (if the plant has
/// Omega and U_thr).
Maneuver MakeHoverManeuver(const model::Plant& plant, double psi_rad = 0.0);

/// Straight flight with a given ground velocity: horizontal speed along the heading
/// (forward_m_s), to the right of it (right_m_s), climb rate (climb_m_s, up positive) as
/// commanded NED position derivatives; body velocity u, v, w free; heading psi fixed.
Maneuver MakeStraightManeuver(const model::Plant& plant, double forward_m_s, double right_m_s,
                              double climb_m_s, double psi_rad = 0.0);

/// Coordinated level turn: body forward speed u = speed_m_s, sideslip v = 0 fixed, w free
/// with climb rate z_dot = -climb_m_s commanded; psi_dot = turn_rate_rad_s commanded,
/// phi_dot = theta_dot = 0; phi, theta, p, q, r free (exact kinematics; the stage-1 guesses
/// are phi = atan(V psi_dot / g), theta = 0 and the rates that go with them).
Maneuver MakeTurnManeuver(const model::Plant& plant, double speed_m_s, double turn_rate_rad_s,
                          double climb_m_s = 0.0, double psi_rad = 0.0);

/// Reads one maneuver from a YAML map:
///   kind: hover | straight | turn | general      (default general)
///   hover:    psi
///   straight: forward, right, climb, psi          (ground frame; or speed + flight_path_angle)
///   turn:     speed, turn_rate, climb, psi
///   rotor: governed | throttle_held               (default governed: Omega held at nominal)
///   throttle: number                              (with throttle_held; default nominal input)
///   fixed:   {NAME: value, ...}                   (X_c1 / held inputs; overrides the kind)
///   free:    {NAME: {guess, min, max}, ...}       (frees a variable / sets its guess, bounds)
///   derivatives: {NAME: value, ...}               (Xdot_c3; NAME is a state or phi/theta/psi)
///   exclude_derivatives: [NAME, ...]
///   weights: {NAME: w, ...}                       (stage-1 row weights)
/// Values are SI or {value, unit}. Throws InputError naming the key and line.
Maneuver ReadManeuver(const ConfigNode& node, const model::Plant& plant);

enum class SimplexAlgorithm { kSbplx, kNelderMead };
enum class StageSelection { kBoth, kStage2Only, kStage1Only };

/// Options of both stages. Defaults in-class; Validate() returns "" or names the bad field.
struct TrimOptions {
  StageSelection stages = StageSelection::kBoth;
  // Stage 1 (NLopt bounded simplex, X_a held).
  SimplexAlgorithm simplex = SimplexAlgorithm::kSbplx;
  int stage1_max_evaluations = 2000;
  double stage1_f_tol_rel = 1e-6;   ///< relative change of the weighted squared residual
  double stage1_f_tol_abs = 1e-16;  ///< stop once the weighted squared residual is below
  double stage1_x_tol_rel = 1e-5;
  double stage1_initial_step = 0.05;     ///< initial simplex step, fraction of each bound range
  double stage1_max_initial_step = 1.0;  ///< ... capped at this many units (SI)
  // Stage 2 (Ceres Levenberg-Marquardt, exact Jacobian through model::Jet).
  int stage2_max_iterations = 200;
  double stage2_function_tolerance = 1e-20;
  double stage2_gradient_tolerance = 1e-24;
  double stage2_parameter_tolerance = 1e-16;
  /// Feasible when max |residual| over the commanded rows is at most this (state units).
  double residual_tolerance = 1e-10;
  /// Distance to a bound, as a fraction of the bound range, at which a bound counts as active.
  double active_bound_fraction = 1e-6;

  std::string Validate() const;
};

/// What one stage did.
struct StageSummary {
  bool ran = false;
  int iterations = 0;     ///< NLopt evaluations (stage 1) or Ceres iterations (stage 2)
  double residual = 0.0;  ///< max |residual| over the commanded rows at the end of the stage
  double seconds = 0.0;
  std::string termination;  ///< NLopt result / Ceres termination type
};

/// The result of one trim (design functions return named result structs).
struct TrimResult {
  bool ok = false;        ///< residual_inf <= residual_tolerance
  std::string message;    ///< on failure: the residual that would not go to zero and the bound
  std::string maneuver;   ///< Maneuver::description
  Eigen::VectorXd x0;     ///< trim state X_0 (plant layout, quaternion)
  Eigen::VectorXd u0;     ///< trim input U_0
  Eigen::VectorXd xdot0;  ///< f(X_0, U_0, Theta_0) (plant layout)
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();         ///< phi, theta, psi at the trim
  Eigen::Vector3d euler_rate_rad_s = Eigen::Vector3d::Zero();  ///< their rates at the trim
  double residual_inf = 0.0;   ///< max |residual| over the commanded rows (state units)
  std::string worst_residual;  ///< name of the row where residual_inf is attained
  StageSummary stage1, stage2;
  std::vector<std::string> active_bounds;  ///< e.g. "U_thr at upper bound 1 (input limit)"
  std::vector<std::string> notes;          ///< copied from the maneuver
  std::string BriefReport() const;
};

/// Solves one trim (eqs. 14-16). Warm starts (plant layout) replace the initial guesses of the
/// free unknowns; fixed values always come from the maneuver. Never throws on a numerical
/// failure: ok = false with the message. Aborts (invariant) if `maneuver` was built for a
/// plant of another size or options are invalid.
TrimResult SolveTrim(const model::Plant& plant, const Maneuver& maneuver,
                     const TrimOptions& options, const Eigen::VectorXd* warm_start_x = nullptr,
                     const Eigen::VectorXd* warm_start_u = nullptr);

/// Trims each operating point in order, each warm-started from the previous point's result
/// when that one succeeded (paper task 2: 12 points around a circle in the U_g-W_g plane).
std::vector<TrimResult> SolveSchedule(const model::Plant& plant,
                                      const std::vector<Maneuver>& points,
                                      const TrimOptions& options);

/// The paper's task-2 schedule: `count` straight-flight points on a circle in the U_g-W_g plane
/// (U_g forward ground speed, W_g climb rate up positive), starting at angle 0 (U_g = centre +
/// radius, W_g = centre) and going counter-clockwise.
std::vector<Maneuver> MakeCircleSchedule(const model::Plant& plant, double center_forward_m_s,
                                         double center_climb_m_s, double radius_m_s, int count);

/// Per-point JSON (issue 4): {"ok", "maneuver", "message", "state": {"names", "units",
/// "values"}, "input": {...}, "xdot": {...}, "euler_rad", "euler_rate_rad_s",
/// "residual_inf", "worst_residual", "stage1"/"stage2": {"iterations", "residual", "seconds",
/// "termination"}, "active_bounds", "notes"}.
nlohmann::json TrimResultToJson(const TrimResult& result, const model::Plant& plant);

/// The whole `trim:` section of a configuration:
///   trim:
///     maneuver: {...}           # one point (ReadManeuver), or
///     schedule: {points: [{...}, ...]} or {circle: {center_forward, center_climb, radius, count}}
///     options: {stages, simplex, stage1_max_evaluations, ..., residual_tolerance}
///     evidence: {random_starts: N, seed: S}   # optional: stage-2-only vs both-stage success rates
struct TrimSetup {
  std::vector<Maneuver> points;  ///< one for a single maneuver
  bool schedule = false;         ///< true: report as "points": [...]
  TrimOptions options;
  int evidence_random_starts = 0;
  unsigned evidence_seed = 1;
};

/// Reads a `trim:` node (throws InputError). Other commands (linearize, mfd) call this on their
/// configuration's `trim:` section and then SolveTrimSetup().
TrimSetup ReadTrimSetup(const ConfigNode& trim_node, const model::Plant& plant);

/// Solves every point of `setup` (SolveTrim for one, SolveSchedule for a schedule).
std::vector<TrimResult> SolveTrimSetup(const model::Plant& plant, const TrimSetup& setup);

/// The trim report body: a single point's JSON merged at top level, or {"points": [...]}; plus
/// "all_ok".
nlohmann::json TrimReportJson(const TrimSetup& setup, const std::vector<TrimResult>& results,
                              const model::Plant& plant);

/// Evidence that the two stages earn their keep: from `count` random initial guesses
/// (uniform within the bounds of every free unknown, seed `seed`), how often stage 2 alone
/// and both stages reach the trim `reference` (ok and every unknown within `match_tol` of
/// it, in SI units scaled by the bound range).
struct StartStatistics {
  int starts = 0;
  int stage2_only_found = 0;
  int both_stages_found = 0;
  int stage2_only_other_trim = 0;  ///< converged (ok) to a different trim than `reference`
  int both_stages_other_trim = 0;
  double stage2_only_rate() const { return starts ? double(stage2_only_found) / starts : 0.0; }
  double both_stages_rate() const { return starts ? double(both_stages_found) / starts : 0.0; }
};
StartStatistics CompareRandomStarts(const model::Plant& plant, const Maneuver& maneuver,
                                    const TrimOptions& options, const TrimResult& reference,
                                    int count, unsigned seed, double match_tol = 1e-6);

}  // namespace heliadapt::trim
