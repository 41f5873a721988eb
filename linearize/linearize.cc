#include "linearize/linearize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/LU>

#include "core/error.h"
#include "core/report.h"
#include "heli_model/attitude.h"
#include "linearize/coordinates.h"

namespace heliadapt::linearize {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool Contains(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

Eigen::MatrixXd Select(const Eigen::MatrixXd& M, const std::vector<int>& rows, const std::vector<int>& cols) {
  Eigen::MatrixXd S(rows.size(), cols.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) S(i, j) = M(rows[i], cols[j]);
  }
  return S;
}

/// max_i |A(rows_i, col)| and the row where it is reached.
std::pair<double, int> ColumnCoupling(const Eigen::MatrixXd& A, const std::vector<int>& rows, int col) {
  double worst = 0.0;
  int where = -1;
  for (int i : rows) {
    if (std::abs(A(i, col)) > worst) {
      worst = std::abs(A(i, col));
      where = i;
    }
  }
  return {worst, where};
}

/// Fills summary->equilibrium_residual (worst row) and the warning when the point is not an
/// equilibrium of the rows that must be at rest (LinearizeSummary::equilibrium_residual).
void CheckEquilibrium(const PlantJacobian& exact, const std::vector<int>& kept, const SignalLayout& names,
                      double decoupling_tol, double tolerance, LinearizeSummary* summary) {
  for (int i : kept) {
    if (names[i].name == "lambda_f" || ColumnCoupling(exact.A, kept, i).first <= decoupling_tol) continue;
    const double rate = std::abs(exact.xi_dot[i]);
    if (rate > summary->equilibrium_residual || (std::isnan(rate) && summary->equilibrium_worst_row.empty())) {
      summary->equilibrium_residual = rate;
      summary->equilibrium_worst_row = names[i].name;
    }
  }
  if (!(summary->equilibrium_residual <= tolerance)) {
    std::ostringstream warning;
    warning << "the operating point is not an equilibrium: |d" << summary->equilibrium_worst_row << "/dt| = "
            << summary->equilibrium_residual << " " << names[names.IndexOf(summary->equilibrium_worst_row)].unit
            << "/s > " << tolerance << " (equilibrium_tolerance); the model describes a moving point "
            << "(trim it, or check the operating_point)";
    summary->warnings.push_back(warning.str());
  }
}

}  // namespace

std::string LinearizeOptions::Validate() const {
  const std::vector<std::string> positions = {"auto", "drop", "keep"};
  const std::vector<std::string> fuels = {"freeze", "auto", "keep"};
  const std::vector<std::string> minimals = {"off", "check", "remove"};
  if (!Contains(positions, reduce.position)) return "reduce.position: expected auto, drop or keep";
  if (!Contains(fuels, reduce.fuel)) return "reduce.fuel: expected freeze, auto or keep";
  if (!Contains(minimals, reduce.minimal)) return "reduce.minimal.mode: expected off, check or remove";
  if (!(reduce.decoupling_tol >= 0.0)) return "reduce.decoupling_tol: must be >= 0";
  if (!(reduce.minimal_tol < 1.0)) return "reduce.minimal.tol: must be < 1";
  if (!(fd_relative_step > 0.0 && fd_relative_step < 0.1)) return "jacobian_check.relative_step: must be in (0, 0.1)";
  if (!(check_floor >= 0.0)) return "jacobian_check.floor: must be >= 0";
  if (!(check_tolerance > 0.0)) return "jacobian_check.tolerance: must be > 0";
  if (!(equilibrium_tolerance > 0.0)) return "equilibrium_tolerance: must be > 0";
  for (const auto& output : outputs) {
    if (output.name.empty()) return "outputs: an output has no name";
    if (output.terms.empty()) return "outputs." + output.name + ": no terms";
  }
  return "";
}

std::vector<std::string> LongitudinalStates(const SignalLayout& coordinates) {
  std::vector<std::string> names;
  for (const char* name : {"u", "w", "q", "theta", "Omega", "a1", "a1_fb"}) {
    if (coordinates.Find(name) >= 0) names.push_back(name);
  }
  return names;
}

std::vector<std::string> LongitudinalInputs(const SignalLayout& inputs) {
  std::vector<std::string> names;
  for (const char* name : {"U_pcyc", "U_col", "U_thr"}) {
    if (inputs.Find(name) >= 0) names.push_back(name);
  }
  return names;
}

