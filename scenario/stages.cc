#include "scenario/stages.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"
#include "core/version.h"
#include "design/gain_schedule.h"
#include "linearize/linearize.h"
#include "scenario/internal.h"
#include "scenario/report.h"

namespace heliadapt::scenario {

const trim::TrimResult* TrimStage::FirstFailure() const {
  for (const trim::TrimResult& result : results) {
    if (!result.ok) return &result;
  }
  return nullptr;
}

TrimStage RunTrimStage(const ScenarioConfig& config) {
  HELIADAPT_CHECK(config.operating && config.operating->trim, "RunTrimStage needs a trim: section");
  const trim::TrimSetup& setup = *config.operating->trim;
  const model::Plant& plant = *config.design_plant;
  TrimStage stage;
  stage.results = trim::SolveTrimSetup(plant, setup);
  if (setup.evidence_random_starts > 0 && stage.FirstFailure() == nullptr) {
    stage.evidence = trim::CompareRandomStarts(plant, setup.points.front(), setup.options, stage.results.front(),
                                               setup.evidence_random_starts, setup.evidence_seed);
  }
  return stage;
}

nlohmann::json TrimStageJson(const ScenarioConfig& config, const TrimStage& stage) {
  const trim::TrimSetup& setup = *config.operating->trim;
  const model::Plant& plant = *config.design_plant;
  nlohmann::json report = {{"model", {{"kind", plant.kind()}, {"provenance", plant.ProvenanceJson()}}},
                           {"trim", trim::TrimReportJson(setup, stage.results, plant)}};
  if (stage.evidence) {
    const trim::StartStatistics& stats = *stage.evidence;
    report["trim"]["evidence"] = {{"random_starts", stats.starts},
                                  {"seed", setup.evidence_seed},
                                  {"stage2_only_found", stats.stage2_only_found},
                                  {"both_stages_found", stats.both_stages_found},
                                  {"stage2_only_other_trim", stats.stage2_only_other_trim},
                                  {"both_stages_other_trim", stats.both_stages_other_trim},
                                  {"stage2_only_rate", stats.stage2_only_rate()},
                                  {"both_stages_rate", stats.both_stages_rate()}};
  }
  return report;
}

std::string TrimStageSummary(const ScenarioConfig& config, const TrimStage& stage) {
  const trim::TrimSetup& setup = *config.operating->trim;
  std::ostringstream summary;
  summary << config.design_plant->kind() << ": " << stage.results.size()
          << (setup.schedule ? " scheduled points" : " point");
  for (std::size_t i = 0; i < stage.results.size(); ++i) {
    summary << "\n";
    if (setup.schedule) summary << "[" << i + 1 << "] ";
    summary << stage.results[i].BriefReport();
  }
  if (stage.evidence) {
    summary << "\nrandom starts " << stage.evidence->starts << ": true trim found by stage 2 alone "
            << stage.evidence->stage2_only_rate() * 100.0 << " %, by both stages "
            << stage.evidence->both_stages_rate() * 100.0 << " %";
  }
  return summary.str();
}

nlohmann::json LinearizeStageJson(const Scenario& scenario) {
  const OperatingModel& at = scenario.points().front();
  nlohmann::json report = linearize::LinearizeResultToJson(at.linear, *scenario.config().design_plant, at.x0, at.u0);
  report["operating_point"]["source"] = scenario.config().operating->trim ? "trim" : "operating_point";
  return report;
}

std::string LinearizeStageSummary(const OperatingModel& at) {
  const linearize::LinearizeResult& result = at.linear;
  std::ostringstream summary;
  summary << result.summary.BriefReport() << "\n";
  summary << "states (" << result.model.num_states() << "):";
  for (const auto& name : result.model.states.Names()) summary << " " << name;
  summary << "\ninputs:";
  for (const auto& name : result.model.inputs.Names()) summary << " " << name;
  summary << "\noutputs:";
  for (const auto& name : result.model.outputs.Names()) summary << " " << name;
  summary << "\neigenvalues:";
  for (const auto& value : result.summary.eigenvalues) {
    summary << " " << value.real();
    if (value.imag() != 0.0) summary << (value.imag() > 0 ? "+" : "") << value.imag() << "i";
  }
  return summary.str();
}

DesignStage RunDesignStage(const Scenario& scenario) {
  const ScenarioConfig& config = scenario.config();
  HELIADAPT_CHECK(config.design.has_value(), "RunDesignStage needs a design: section");
  const DesignSection& section = *config.design;
  DesignStage stage;
  stage.scheduled = scenario.points().size() > 1;
  const Eigen::MatrixXd& T = scenario.context().postcompensator;
  for (std::size_t k = 0; k < scenario.points().size(); ++k) {
    const OperatingModel& at = scenario.points()[k];
    design::DesignOptions options = design::ResolveDesignOptions(section.spec, at.linear.model);
    options.bezout.mfd = config.mfd.options;
    options.bezout.postcompensator = T;
    design::PointDesign& d = stage.points.emplace_back(design::DesignPoint(at.linear.model, options));
    if (stage.scheduled) {
      d.point.schedule_value = section.schedule_state < 0 ? static_cast<double>(k) : at.x0[section.schedule_state];
      d.report["schedule_value"] = *d.point.schedule_value;
    }
    stage.margins.emplace_back();
    if (d.ok && config.margins) stage.margins.back() = AddMargins(at.linear.model, section.spec.kind, *config.margins, &d);
    if (!d.ok && stage.failure.empty()) stage.failure = d.failure, stage.message = d.message;
  }
  if (!stage.failure.empty()) return stage;
  design::GainFileProvenance provenance;
  const model::Plant& plant = *config.design_plant;
  provenance.model = {{"kind", plant.kind()}, {"provenance", plant.ProvenanceJson()}};
  provenance.design_options = {{"design", config.resolved.value("design", nlohmann::json::object())},
                               {"linearize", config.resolved.value("linearize", nlohmann::json::object())},
                               {"mfd", config.resolved.value("mfd", nlohmann::json::object())}};
  std::optional<design::GainSchedule> schedule;
  if (stage.scheduled) schedule = section.schedule;
  stage.gains = design::AssembleGainFile(design::DesignKindName(section.spec.kind), stage.points, schedule, provenance,
                                         kVersion);
  if (const std::string problem = design::CheckScheduleIncreasing(*stage.gains); !problem.empty()) {
    stage.failure = "schedule_not_monotonic";
    stage.message = problem;
    stage.gains.reset();
    return stage;
  }
  stage.ok = true;
  return stage;
}

nlohmann::json DesignStageJson(const DesignStage& stage) {
  if (!stage.scheduled) return stage.points.front().report;
  nlohmann::json report = nlohmann::json::object();
  nlohmann::json points = nlohmann::json::array();
  double worst_pole = 0.0, worst_match = 0.0, worst_residual = 0.0;
  for (const auto& point : stage.points) {
    const nlohmann::json& r = point.report;
    points.push_back(r);
    if (r["max_pole_error"].is_number()) worst_pole = std::max(worst_pole, r["max_pole_error"].get<double>());
    if (r["model_match_error"].is_number()) worst_match = std::max(worst_match, r["model_match_error"].get<double>());
    if (r["bezout_residual"].is_number()) worst_residual = std::max(worst_residual, r["bezout_residual"].get<double>());
  }
  report["points"] = points;
  report["max_pole_error"] = worst_pole;
  report["model_match_error"] = worst_match;
  report["bezout_residual"] = worst_residual;
  report["poles_requested"] = stage.points.front().report.value("poles_requested", nlohmann::json::array());
  report["poles_achieved"] = stage.points.front().report.value("poles_achieved", nlohmann::json::array());
  return report;
}

std::string DesignStageSummary(const DesignStage& stage) {
  std::ostringstream summary;
  for (std::size_t k = 0; k < stage.points.size(); ++k) {
    summary << (stage.scheduled ? "point " + std::to_string(k) + ": " : "") << stage.points[k].summary << "\n";
  }
  std::string text = summary.str();
  if (!text.empty()) text.pop_back();
  return text;
}

nlohmann::json DesignsJson(const Designs& designs, const ScenarioConfig& config, const std::filesystem::path& out_dir) {
  nlohmann::json controllers = nlohmann::json::object();
  for (const ControllerDesign& design : designs.controllers) {
    nlohmann::json entry = DesignReportJson(design);
    const ControllerEntry* e = config.FindController(design.name);
    if (design.ok && design.gains && design.loaded_from.empty() && e && !e->gain_file.empty()) {
      entry["gain_file"] = (out_dir / e->gain_file).string();
    }
    controllers[design.name] = entry;
  }
  return controllers;
}

}  // namespace heliadapt::scenario
