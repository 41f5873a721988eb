// The two-stage trim solve (paper III.B.1).
//
// Stage 1 uses NLopt's bounded derivative-free simplex methods (Sbplx, Nelder-Mead) rather than
// a hand-written simplex: they handle bounds and restarts and are what the paper's "simplex
// search" means. Stage 2 uses Ceres' Levenberg-Marquardt with bound constraints; the Jacobian
// is exact, computed by seeding model::Jet ourselves (the Plant interface fixes the Jet type,
// so Ceres' AutoDiffCostFunction, which picks its own Jet size, cannot call it).
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <sstream>

#include "core/error.h"
#include "trim/internal.h"
#include "trim/trim.h"

namespace heliadapt::trim {
namespace {

using Clock = std::chrono::steady_clock;
using internal::Layout;
using internal::VariableSlot;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string UnitSuffix(const std::string& unit) {
  return unit.empty() || unit == "1" ? "" : " " + unit;
}

// Everything one solve needs, evaluated on double.
struct Problem {
  const model::Plant& plant;
  const Maneuver& maneuver;
  Layout layout;
  std::vector<double> sqrt_weights;  // per constrained row
  std::vector<int> row_of_residual;  // constrained residual k -> maneuver row
  Eigen::VectorXd x, u, xdot;        // double scratch (fixed entries of x, u set once)
  std::vector<double> values;        // all maneuver variables
  int num_residuals = 0;

  Problem(const model::Plant& p, const Maneuver& m)
      : plant(p), maneuver(m), layout(internal::ResolveLayout(p, m)) {
    for (std::size_t i = 0; i < m.rows.size(); ++i) {
      if (!m.rows[i].constrained) continue;
      sqrt_weights.push_back(std::sqrt(m.rows[i].weight));
      row_of_residual.push_back(static_cast<int>(i));
    }
    num_residuals = static_cast<int>(row_of_residual.size());
    x = p.NominalState();
    u = p.NominalInput();
    xdot.resize(p.num_states());
  }

  // Unweighted residual of the constrained rows at `values`.
  void Residual(const std::vector<double>& v, double* residual, bool weighted) {
    internal::EvaluateResidual(plant, maneuver, layout, v.data(), x.data(), u.data(), xdot.data(),
                               residual, weighted, sqrt_weights);
  }
  double MaxAbsResidual(const std::vector<double>& v, int* worst) {
    std::vector<double> r(static_cast<std::size_t>(num_residuals));
    Residual(v, r.data(), false);
    double max_abs = 0.0;
    if (worst) *worst = -1;
    for (int k = 0; k < num_residuals; ++k) {
      const double a = std::abs(r[static_cast<std::size_t>(k)]);
      if (!(a <= max_abs)) {  // also catches NaN
        max_abs = std::isnan(a) ? std::numeric_limits<double>::infinity() : a;
        if (worst) *worst = k;
        if (std::isnan(a)) break;
      }
    }
    return max_abs;
  }
};

// Stage 2 cost: one parameter block (the free unknowns), the weighted constrained rows.
class TrimCost final : public ceres::CostFunction {
 public:
  TrimCost(Problem& problem, std::vector<int> free) : problem_(problem), free_(std::move(free)) {
    set_num_residuals(problem.num_residuals);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(free_.size()));
    const std::size_t n = problem.maneuver.variables.size();
    jet_values_.resize(n);
    jet_x_.resize(static_cast<std::size_t>(problem.plant.num_states()));
    jet_u_.resize(static_cast<std::size_t>(problem.plant.num_inputs()));
    jet_xdot_.resize(static_cast<std::size_t>(problem.plant.num_states()));
    jet_residual_.resize(static_cast<std::size_t>(problem.num_residuals));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    std::vector<double>& values = problem_.values;
    for (std::size_t k = 0; k < free_.size(); ++k)
      values[static_cast<std::size_t>(free_[k])] = parameters[0][k];
    if (jacobians == nullptr || jacobians[0] == nullptr) {
      problem_.Residual(values, residuals, true);
      return AllFinite(residuals);
    }
    for (std::size_t i = 0; i < values.size(); ++i) jet_values_[i] = model::Jet(values[i]);
    for (std::size_t k = 0; k < free_.size(); ++k)
      jet_values_[static_cast<std::size_t>(free_[k])].v[k] = 1.0;
    for (int i = 0; i < problem_.plant.num_states(); ++i)
      jet_x_[static_cast<std::size_t>(i)] = model::Jet(problem_.x[i]);
    for (int j = 0; j < problem_.plant.num_inputs(); ++j)
      jet_u_[static_cast<std::size_t>(j)] = model::Jet(problem_.u[j]);
    internal::EvaluateResidual(problem_.plant, problem_.maneuver, problem_.layout,
                               jet_values_.data(), jet_x_.data(), jet_u_.data(), jet_xdot_.data(),
                               jet_residual_.data(), true, problem_.sqrt_weights);
    const int n = static_cast<int>(free_.size());
    for (int r = 0; r < problem_.num_residuals; ++r) {
      const model::Jet& jet = jet_residual_[static_cast<std::size_t>(r)];
      residuals[r] = jet.a;
      for (int k = 0; k < n; ++k) jacobians[0][r * n + k] = jet.v[k];
    }
    return AllFinite(residuals);
  }

