#include "scenario/analysis.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/report.h"
#include "heli_model/model_factory.h"
#include "scenario/report.h"
#include "scenario/scenario.h"

namespace heliadapt::scenario {
namespace {

std::string FormatZeros(const Eigen::VectorXcd& zeros) {
  std::ostringstream out;
  for (Eigen::Index i = 0; i < zeros.size(); ++i) {
    out << (i ? ", " : "") << zeros[i].real();
    if (zeros[i].imag() != 0.0) out << (zeros[i].imag() > 0 ? "+" : "") << zeros[i].imag() << "i";
  }
  return out.str();
}

std::string FormatInts(const std::vector<int>& values) {
  std::ostringstream out;
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

// Re-trims and re-linearizes the model at every corner of the box; the zeros of T Z_p there.
void SweepBox(const ScenarioConfig& config, MfdStage* stage) {
  const auto& box = config.mfd.uncertainty_box;
  OperatingSpec spec = *config.operating;
  spec.trim_point = std::max(spec.trim_point, 0);
  const int num_corners = box.empty() ? 0 : 1 << box.size();
  for (int corner = 0; corner < num_corners; ++corner) {
    model::ModelSpec corner_model = config.model;
    BoxCorner entry;
    for (std::size_t b = 0; b < box.size(); ++b) {
      const double scale = 1.0 + ((corner >> b) & 1 ? box[b].second : -box[b].second);
      corner_model.options.perturbations.push_back({box[b].first, scale, 0.0});
      entry.scales.emplace_back(box[b].first, scale);
    }
    std::unique_ptr<model::Plant> plant;
    try {
      plant = model::MakePlant(corner_model);
    } catch (const InputError& error) {
      throw config.mfd.box_location.Error(error.problem());
    }
    const std::vector<OperatingModel> at = LinearModels(*plant, spec, nullptr);
    entry.ok = !at.empty() && at.front().ok;
    if (!entry.ok) {
      entry.failure = at.empty() ? "trim_not_converged" : at.front().failure;
      entry.message = at.empty() ? "no operating point" : at.front().message;
    } else {
      const linearize::LinearModel& m = at.front().linear.model;
      const Eigen::MatrixXd D = m.D.size() ? m.D : Eigen::MatrixXd::Zero(m.num_outputs(), m.num_inputs());
      const Eigen::MatrixXd& T = stage->postcompensator;
      entry.zeros = mfd::TransmissionZeros(m.A, m.B, T * m.C, T * D);
    }
    stage->corners.push_back(std::move(entry));
  }
}

}  // namespace

MfdStage AnalyzeMfd(const ScenarioConfig& config, const OperatingModel& nominal) {
  MfdStage stage;
  const linearize::LinearModel& model = nominal.linear.model;
  if (!config.mfd.postcompensator.empty()) {
    stage.postcompensator = config.mfd.postcompensator.Matrix(model.outputs);
    stage.z_names = config.mfd.postcompensator.Names();
  }
  // A T that cannot make z = T y square is the configuration's error, not a numerical one.
  if (const std::string problem = mfd::PostcompensatorProblem(model.num_outputs(), model.num_inputs(), stage.postcompensator);
      !problem.empty()) {
    throw config.mfd.postcompensator_location.Error(problem);
  }
  stage.analysis = mfd::AnalyzeLinearModel(model, stage.postcompensator, config.mfd.options);
  stage.square = stage.analysis.postcompensator.size() > 0;
  for (const auto failure : stage.analysis.summary.failures) stage.failures.push_back(mfd::TerminationName(failure));
  stage.message = stage.analysis.summary.message;
  if (!stage.square) return stage;
  if (stage.postcompensator.size() == 0) stage.postcompensator = stage.analysis.postcompensator;
  const mfd::ZeroSet& zeros = stage.analysis.transmission_zeros;
  stage.worst_real_part = zeros.max_real_part;
  auto least = [](const Eigen::VectorXcd& z) {
    Eigen::Index k;
    z.real().maxCoeff(&k);
    return z[k];
  };
  if (zeros.zeros.size()) stage.least_stable_zero = least(zeros.zeros);
  SweepBox(config, &stage);
  bool corner_failed = false;
  for (std::size_t c = 0; c < stage.corners.size(); ++c) {
    const BoxCorner& corner = stage.corners[c];
    corner_failed = corner_failed || !corner.ok;
    if (corner.ok && corner.zeros.zeros.size() && corner.zeros.max_real_part > stage.worst_real_part) {
      stage.worst_real_part = corner.zeros.max_real_part;
      stage.least_stable_corner = static_cast<int>(c);
      stage.least_stable_zero = least(corner.zeros.zeros);
    }
  }
  auto fail = [&stage](const std::string& name, const std::string& message) {
    stage.failures.push_back(name);
    stage.message += (stage.message.empty() ? "" : "; ") + message;
  };
  if (corner_failed) fail("box_corner_trim_not_converged", "a box corner did not trim or linearize");
  if (!stage.corners.empty() && std::isfinite(stage.worst_real_part) &&
      stage.worst_real_part > -config.mfd.options.minimum_phase_margin_rad_s) {
    fail("non_minimum_phase_over_box",
         "T Z_p has a zero with real part " + std::to_string(stage.worst_real_part) + " over the uncertainty box");
  }
  return stage;
}

nlohmann::json MfdJson(const MfdStage& stage, const OperatingModel& nominal, const MfdSection& section) {
  const linearize::LinearModel& model = nominal.linear.model;
  const mfd::MfdAnalysis& analysis = stage.analysis;
  const mfd::MfdSummary& s = analysis.summary;
  const mfd::RightCoprimeMfd& rcf = analysis.mfd;
  nlohmann::json report = nlohmann::json::object();
  report["linear_model"] = {{"state_names", model.states.Names()},
                            {"input_names", model.inputs.Names()},
                            {"output_names", model.outputs.Names()},
                            {"linearize_summary", nominal.linear.summary.BriefReport()}};
  report["construction"] = rcf.construction == mfd::MfdConstruction::kOrthogonal ? "orthogonal" : "structure_theorem";
  report["controllability_indices"] = rcf.controllability_indices;
  report["observability_index"] = rcf.observability_index;
  report["observability_indices"] = rcf.observability_indices;
  report["Rp"] = mfd::PolynomialMatrixToJson(rcf.Rp);
  report["Zp"] = mfd::PolynomialMatrixToJson(rcf.Zp);
  report["reconstruction_residual"] = s.checks.reconstruction_residual;
  report["det_Rp_vs_charpoly_rel_err"] = s.checks.det_Rp_vs_charpoly_rel_err;
  report["coprimeness_margin"] = s.checks.coprimeness_margin;
  report["coprime"] = s.checks.coprime;
  report["rank_scans"] = {
      {"controllability", {{"min_kept", rcf.controllability_scan.min_kept_singular_value},
                           {"max_rejected", rcf.controllability_scan.max_rejected_singular_value}}},
      {"observability", {{"min_kept", rcf.observability_scan.min_kept_singular_value},
                         {"max_rejected", rcf.observability_scan.max_rejected_singular_value}}},
      {"tolerance", section.options.rank_tolerance}};
  report["square"] = stage.square;
  if (stage.square) {
    report["postcompensator"] = {{"names", stage.z_names.empty() ? model.outputs.Names() : stage.z_names},
                                 {"T", MatrixToJson(analysis.postcompensator)}};
    report["TZp"] = mfd::PolynomialMatrixToJson(analysis.TZp);
    report["relative_degrees"] = {{"column", analysis.relative_degrees.column},
                                  {"row", analysis.relative_degrees.row},
                                  {"elementwise", MatrixToJson(analysis.relative_degrees.elementwise)}};
    report["Kp"] = MatrixToJson(analysis.interactor.Kp);
    report["det_Kp"] = analysis.interactor.det_Kp;
    report["interactor"] = {{"exists", analysis.interactor.exists},
                            {"degrees", analysis.interactor.degrees},
                            {"xi", mfd::PolynomialMatrixToJson(analysis.interactor.xi)}};
    report["hermite_form_diagonal"] = analysis.interactor.exists && analysis.interactor.diagonal;
    report["compensated_hermite_form_diagonal"] = analysis.compensated_hermite_form_diagonal;
    report["precompensator"] = {{"k", analysis.precompensator.k},
                                {"pole_rad_s", analysis.precompensator.pole_rad_s},
                                {"common_relative_degree", analysis.precompensator.common_relative_degree},
                                {"Kp_bar", MatrixToJson(analysis.precompensator.Kp_bar)},
                                {"det_Kp_bar", analysis.precompensator.det_Kp_bar},
                                {"rcond_Kp_bar", analysis.precompensator.rcond_Kp_bar}};
    report["transmission_zeros"] = ComplexToJson(analysis.transmission_zeros.zeros);
    report["num_infinite_zeros"] = analysis.transmission_zeros.num_infinite_zeros;
    nlohmann::json corners = nlohmann::json::array();
    for (const BoxCorner& corner : stage.corners) {
      nlohmann::json scales = nlohmann::json::object();
      for (const auto& [name, scale] : corner.scales) scales[name] = scale;
      nlohmann::json entry = {{"scales", scales}, {"ok", corner.ok}};
      if (!corner.ok) {
        entry["failure"] = corner.failure;
        entry["message"] = corner.message;
      } else {
        entry["transmission_zeros"] = ComplexToJson(corner.zeros.zeros);
        entry["max_real_part"] = corner.zeros.zeros.size() ? nlohmann::json(corner.zeros.max_real_part) : nlohmann::json(nullptr);
      }
      corners.push_back(entry);
    }
    nlohmann::json least = {{"corner", "nominal"}};
    if (stage.least_stable_corner >= 0) least["corner"] = corners[static_cast<std::size_t>(stage.least_stable_corner)]["scales"];
    if (stage.least_stable_zero) least["zero"] = {stage.least_stable_zero->real(), stage.least_stable_zero->imag()};
    report["min_zero_real_part_over_box"] =
        std::isfinite(stage.worst_real_part) ? nlohmann::json(stage.worst_real_part) : nlohmann::json(nullptr);
    report["least_stable_zero"] = least;
    report["uncertainty_box"] = {{"parameters", nlohmann::json::object()}, {"corners", corners}};
    for (const auto& [name, width] : section.uncertainty_box) report["uncertainty_box"]["parameters"][name] = width;
  }
  report["summary"] = {{"termination", stage.failures.empty() ? "ok" : stage.failures.front()},
                       {"failures", stage.failures},
                       {"message", stage.message},
                       {"time_mfd_s", analysis.summary.time_mfd_s},
                       {"time_compensators_s", analysis.summary.time_compensators_s}};
  return report;
}

std::string MfdSummary(const MfdStage& stage) {
  const mfd::MfdAnalysis& analysis = stage.analysis;
  std::ostringstream summary;
  summary << analysis.summary.BriefReport() << "\n";
  summary << "controllability indices " << FormatInts(analysis.mfd.controllability_indices) << ", observability index "
          << analysis.mfd.observability_index << "\n";
  if (stage.square) {
    summary << "column relative degrees " << FormatInts(analysis.relative_degrees.column) << ", interactor degrees "
            << FormatInts(analysis.interactor.degrees) << (analysis.interactor.diagonal ? " (diagonal)" : " (not diagonal)")
            << ", det K_p " << analysis.interactor.det_Kp << "\n";
    summary << "W_c exponents " << FormatInts(analysis.precompensator.k) << ", det K_p-bar "
            << analysis.precompensator.det_Kp_bar << "\n";
    summary << "transmission zeros of T Z_p: " << FormatZeros(analysis.transmission_zeros.zeros) << "\n";
    summary << "least stable zero over " << stage.corners.size() << " box corners and Theta_0: real part "
            << stage.worst_real_part << "\n";
  }
  return summary.str();
}

}  // namespace heliadapt::scenario