Eigen::VectorXd ReductionMap::ReduceVector(const Eigen::VectorXd& full) const {
  Eigen::VectorXd reduced(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) reduced[i] = full[kept[i]];
  if (!residualized.empty()) {
    Eigen::VectorXd fast(residualized.size());
    for (std::size_t i = 0; i < residualized.size(); ++i) fast[i] = full[residualized[i]];
    reduced += residual_gain * fast;
  }
  return reduced;
}

std::pair<Eigen::MatrixXd, SignalLayout> OutputMatrix(const SignalLayout& states,
                                                      const std::vector<OutputSpec>& outputs) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(outputs.size(), states.size());
  std::vector<SignalInfo> signals;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const OutputSpec& output = outputs[k];
    std::string description;
    for (const auto& [name, weight] : output.terms) {
      const int index = states.Find(name);
      if (index < 0) {
        std::string known;
        for (const auto& state : states.Names()) known += (known.empty() ? "" : ", ") + state;
        throw InputError("", 0, "linearize.outputs." + output.name,
                         "no state '" + name + "' in the reduced model (states: " + known + ")");
      }
      C(k, index) += weight;
      std::ostringstream term;
      term << (description.empty() ? "" : " + ") << weight << " " << name;
      description += term.str();
    }
    std::string unit = output.unit;
    if (unit.empty()) unit = output.terms.size() == 1 ? states[states.Find(output.terms[0].first)].unit : "mixed";
    signals.push_back({output.name, unit, description});
  }
  return {C, SignalLayout(std::move(signals))};
}

namespace {

/// The state of the reduction between the stages of Linearize, in coordinate indices unless noted.
struct Reduction {
  std::set<int> dropped;          ///< position / fuel coordinates left out
  std::vector<int> kept;          ///< the others, ascending
  std::vector<int> fast;          ///< kept coordinates eliminated as quasi-steady
  std::vector<int> slow;          ///< kept minus fast
  std::vector<int> all_inputs;    ///< 0 .. m - 1
  Eigen::MatrixXd A_r, B_r;       ///< the dynamics of `slow` after the elimination
  Eigen::MatrixXd residual_gain;  ///< slow x fast: d(slow_dot) = ... + gain * (fast terms)
  std::vector<int> chosen;        ///< the subset of states, as positions in `slow`
  std::vector<int> input_index;   ///< the subset of inputs
};

/// The rows i < n not in `dropped`, ascending.
std::vector<int> Complement(int n, const std::set<int>& dropped) {
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (!dropped.count(i)) rows.push_back(i);
  }
  return rows;
}

/// Sets result->xi0 from x0 and records the Euler substitution; false (termination gimbal_lock)
/// when theta makes the Euler coordinates singular.
bool SetOperatingPoint(const Coordinates& coordinates, const Eigen::VectorXd& x0, bool euler_requested,
                       LinearizeResult* result) {
  LinearizeSummary& summary = result->summary;
  const SignalLayout& names = coordinates.layout();
  result->xi0 = coordinates.FromPlantState(x0);
  if (coordinates.euler()) {
    summary.reductions.push_back({{"kind", "euler_attitude"},
                                  {"replaced", {"e0", "e1", "e2", "e3"}},
                                  {"by", {"phi", "theta", "psi"}},
                                  {"convention", "ZYX Euler angles, body to NED"}});
    const double theta = result->xi0[names.IndexOf("theta")];
    if (std::abs(std::cos(theta)) < 1e-6) {
      summary.termination = "gimbal_lock";
      summary.message = "theta is within 1e-6 of +-90 deg: Euler coordinates are singular";
      return false;
    }
  } else if (euler_requested) {
    summary.reductions.push_back(
        {{"kind", "euler_attitude"}, {"applied", false}, {"reason", "the plant has no e0..e3 and p, q, r states"}});
  }
  return true;
}