 private:
  bool AllFinite(const double* residuals) const {
    for (int r = 0; r < problem_.num_residuals; ++r) {
      if (!std::isfinite(residuals[r])) return false;
    }
    return true;
  }

  Problem& problem_;
  std::vector<int> free_;
  mutable std::vector<model::Jet> jet_values_, jet_x_, jet_u_, jet_xdot_, jet_residual_;
};

struct Stage1Data {
  Problem* problem;
  const std::vector<int>* free;
  std::vector<double> residual;
  int evaluations = 0;
};

double Stage1Objective(unsigned n, const double* z, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto* d = static_cast<Stage1Data*>(data);
  for (unsigned k = 0; k < n; ++k)
    d->problem->values[static_cast<std::size_t>((*d->free)[k])] = z[k];
  d->problem->Residual(d->problem->values, d->residual.data(), true);
  ++d->evaluations;
  double sum = 0.0;
  for (double r : d->residual) sum += r * r;
  return std::isfinite(sum) ? sum : 1e300;
}

std::string NloptResultName(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "objective below stage1_f_tol_abs";
    case nlopt::FTOL_REACHED:
      return "objective change below tolerance";
    case nlopt::XTOL_REACHED:
      return "step below tolerance";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation limit reached";
    case nlopt::MAXTIME_REACHED:
      return "time limit reached";
    case nlopt::ROUNDOFF_LIMITED:
      return "round-off limited";
    case nlopt::FORCED_STOP:
      return "forced stop";
    default:
      return "failure (" + std::to_string(static_cast<int>(result)) + ")";
  }
}

void RunStage1(Problem& problem, const TrimOptions& options, StageSummary& summary) {
  const auto start = Clock::now();
  const Maneuver& m = problem.maneuver;
  std::vector<int> free;
  for (std::size_t i = 0; i < m.variables.size(); ++i) {
    if (!m.variables[i].fixed && !m.variables[i].attitude) free.push_back(static_cast<int>(i));
  }
  summary.ran = true;
  if (free.empty() || problem.num_residuals == 0) {
    summary.termination = "nothing to search";
    summary.residual = problem.MaxAbsResidual(problem.values, nullptr);
    summary.seconds = SecondsSince(start);
    return;
  }
  const unsigned n = static_cast<unsigned>(free.size());
  nlopt::opt opt(
      options.simplex == SimplexAlgorithm::kSbplx ? nlopt::LN_SBPLX : nlopt::LN_NELDERMEAD, n);
  std::vector<double> lower(n), upper(n), z(n), step(n);
  for (unsigned k = 0; k < n; ++k) {
    const TrimVariable& v = m.variables[static_cast<std::size_t>(free[k])];
    lower[k] = v.lower;
    upper[k] = v.upper;
    z[k] = std::clamp(problem.values[static_cast<std::size_t>(free[k])], v.lower, v.upper);
    step[k] = std::min(options.stage1_initial_step * (v.upper - v.lower),
                       options.stage1_max_initial_step);
  }
  Stage1Data data{&problem, &free,
                  std::vector<double>(static_cast<std::size_t>(problem.num_residuals)), 0};
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(step);
  opt.set_min_objective(Stage1Objective, &data);
  opt.set_maxeval(options.stage1_max_evaluations);
  opt.set_ftol_rel(options.stage1_f_tol_rel);
  opt.set_xtol_rel(options.stage1_x_tol_rel);
  opt.set_stopval(options.stage1_f_tol_abs);
  double f = 0.0;
  try {
    summary.termination = NloptResultName(opt.optimize(z, f));
  } catch (const std::exception& error) {
    // NLopt reports round-off and other stops as exceptions; z holds the best point found.
    summary.termination = std::string("stopped: ") + error.what();
  }
  for (unsigned k = 0; k < n; ++k) problem.values[static_cast<std::size_t>(free[k])] = z[k];
  summary.iterations = data.evaluations;
  summary.residual = problem.MaxAbsResidual(problem.values, nullptr);
  summary.seconds = SecondsSince(start);
}

