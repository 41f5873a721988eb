// Option validation and the human summary of a trim.
#include "trim/trim.h"

#include <cmath>
#include <sstream>

namespace heliadapt::trim {

std::string TrimOptions::Validate() const {
  if (stage1_max_evaluations < 1) return "stage1_max_evaluations must be at least 1";
  if (!(stage1_f_tol_rel >= 0.0)) return "stage1_f_tol_rel must be >= 0";
  if (!(stage1_f_tol_abs >= 0.0)) return "stage1_f_tol_abs must be >= 0";
  if (!(stage1_x_tol_rel >= 0.0)) return "stage1_x_tol_rel must be >= 0";
  if (!(stage1_initial_step > 0.0 && stage1_initial_step <= 1.0))
    return "stage1_initial_step must be in (0, 1]";
  if (!(stage1_max_initial_step > 0.0)) return "stage1_max_initial_step must be > 0";
  if (stage2_max_iterations < 1) return "stage2_max_iterations must be at least 1";
  if (!(stage2_function_tolerance >= 0.0)) return "stage2_function_tolerance must be >= 0";
  if (!(stage2_gradient_tolerance >= 0.0)) return "stage2_gradient_tolerance must be >= 0";
  if (!(stage2_parameter_tolerance >= 0.0)) return "stage2_parameter_tolerance must be >= 0";
  if (!(residual_tolerance > 0.0)) return "residual_tolerance must be > 0";
  if (!(active_bound_fraction >= 0.0 && active_bound_fraction < 0.5))
    return "active_bound_fraction must be in [0, 0.5)";
  return "";
}

std::string TrimResult::BriefReport() const {
  std::ostringstream out;
  out << (ok ? "trim found" : "TRIM FAILED") << ": " << maneuver << "\n";
  out << "  residual_inf " << residual_inf
      << (worst_residual.empty() ? "" : " (at " + worst_residual + ")") << "\n";
  auto stage = [&out](const char* name, const StageSummary& s) {
    if (!s.ran) {
      out << "  " << name << ": skipped\n";
      return;
    }
    out << "  " << name << ": " << s.iterations << " iterations, residual " << s.residual << ", "
        << s.seconds * 1e3 << " ms, " << s.termination << "\n";
  };
  stage("stage 1 (simplex, X_a held)", stage1);
  stage("stage 2 (Levenberg-Marquardt)", stage2);
  out << "  attitude phi " << euler_rad[0] * 180.0 / M_PI << " deg, theta "
      << euler_rad[1] * 180.0 / M_PI << " deg, psi " << euler_rad[2] * 180.0 / M_PI << " deg\n";
  if (!active_bounds.empty()) {
    out << "  active bounds:";
    for (const auto& bound : active_bounds) out << " " << bound << ";";
    out << "\n";
  }
  for (const auto& note : notes) out << "  note: " << note << "\n";
  if (!ok) out << "  " << message << "\n";
  std::string text = out.str();
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace heliadapt::trim