/// The Jet Jacobian at the operating point (also stored in result->A_full, B_full, xi_dot0),
/// checked against central differences and the attitude kinematics; a failed check sets the
/// termination but the reduction goes on.
PlantJacobian ExactJacobianAndCheck(const model::Plant& plant, const Coordinates& coordinates,
                                    const Eigen::VectorXd& u0, const LinearizeOptions& options,
                                    LinearizeResult* result) {
  LinearizeSummary& summary = result->summary;
  const SignalLayout& names = coordinates.layout();
  const int n = coordinates.size();
  const int m = plant.num_inputs();
  auto start = std::chrono::steady_clock::now();
  PlantJacobian exact = JetJacobian(plant, coordinates, result->xi0, u0);
  summary.time_jacobian_s = SecondsSince(start);
  result->A_full = exact.A;
  result->B_full = exact.B;
  result->xi_dot0 = exact.xi_dot;
  start = std::chrono::steady_clock::now();
  const PlantJacobian fd = CentralDifferenceJacobian(plant, coordinates, result->xi0, u0, options.fd_relative_step);
  Eigen::MatrixXd J(n, n + m), Jfd(n, n + m);
  J << exact.A, exact.B;
  Jfd << fd.A, fd.B;
  Eigen::VectorXd column_scale(n + m);
  column_scale << result->xi0, u0;
  column_scale = column_scale.cwiseAbs().cwiseMax(1.0);
  summary.jacobian_check = CompareJacobians(J, Jfd, options.check_floor, options.check_tolerance, column_scale);
  summary.time_check_s = SecondsSince(start);
  if (coordinates.euler()) {
    Eigen::VectorXd xdot(plant.num_states());
    const Eigen::VectorXd x_unit = coordinates.ToPlantState(result->xi0);
    plant.Derivatives(x_unit.data(), u0.data(), xdot.data());
    summary.attitude_kinematics_mismatch = coordinates.AttitudeKinematicsMismatch(x_unit, xdot);
  } else {
    summary.attitude_kinematics_mismatch = std::numeric_limits<double>::quiet_NaN();
  }
  if (!J.allFinite()) {
    summary.termination = "nonfinite_jacobian";
    summary.message = "the Jet Jacobian has NaN or infinite entries";
  } else if (!(summary.jacobian_check.max_rel_err <= options.check_tolerance)) {
    const auto& w = summary.jacobian_check.worst;
    std::ostringstream message;
    const std::string column = w.col < n ? names[w.col].name : plant.inputs()[w.col - n].name;
    message << "Jet and central-difference Jacobians differ: rel err " << summary.jacobian_check.max_rel_err
            << " > " << options.check_tolerance << " at d(" << names[w.row].name << "_dot)/d(" << column
            << "): " << w.exact << " vs " << w.finite_difference
            << " (a kink such as |u| at 0 gives one side by Jet, the mean by differences)";
    summary.termination = "jacobian_check_failed";
    summary.message = message.str();
  }
  return exact;
}

/// The summary entry for one drop candidate j (coordinate index) under `policy`.
nlohmann::json DropEntry(const Eigen::MatrixXd& A, const SignalLayout& names, const std::vector<int>& kept,
                         const std::set<int>& dropped, int j, const std::string& policy, double decoupling_tol) {
  const auto [coupling, row] = ColumnCoupling(A, kept, j);
  nlohmann::json entry = {{"kind", dropped.count(j) ? "drop" : "keep"},
                          {"state", names[j].name},
                          {"policy", policy},
                          {"max_abs_coupling_into_kept", coupling},
                          {"decoupling_tol", decoupling_tol}};
  if (row >= 0) entry["strongest_row"] = names[row].name;
  if (!dropped.count(j)) {
    entry["reason"] = names[j].name == "z" ? "feeds back (ground effect): column is not zero in the kept dynamics"
                                           : "feeds back: column is not zero in the kept dynamics";
  } else if (coupling > decoupling_tol) {
    entry["reason"] = names[j].name == "lambda_f"
                          ? "frozen as a slow parameter (fuel burns over minutes); the coupling is neglected"
                          : "dropped by request; the coupling is neglected";
  } else {
    entry["reason"] = "does not feed back (zero column in the kept dynamics)";
  }
  return entry;
}