void RunStage2(Problem& problem, const TrimOptions& options, StageSummary& summary) {
  const auto start = Clock::now();
  const Maneuver& m = problem.maneuver;
  std::vector<int> free;
  for (std::size_t i = 0; i < m.variables.size(); ++i) {
    if (!m.variables[i].fixed) free.push_back(static_cast<int>(i));
  }
  summary.ran = true;
  HELIADAPT_CHECK(static_cast<int>(free.size()) <= model::kJetDimension,
                  "more trim unknowns than the Jet dimension");
  if (free.empty() || problem.num_residuals == 0) {
    summary.termination = "nothing to solve";
    summary.residual = problem.MaxAbsResidual(problem.values, nullptr);
    summary.seconds = SecondsSince(start);
    return;
  }
  std::vector<double> z(free.size());
  for (std::size_t k = 0; k < free.size(); ++k) {
    const TrimVariable& v = m.variables[static_cast<std::size_t>(free[k])];
    z[k] = std::clamp(problem.values[static_cast<std::size_t>(free[k])], v.lower, v.upper);
  }
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres_problem.AddResidualBlock(new TrimCost(problem, free), nullptr, z.data());
  for (std::size_t k = 0; k < free.size(); ++k) {
    const TrimVariable& v = m.variables[static_cast<std::size_t>(free[k])];
    if (v.lower > -1e29)
      ceres_problem.SetParameterLowerBound(z.data(), static_cast<int>(k), v.lower);
    if (v.upper < 1e29)
      ceres_problem.SetParameterUpperBound(z.data(), static_cast<int>(k), v.upper);
  }
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.stage2_max_iterations;
  solver_options.function_tolerance = options.stage2_function_tolerance;
  solver_options.gradient_tolerance = options.stage2_gradient_tolerance;
  solver_options.parameter_tolerance = options.stage2_parameter_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &ceres_problem, &ceres_summary);
  for (std::size_t k = 0; k < free.size(); ++k)
    problem.values[static_cast<std::size_t>(free[k])] = z[k];
  summary.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary.termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
  if (!ceres_summary.message.empty()) summary.termination += ": " + ceres_summary.message;
  summary.residual = problem.MaxAbsResidual(problem.values, nullptr);
  summary.seconds = SecondsSince(start);
}

}  // namespace

