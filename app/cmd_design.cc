// heliadapt design --config FILE: a controller on the linear model at a trim point: LQ, dynamic
// inversion with integral action, or Bezout pole placement (the adaptive controller's initial
// parameters, eq. 43, or the fixed pole-placement baseline), for one trim point or every point
// of a trim schedule (a gain schedule). Writes the gain file (docs/gain_file_format.md) and
// OUT/design.json. The configuration has the sections of the earlier stages plus `design:`
// (docs/design.md); a scenario file without `design:` designs every controller of its
// `controllers:` and writes their gain files, as the pipeline does. A design that cannot be
// done exits 3 with the reason after design.json holds what was computed.
#include "app/command.h"
#include "design/gain_file.h"
#include "design/mat_export.h"
#include "scenario/config.h"
#include "scenario/report.h"
#include "scenario/scenario.h"
#include "scenario/stages.h"

namespace heliadapt::app {
namespace {

std::string DesignSection(const scenario::Scenario& prepared, const CommandContext& context, nlohmann::json& report) {
  // The stage adds the designed loop's stability margins (docs/margins.md) unless `margins:` says not to.
  const scenario::DesignStage stage = scenario::RunDesignStage(prepared);
  report.update(scenario::DesignStageJson(stage));
  std::string summary = scenario::DesignStageSummary(stage);
  if (!stage.ok) throw NumericalFailure(stage.failure, stage.message);
  const scenario::DesignSection& section = *prepared.config().design;
  design::WriteGainFile(context.write_dir / section.gain_file, *stage.gains);
  const auto path = context.out_dir / section.gain_file;
  report["gain_file"] = path.string();
  summary += "\ngain file: " + path.string();
  if (!section.mat_file.empty()) {
    design::WriteGainFileMat(context.write_dir / section.mat_file, *stage.gains);
    const auto mat_path = context.out_dir / section.mat_file;
    report["mat_file"] = mat_path.string();
    summary += "\nMATLAB file: " + mat_path.string();
  }
  return summary;
}

std::string DesignControllers(const scenario::Scenario& prepared, const CommandContext& context,
                              nlohmann::json& report) {
  const scenario::Designs designs = prepared.Design();
  const auto written = scenario::WriteGainFiles(designs, prepared.config(), context.write_dir);
  report["controllers"] = scenario::DesignsJson(designs, prepared.config(), context.out_dir);
  std::string summary, failures;
  for (const scenario::ControllerDesign& design : designs.controllers) {
    summary += (summary.empty() ? "" : "\n") + design.name + ": " + (design.ok ? design.summary : "DESIGN FAILED (" + design.failure + ") " + design.message);
    if (!design.ok) failures += (failures.empty() ? "" : "; ") + design.name + ": " + design.message;
  }
  for (const auto& [name, path] : written) summary += "\ngain file of " + name + ": " + (context.out_dir / path).string();
  if (!failures.empty()) throw NumericalFailure("design_failed", failures);
  return summary;
}

}  // namespace

void RegisterDesignCommand(CLI::App& app, int* exit_code) {
  CLI::App* command = app.add_subcommand("design", "Bezout pole placement, LQ, dynamic inversion; writes gain files");
  CommonOptions& options = AddCommonOptions(*command, true);
  command->callback([exit_code, &options] {
    *exit_code = RunCommand("design", options, [](const CommandContext& context, nlohmann::json& report) {
      const scenario::ScenarioConfig config = scenario::ReadScenarioConfig(*context.config, {scenario::Stage::kDesign, {}, {}});
      const scenario::Scenario prepared = scenario::Scenario::Prepare(config);
      if (const nlohmann::json trim = scenario::TrimJson(prepared); !trim.is_null()) report["trim"] = trim;
      if (!prepared.ok()) throw NumericalFailure(prepared.failure(), prepared.message());
      return config.design ? DesignSection(prepared, context, report) : DesignControllers(prepared, context, report);
    });
  });
}

}  // namespace heliadapt::app