/// Fills reduction->dropped and ->kept: the position states x, y, z and the fuel state
/// lambda_f under their policies, one summary entry per candidate.
void DropPositionAndFuel(const Eigen::MatrixXd& A, const SignalLayout& names, const ReduceOptions& reduce,
                         Reduction* reduction, LinearizeSummary* summary) {
  const int n = static_cast<int>(names.size());
  // The position is the triple x, y, z; a lone state that only shares a name with one of them
  // (a linear plant's output y) is the plant's own and stays.
  std::vector<int> candidates;
  std::vector<std::string> policies;
  const bool has_position = names.Find("x") >= 0 && names.Find("y") >= 0 && names.Find("z") >= 0;
  for (const char* name : {"x", "y", "z"}) {
    if (has_position && reduce.position != "keep") {
      candidates.push_back(names.Find(name));
      policies.push_back(reduce.position);
    }
  }
  if (const int index = names.Find("lambda_f"); index >= 0 && reduce.fuel != "keep") {
    candidates.push_back(index);
    policies.push_back(reduce.fuel);
  }
  std::set<int>& dropped = reduction->dropped;
  dropped = std::set<int>(candidates.begin(), candidates.end());
  // Fixed point: a candidate under "auto" stays dropped only while its column is zero in every
  // kept row (undropping one may expose another's coupling through the new kept row).
  for (bool changed = true; changed;) {
    changed = false;
    const std::vector<int> kept_rows = Complement(n, dropped);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const int j = candidates[k];
      if (policies[k] != "auto" || !dropped.count(j)) continue;
      if (ColumnCoupling(A, kept_rows, j).first > reduce.decoupling_tol) {
        dropped.erase(j);
        changed = true;
      }
    }
  }
  reduction->kept = Complement(n, dropped);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    summary->reductions.push_back(
        DropEntry(A, names, reduction->kept, dropped, candidates[k], policies[k], reduce.decoupling_tol));
  }
}

/// Splits the kept states into reduction->fast (reduce.residualize) and ->slow and fills A_r,
/// B_r and residual_gain by the quasi-steady elimination of the fast ones; false (termination
/// residualize_singular) when their A_FF is singular.
bool Residualize(const PlantJacobian& exact, const SignalLayout& names, const ReduceOptions& reduce, int m,
                 Reduction* reduction, LinearizeSummary* summary) {
  std::vector<int>& fast = reduction->fast;
  std::vector<int>& slow = reduction->slow;
  for (const auto& name : reduce.residualize) {
    const int index = names.Find(name);
    if (index < 0 || reduction->dropped.count(index)) {
      throw InputError("", 0, "linearize.reduce.residualize", "no state '" + name + "' left to eliminate");
    }
    fast.push_back(index);
  }
  for (int i : reduction->kept) {
    if (std::find(fast.begin(), fast.end(), i) == fast.end()) slow.push_back(i);
  }
  reduction->A_r = Select(exact.A, slow, slow);
  std::vector<int>& all_inputs = reduction->all_inputs;
  all_inputs.resize(m);
  for (int j = 0; j < m; ++j) all_inputs[j] = j;
  reduction->B_r = Select(exact.B, slow, all_inputs);
  if (!fast.empty()) {
    const Eigen::MatrixXd A_ff = Select(exact.A, fast, fast);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(A_ff);
    const double rcond = lu.rcond();
    nlohmann::json entry = {{"kind", "residualize"}, {"states", reduce.residualize}, {"A_FF_rcond", rcond}};
    if (!(rcond > 1e-12)) {
      summary->termination = "residualize_singular";
      summary->message = "A_FF of the states to eliminate is singular (rcond " + std::to_string(rcond) + ")";
      summary->reductions.push_back(entry);
      return false;
    }
    reduction->residual_gain = -Select(exact.A, slow, fast) * lu.inverse();
    reduction->A_r += reduction->residual_gain * Select(exact.A, fast, slow);
    reduction->B_r += reduction->residual_gain * Select(exact.B, fast, all_inputs);
    summary->reductions.push_back(entry);
  }
  return true;
}

/// Fills reduction->chosen and ->input_index from the requested state and input subsets (or
/// the longitudinal ones), with a summary entry for the coupling the subset neglects.
void SelectSubsets(const model::Plant& plant, const SignalLayout& names, const ReduceOptions& reduce,
                   Reduction* reduction, LinearizeSummary* summary) {
  const std::vector<int>& slow = reduction->slow;
  std::vector<int>& chosen = reduction->chosen;
  std::vector<int>& input_index = reduction->input_index;
  std::vector<std::string> subset_states = reduce.subset_states;
  std::vector<std::string> subset_inputs = reduce.subset_inputs;
  if (reduce.longitudinal) {
    subset_states.clear();
    for (const auto& name : LongitudinalStates(names)) {
      if (std::find(slow.begin(), slow.end(), names.IndexOf(name)) != slow.end()) subset_states.push_back(name);
    }
    subset_inputs = LongitudinalInputs(plant.inputs());
  }
  if (subset_states.empty()) {
    for (std::size_t i = 0; i < slow.size(); ++i) chosen.push_back(static_cast<int>(i));
  } else {
    for (const auto& name : subset_states) {
      const int index = names.Find(name);
      const auto where = std::find(slow.begin(), slow.end(), index);
      if (index < 0 || where == slow.end()) {
        throw InputError("", 0, "linearize.reduce.subset", "no state '" + name + "' left to select");
      }
      chosen.push_back(static_cast<int>(where - slow.begin()));
    }
  }
  if (subset_inputs.empty()) {
    input_index = reduction->all_inputs;
  } else {
    for (const auto& name : subset_inputs) {
      const int index = plant.inputs().Find(name);
      if (index < 0) throw InputError("", 0, "linearize.reduce.subset", "no input '" + name + "'");
      input_index.push_back(index);
    }
  }
  if (!subset_states.empty() || !subset_inputs.empty()) {
    std::vector<int> others;
    for (std::size_t i = 0; i < slow.size(); ++i) {
      if (std::find(chosen.begin(), chosen.end(), static_cast<int>(i)) == chosen.end()) others.push_back(i);
    }
    const double neglected = others.empty() ? 0.0 : Select(reduction->A_r, chosen, others).cwiseAbs().maxCoeff();
    std::vector<std::string> state_names, input_names;
    for (int i : chosen) state_names.push_back(names[slow[i]].name);
    for (int j : input_index) input_names.push_back(plant.inputs()[j].name);
    summary->reductions.push_back({{"kind", "subset"},
                                   {"states", state_names},
                                   {"inputs", input_names},
                                   {"max_abs_neglected_coupling", neglected},
                                   {"note", "unselected states are frozen at the operating point"}});
  }
}