TrimResult SolveTrim(const model::Plant& plant, const Maneuver& maneuver,
                     const TrimOptions& options, const Eigen::VectorXd* warm_start_x,
                     const Eigen::VectorXd* warm_start_u) {
  const std::string invalid = options.Validate();
  HELIADAPT_CHECK(invalid.empty(), "invalid TrimOptions: " + invalid);
  Problem problem(plant, maneuver);
  const std::size_t n = maneuver.variables.size();
  problem.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) problem.values[i] = maneuver.variables[i].value;
  // Warm start: free unknowns from a neighbouring trim (held ones keep their commands).
  if (warm_start_x != nullptr) {
    HELIADAPT_CHECK(warm_start_x->size() == plant.num_states(), "warm start x of the wrong size");
    Eigen::Vector3d euler = Eigen::Vector3d::Zero();
    if (problem.layout.roles.rigid_body()) {
      double e[4];
      for (int k = 0; k < 4; ++k) e[k] = (*warm_start_x)[problem.layout.roles.quaternion[k]];
      model::QuaternionToEuler(e, euler.data());
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (maneuver.variables[i].fixed) continue;
      const VariableSlot& slot = problem.layout.variables[i];
      if (slot.kind == VariableSlot::kEuler) problem.values[i] = euler[slot.index];
      if (slot.kind == VariableSlot::kState) problem.values[i] = (*warm_start_x)[slot.index];
    }
  }
  if (warm_start_u != nullptr) {
    HELIADAPT_CHECK(warm_start_u->size() == plant.num_inputs(), "warm start u of the wrong size");
    for (std::size_t i = 0; i < n; ++i) {
      const VariableSlot& slot = problem.layout.variables[i];
      if (!maneuver.variables[i].fixed && slot.kind == VariableSlot::kInput) {
        problem.values[i] = (*warm_start_u)[slot.index];
      }
    }
  }

  TrimResult result;
  result.maneuver = maneuver.description;
  result.notes = maneuver.notes;
  if (options.stages != StageSelection::kStage2Only) RunStage1(problem, options, result.stage1);
  if (options.stages != StageSelection::kStage1Only) RunStage2(problem, options, result.stage2);

  int worst = -1;
  result.residual_inf = problem.MaxAbsResidual(problem.values, &worst);
  // MaxAbsResidual leaves x, u at the final point (quaternion included).
  result.x0 = problem.x;
  result.u0 = problem.u;
  plant.Derivatives(result.x0.data(), result.u0.data(), problem.xdot.data());
  result.xdot0 = problem.xdot;
  result.euler_rad = {problem.values[0], problem.values[1], problem.values[2]};
  if (problem.layout.roles.rigid_body()) {
    const auto& rates = problem.layout.roles.body_rates;
    double out[3];
    internal::EulerRates(problem.values[0], problem.values[1], result.x0[rates[0]],
                         result.x0[rates[1]], result.x0[rates[2]], out);
    result.euler_rate_rad_s = {out[0], out[1], out[2]};
  }
  std::string worst_unit;
  if (worst >= 0) {
    const ResidualRow& row = maneuver.rows[static_cast<std::size_t>(
        problem.row_of_residual[static_cast<std::size_t>(worst)])];
    result.worst_residual = row.name + "_dot";
    worst_unit = row.unit;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const TrimVariable& v = maneuver.variables[i];
    if (v.fixed) continue;
    const double range = v.upper - v.lower;
    const double margin = options.active_bound_fraction * (std::isfinite(range) ? range : 1.0);
    const double value = problem.values[i];
    if (value <= v.lower + margin) {
      result.active_bounds.push_back(v.name + " at lower bound " + FormatNumber(v.lower) +
                                     UnitSuffix(v.unit) + " (" + v.bound_source + ")");
    } else if (value >= v.upper - margin) {
      result.active_bounds.push_back(v.name + " at upper bound " + FormatNumber(v.upper) +
                                     UnitSuffix(v.unit) + " (" + v.bound_source + ")");
    }
  }
  result.ok = result.residual_inf <= options.residual_tolerance;
  if (!result.ok) {
    std::ostringstream message;
    message << "no trim for " << maneuver.description << ": the residual of "
            << result.worst_residual << " would not go to zero ("
            << FormatNumber(result.residual_inf) << UnitSuffix(worst_unit) << " > tolerance "
            << options.residual_tolerance << ")";
    if (result.active_bounds.empty()) {
      // No bound binds: the limit is physics at the held values (e.g. engine power at a held
      // throttle), an over-constrained maneuver, or a local minimum. Name the held inputs.
      std::string held;
      for (std::size_t i = 0; i < n; ++i) {
        if (maneuver.variables[i].fixed &&
            problem.layout.variables[i].kind == VariableSlot::kInput) {
          held += (held.empty() ? "" : ", ") + maneuver.variables[i].name + " = " +
                  FormatNumber(maneuver.variables[i].value) +
                  UnitSuffix(maneuver.variables[i].unit);
        }
      }
      message << "; no bound is active: limited by the plant at the held values"
              << (held.empty() ? "" : " (held inputs: " + held + ")")
              << ", or the maneuver over-constrains the plant, or a local minimum";
    } else {
      message << "; stopped by ";
      for (std::size_t k = 0; k < result.active_bounds.size(); ++k) {
        message << (k ? ", " : "") << result.active_bounds[k];
      }
    }
    result.message = message.str();
  }
  return result;
}