/// Fills result->model's A, B, states, inputs and operating point and result->map from the
/// chosen subset of the reduction.
void FillModelAndMap(const model::Plant& plant, const SignalLayout& names, const Eigen::VectorXd& u0,
                     const Reduction& reduction, LinearizeResult* result) {
  const std::vector<int>& chosen = reduction.chosen;
  const std::vector<int>& input_index = reduction.input_index;
  std::vector<int> model_states;  // coordinate indices
  for (int i : chosen) model_states.push_back(reduction.slow[i]);
  LinearModel& model = result->model;
  model.A = Select(reduction.A_r, chosen, chosen);
  model.B = Select(reduction.B_r, chosen, input_index);
  model.states = names.Subset(model_states);
  model.inputs = plant.inputs().Subset(input_index);
  model.x0.resize(model_states.size());
  for (std::size_t i = 0; i < model_states.size(); ++i) model.x0[i] = result->xi0[model_states[i]];
  model.u0.resize(input_index.size());
  for (std::size_t j = 0; j < input_index.size(); ++j) model.u0[j] = u0[input_index[j]];
  result->map.kept = model_states;
  result->map.residualized = reduction.fast;
  result->map.inputs = input_index;
  if (!reduction.fast.empty()) {
    std::vector<int> all_fast(reduction.fast.size());
    for (std::size_t k = 0; k < reduction.fast.size(); ++k) all_fast[k] = static_cast<int>(k);
    result->map.residual_gain = Select(reduction.residual_gain, chosen, all_fast);
  }
}

/// Fills model->C, D and outputs: the requested outputs, or by default the plant's output
/// states present in the model (the quaternion's as phi, theta, psi in Euler coordinates).
void AddOutputs(const model::Plant& plant, const Coordinates& coordinates, const std::vector<OutputSpec>& requested,
                LinearModel* model) {
  std::vector<OutputSpec> outputs = requested;
  if (outputs.empty()) {
    std::set<std::string> added;
    for (int index : plant.output_state_indices()) {
      std::vector<std::string> candidates_out;
      const std::string& state = plant.states()[index].name;
      if (coordinates.euler() && (state == "e0" || state == "e1" || state == "e2" || state == "e3")) {
        candidates_out = {"phi", "theta", "psi"};
      } else {
        candidates_out = {state};
      }
      for (const auto& name : candidates_out) {
        if (model->states.Find(name) >= 0 && !added.count(name)) {
          outputs.push_back({name, {{name, 1.0}}, ""});
          added.insert(name);
        }
      }
    }
  }
  std::tie(model->C, model->outputs) = OutputMatrix(model->states, outputs);
  model->D = Eigen::MatrixXd::Zero(model->C.rows(), model->B.cols());
}

/// Checks controllability / observability (and removes the non-minimal part on request), then
/// fills the model's sorted and unstable eigenvalues.
void CheckRealizationAndEigenvalues(const ReduceOptions& reduce, LinearizeResult* result) {
  LinearizeSummary& summary = result->summary;
  LinearModel& model = result->model;
  if (reduce.minimal != "off" && model.num_states() > 0) {
    summary.realization = CheckRealization(model, reduce.minimal_tol, reduce.balance);
    if (reduce.minimal == "remove" && summary.realization.minimal_order < model.num_states()) {
      summary.reductions.push_back({{"kind", "minimal_realization"},
                                    {"from_order", model.num_states()},
                                    {"to_order", summary.realization.minimal_order},
                                    {"tol", reduce.minimal_tol},
                                    {"balanced", reduce.balance}});
      model = MinimalRealization(model, reduce.minimal_tol, reduce.balance);
      result->map.renamed = true;
    }
  }
  summary.eigenvalues = SortedEigenvalues(model.A);
  for (const auto& value : summary.eigenvalues) {
    if (value.real() > 1e-8 * std::max(1.0, std::abs(value))) summary.unstable_eigenvalues.push_back(value);
  }
}

}  // namespace

LinearizeResult Linearize(const model::Plant& plant, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0,
                          const LinearizeOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw InputError("", 0, "linearize." + problem.substr(0, problem.find(':')), problem);
  }
  HELIADAPT_CHECK(x0.size() == plant.num_states() && u0.size() == plant.num_inputs(),
                  "operating point has the wrong size");
  const ReduceOptions& reduce = options.reduce;
  LinearizeResult result;
  LinearizeSummary& summary = result.summary;
  const Coordinates coordinates(plant.states(), reduce.euler);
  result.coordinates = coordinates.layout();
  const SignalLayout& names = coordinates.layout();

  if (!SetOperatingPoint(coordinates, x0, reduce.euler, &result)) return result;
  const PlantJacobian exact = ExactJacobianAndCheck(plant, coordinates, u0, options, &result);

  const auto start = std::chrono::steady_clock::now();
  Reduction reduction;
  DropPositionAndFuel(exact.A, names, reduce, &reduction, &summary);
  CheckEquilibrium(exact, reduction.kept, names, reduce.decoupling_tol, options.equilibrium_tolerance, &summary);
  if (!Residualize(exact, names, reduce, plant.num_inputs(), &reduction, &summary)) return result;
  SelectSubsets(plant, names, reduce, &reduction, &summary);
  FillModelAndMap(plant, names, u0, reduction, &result);
  AddOutputs(plant, coordinates, options.outputs, &result.model);
  CheckRealizationAndEigenvalues(reduce, &result);
  summary.time_reduce_s = SecondsSince(start);
  return result;
}

std::string LinearizeSummary::BriefReport() const {
  std::ostringstream out;
  out << "linearize: " << termination;
  if (!message.empty()) out << " (" << message << ")";
  out << "; jacobian check max rel err " << jacobian_check.max_rel_err;
  if (realization.n > 0) {
    out << "; order " << realization.n << ", controllable " << realization.controllable_order << ", observable "
        << realization.observable_order << ", minimal " << realization.minimal_order;
  }
  out << "; " << (time_jacobian_s + time_check_s + time_reduce_s) * 1e3 << " ms";
  if (!unstable_eigenvalues.empty()) {
    out << "\nopen-loop unstable: " << unstable_eigenvalues.size() << " eigenvalue"
        << (unstable_eigenvalues.size() > 1 ? "s" : "") << " with Re > 0:";
    for (const auto& value : unstable_eigenvalues) {
      out << " " << value.real();
      if (value.imag() != 0.0) out << (value.imag() > 0 ? "+" : "") << value.imag() << "i";
    }
  }
  for (const std::string& warning : warnings) out << "\nwarning: " << warning;
  return out.str();
}