std::vector<TrimResult> SolveSchedule(const model::Plant& plant,
                                      const std::vector<Maneuver>& points,
                                      const TrimOptions& options) {
  std::vector<TrimResult> results;
  const TrimResult* previous = nullptr;
  for (const Maneuver& point : points) {
    if (previous != nullptr && previous->ok) {
      results.push_back(SolveTrim(plant, point, options, &previous->x0, &previous->u0));
    } else {
      results.push_back(SolveTrim(plant, point, options));
    }
    previous = &results.back();
  }
  return results;
}

std::vector<TrimResult> SolveTrimSetup(const model::Plant& plant, const TrimSetup& setup) {
  if (setup.schedule) return SolveSchedule(plant, setup.points, setup.options);
  std::vector<TrimResult> results;
  for (const Maneuver& point : setup.points)
    results.push_back(SolveTrim(plant, point, setup.options));
  return results;
}

StartStatistics CompareRandomStarts(const model::Plant& plant, const Maneuver& maneuver,
                                    const TrimOptions& options, const TrimResult& reference,
                                    int count, unsigned seed, double match_tol) {
  HELIADAPT_CHECK(reference.ok, "random-start comparison needs a reference trim");
  std::mt19937 generator(seed);
  StartStatistics stats;
  const internal::Layout layout = internal::ResolveLayout(plant, maneuver);
  auto matches = [&](const TrimResult& r) {
    if (!r.ok) return false;
    for (std::size_t i = 0; i < maneuver.variables.size(); ++i) {
      const TrimVariable& v = maneuver.variables[i];
      if (v.fixed) continue;
      const VariableSlot& slot = layout.variables[i];
      double a = 0.0, b = 0.0;
      if (slot.kind == VariableSlot::kEuler) {
        a = r.euler_rad[slot.index];
        b = reference.euler_rad[slot.index];
      } else if (slot.kind == VariableSlot::kState) {
        a = r.x0[slot.index];
        b = reference.x0[slot.index];
      } else {
        a = r.u0[slot.index];
        b = reference.u0[slot.index];
      }
      const double range = std::isfinite(v.upper - v.lower) ? v.upper - v.lower : 1.0;
      if (std::abs(a - b) > match_tol * std::max(range, 1.0)) return false;
    }
    return true;
  };
  TrimOptions stage2_only = options;
  stage2_only.stages = StageSelection::kStage2Only;
  TrimOptions both = options;
  both.stages = StageSelection::kBoth;
  for (int s = 0; s < count; ++s) {
    Maneuver start = maneuver;
    for (TrimVariable& v : start.variables) {
      if (v.fixed) continue;
      // The attitude X_a keeps its commanded value: that is the prior knowledge stage 1 uses.
      if (v.attitude) continue;
      std::uniform_real_distribution<double> uniform(v.lower, v.upper);
      v.value = uniform(generator);
    }
    ++stats.starts;
    const TrimResult alone = SolveTrim(plant, start, stage2_only);
    if (matches(alone)) {
      ++stats.stage2_only_found;
    } else if (alone.ok) {
      ++stats.stage2_only_other_trim;
    }
    const TrimResult two = SolveTrim(plant, start, both);
    if (matches(two)) {
      ++stats.both_stages_found;
    } else if (two.ok) {
      ++stats.both_stages_other_trim;
    }
  }
  return stats;
}

}  // namespace heliadapt::trim