LinearizeOptions ReadLinearizeOptions(const ConfigNode& node) {
  LinearizeOptions options;
  if (auto reduce = node.OptionalChild("reduce")) {
    ReduceOptions& r = options.reduce;
    r.euler = reduce->GetChoice("attitude", {"euler", "quaternion"}, "euler") == "euler";
    r.position = reduce->GetChoice("position", {"auto", "drop", "keep"}, "auto");
    r.fuel = reduce->GetChoice("fuel", {"freeze", "auto", "keep"}, "freeze");
    r.decoupling_tol = reduce->GetInRange("decoupling_tol", r.decoupling_tol, 0.0, 1.0, "a tolerance in [0, 1]");
    if (auto residualize = reduce->OptionalChild("residualize")) {
      for (const auto& element : residualize->Elements()) r.residualize.push_back(element.As<std::string>());
    }
    if (auto subset = reduce->OptionalChild("subset")) {
      if (subset->IsScalar()) {
        const std::string preset = subset->As<std::string>();
        if (preset == "longitudinal") {
          r.longitudinal = true;
        } else if (preset != "all") {
          throw reduce->Error("subset", "expected all, longitudinal or {states: [...], inputs: [...]}");
        }
      } else {
        if (auto states = subset->OptionalChild("states")) {
          for (const auto& element : states->Elements()) r.subset_states.push_back(element.As<std::string>());
        }
        if (auto inputs = subset->OptionalChild("inputs")) {
          for (const auto& element : inputs->Elements()) r.subset_inputs.push_back(element.As<std::string>());
        }
      }
    }
    if (auto minimal = reduce->OptionalChild("minimal")) {
      r.minimal = minimal->GetChoice("mode", {"off", "check", "remove"}, "check");
      r.minimal_tol = minimal->GetInRange("tol", r.minimal_tol, -1.0, 0.1, "a TB01PD tolerance below 0.1");
      r.balance = minimal->Get<bool>("balance", true);
    }
  }
  if (auto outputs = node.OptionalChild("outputs")) {
    for (const auto& element : outputs->Elements()) {
      OutputSpec spec;
      if (element.IsScalar()) {
        spec.name = element.As<std::string>();
        spec.terms = {{spec.name, 1.0}};
      } else {
        spec.name = element.Get<std::string>("name");
        const ConfigNode terms = element.Child("terms");
        for (const auto& key : terms.Keys()) spec.terms.push_back({key, terms.Get<double>(key)});
        spec.unit = element.Get<std::string>("unit", "");
        if (spec.terms.empty()) throw element.Error("terms", "an output needs at least one term");
      }
      options.outputs.push_back(spec);
    }
  }
  if (auto check = node.OptionalChild("jacobian_check")) {
    options.fd_relative_step =
        check->GetInRange("relative_step", options.fd_relative_step, 1e-12, 0.1, "a relative step in [1e-12, 0.1]");
    options.check_floor = check->GetInRange("floor", options.check_floor, 0.0, 1.0, "a floor in [0, 1]");
    options.check_tolerance =
        check->GetInRange("tolerance", options.check_tolerance, 1e-16, 1e3, "a tolerance in [1e-16, 1e3]");
  }
  options.equilibrium_tolerance = node.GetInRange("equilibrium_tolerance", options.equilibrium_tolerance, 1e-16, 1e6,
                                                  "a rate in [1e-16, 1e6], SI per row");
  return options;
}

namespace {

// The largest magnitude an explicit operating point may give a signal of this SI unit: beyond
// it no model here means anything (200 m/s is faster than any rotorcraft, 1e4 rad/s is
// 95,000 rpm), and a value typed with the wrong exponent would otherwise reach the model.
double OperatingPointMagnitude(const std::string& unit) {
  if (unit == "m/s") return 200.0;
  if (unit == "rad/s") return 1e4;
  if (unit == "rad") return 1e3;
  if (unit == "m") return 1e7;
  return 1e6;
}

std::string FormatValue(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

double ReadPointState(const ConfigNode& state, const std::string& key, const std::string& unit) {
  const double value = state.Get<double>(key);
  const double bound = OperatingPointMagnitude(unit);
  if (!(std::abs(value) <= bound)) {
    throw state.Error(key, "value " + FormatValue(value) + " " + unit + " is out of range: expected -" +
                               FormatValue(bound) + " to " + FormatValue(bound) + " " + unit +
                               " (a state the model can be at)");
  }
  return value;
}

// An input of the point must lie within the plant's input limits (or, where a limit is
// infinite, within the magnitude of its unit).
double ReadPointInput(const ConfigNode& input, const std::string& key, const model::Plant& plant, int index) {
  const double value = input.Get<double>(key);
  const std::string& unit = plant.inputs()[static_cast<std::size_t>(index)].unit;
  const double bound = OperatingPointMagnitude(unit);
  const double lo = std::max(plant.InputLowerBounds()[index], -bound);
  const double hi = std::min(plant.InputUpperBounds()[index], bound);
  if (!(value >= lo && value <= hi)) {
    throw input.Error(key, "value " + FormatValue(value) + " " + unit + " is out of range: expected " +
                               FormatValue(lo) + " to " + FormatValue(hi) + " " + unit + " (the input's limits)");
  }
  return value;
}

}  // namespace

std::pair<Eigen::VectorXd, Eigen::VectorXd> ReadOperatingPoint(const ConfigNode& node, const model::Plant& plant) {
  Eigen::VectorXd x0 = plant.NominalState();
  Eigen::VectorXd u0 = plant.NominalInput();
  if (auto state = node.OptionalChild("state")) {
    const Coordinates euler(plant.states(), true);
    bool has_euler = false;
    Eigen::Vector3d angles = Eigen::Vector3d::Zero();
    if (euler.euler()) angles = euler.FromPlantState(x0).segment<3>(euler.layout().IndexOf("phi"));
    for (const auto& key : state->Keys()) {
      if (const int index = plant.states().Find(key); index >= 0) {
        x0[index] = ReadPointState(*state, key, plant.states()[static_cast<std::size_t>(index)].unit);
      } else if (euler.euler() && (key == "phi" || key == "theta" || key == "psi")) {
        angles[key == "phi" ? 0 : key == "theta" ? 1 : 2] = ReadPointState(*state, key, "rad");
        has_euler = true;
      } else {
        throw state->Error(key, "no state named '" + key + "'");
      }
    }
    if (has_euler) {
      const int e0 = plant.states().IndexOf("e0");
      model::EulerToQuaternion(angles[0], angles[1], angles[2], x0.data() + e0);
    }
  }
  if (auto input = node.OptionalChild("input")) {
    for (const auto& key : input->Keys()) {
      const int index = plant.inputs().Find(key);
      if (index < 0) throw input->Error(key, "no input named '" + key + "'");
      u0[index] = ReadPointInput(*input, key, plant, index);
    }
  }
  return {x0, u0};
}

nlohmann::json LinearizeResultToJson(const LinearizeResult& result, const model::Plant& plant,
                                     const Eigen::VectorXd& x0, const Eigen::VectorXd& u0) {
  const LinearModel& model = result.model;
  const LinearizeSummary& summary = result.summary;
  nlohmann::json j;
  j["A"] = MatrixToJson(model.A);
  j["B"] = MatrixToJson(model.B);
  j["C"] = MatrixToJson(model.C);
  j["D"] = MatrixToJson(model.D);
  j["state_names"] = model.states.Names();
  j["input_names"] = model.inputs.Names();
  j["output_names"] = model.outputs.Names();
  j["states"] = model.states.ToJson();
  j["inputs"] = model.inputs.ToJson();
  j["outputs"] = model.outputs.ToJson();
  j["eigenvalues"] = ComplexListToJson(summary.eigenvalues);
  j["jacobian_check_max_rel_err"] = summary.jacobian_check.max_rel_err;
  std::vector<std::string> columns = result.coordinates.Names();
  for (const auto& name : plant.inputs().Names()) columns.push_back(name);
  j["jacobian_check"] = summary.jacobian_check.ToJson(result.coordinates.Names(), columns);
  j["attitude_kinematics_mismatch"] = summary.attitude_kinematics_mismatch;
  nlohmann::json op;
  const auto state_names = plant.states().Names();
  const auto input_names = plant.inputs().Names();
  for (std::size_t i = 0; i < state_names.size(); ++i) op["state"][state_names[i]] = x0[i];
  for (std::size_t i = 0; i < input_names.size(); ++i) op["input"][input_names[i]] = u0[i];
  const auto coordinate_names = result.coordinates.Names();
  for (std::size_t i = 0; i < coordinate_names.size() && i < static_cast<std::size_t>(result.xi0.size()); ++i) {
    op["coordinates"][coordinate_names[i]] = result.xi0[i];
    if (i < static_cast<std::size_t>(result.xi_dot0.size())) op["coordinate_rates"][coordinate_names[i]] = result.xi_dot0[i];
  }
  if (result.xi_dot0.size() > 0) op["max_abs_coordinate_rate"] = result.xi_dot0.cwiseAbs().maxCoeff();
  j["operating_point"] = op;
  j["reductions"] = summary.reductions;
  if (summary.realization.n > 0) j["realization"] = summary.realization.ToJson();
  j["summary"] = {{"termination", summary.termination},
                  {"message", summary.message},
                  {"equilibrium_residual", summary.equilibrium_residual},
                  {"equilibrium_worst_row", summary.equilibrium_worst_row},
                  {"unstable_eigenvalues", ComplexListToJson(summary.unstable_eigenvalues)},
                  {"warnings", summary.warnings},
                  {"time_jacobian_s", summary.time_jacobian_s},
                  {"time_check_s", summary.time_check_s},
                  {"time_reduce_s", summary.time_reduce_s},
                  {"brief", summary.BriefReport()}};
  return j;
}

}  // namespace heliadapt::linearize
