// heliadapt simulate / compare / pipeline: closed-loop runs of designed controllers on the
// nonlinear plant, for one scenario (scenario/ is the library; docs/cli.md the reports).
//   simulate  one controller (the only one in `controllers:`, or --controller NAME); simulate.json
//   compare   every controller of `controllers:`; compare.json, report.md, traces/, plots/
//   pipeline  trim, linearize, mfd, design and compare in one go: trim.json, linearize.json,
//             mfd.json, design.json, compare.json, gain files, report.md, traces, plots
// --gains NAME=FILE flies controller NAME from a saved gain file instead of designing it.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "core/report.h"
#include "scenario/analysis.h"
#include "scenario/campaign.h"
#include "scenario/config.h"
#include "scenario/evaluation.h"
#include "scenario/report.h"
#include "scenario/scenario.h"
#include "scenario/stages.h"
#include "scenario/time_margins.h"

namespace heliadapt::app {
namespace {

struct ScenarioArguments {
  std::string only;                ///< --controller
  std::vector<std::string> gains;  ///< --gains NAME=FILE
  long sample = -1;                ///< --sample: fly draw i of the campaign: section
  std::uint64_t seed = 1;          ///< --seed of that draw
  double scale = 1.0;              ///< --scale: its dispersion scale
};

// The earlier stages' reports of the pipeline, each in the format its own command writes.
scenario::MfdStage WriteStageReports(const scenario::Scenario& prepared, const std::filesystem::path& out_dir) {
  const scenario::ScenarioConfig& config = prepared.config();
  const nlohmann::json resolved = config.resolved;
  if (config.operating->trim) {
    nlohmann::json trim = MakeReport("trim");
    trim["config"] = resolved;
    scenario::TrimStage stage;
    stage.results = prepared.trims();
    trim.update(scenario::TrimStageJson(config, stage));
    WriteReport(out_dir, trim);
  }
  nlohmann::json lin = MakeReport("linearize");
  lin["config"] = resolved;
  lin.update(scenario::LinearizeStageJson(prepared));
  WriteReport(out_dir, lin);
  const scenario::OperatingModel& nominal = prepared.points().front();
  const scenario::MfdStage stage = scenario::AnalyzeMfd(config, nominal);
  nlohmann::json mfd = MakeReport("mfd");
  mfd["config"] = resolved;
  mfd.update(scenario::MfdJson(stage, nominal, config.mfd));
  if (!stage.ok()) SetReportError(mfd, "numerical", stage.message);
  WriteReport(out_dir, mfd);
  return stage;
}

std::string RunScenario(const std::string& name, const ScenarioArguments& arguments, const CommandContext& context,
                        nlohmann::json& report) {
  scenario::ReadOptions read{scenario::Stage::kScenario, arguments.only, {}};
  for (const auto& text : arguments.gains) read.gains.push_back(scenario::ParseGainsOption(text));
  const scenario::ScenarioConfig config = scenario::ReadScenarioConfig(*context.config, read);
  if (name == "simulate" && config.controllers.size() > 1) {
    std::vector<std::string> names;
    for (const auto& entry : config.controllers) names.push_back(entry.name);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw context.config->Error("controllers", "simulate runs one controller: pick it with --controller NAME (one of " +
                                                   list + "), or use compare");
  }
  const scenario::Scenario prepared = scenario::Scenario::Prepare(config);
  if (const nlohmann::json trim = scenario::TrimJson(prepared); !trim.is_null()) report["trim"] = trim;
  if (!prepared.ok()) throw NumericalFailure(prepared.failure(), prepared.message());
  std::optional<scenario::MfdStage> mfd;
  if (name == "pipeline") mfd = WriteStageReports(prepared, context.write_dir);
  std::string summary = mfd ? prepared.points().front().linear.summary.BriefReport() + "\n" +
                                  mfd->analysis.summary.BriefReport() + "\n"
                            : "";

  const scenario::Designs designs = prepared.Design();
  scenario::WriteGainFiles(designs, config, context.write_dir);
  summary += scenario::MarginsSummary(designs);
  std::optional<scenario::Draw> draw;
  if (arguments.sample >= 0) {
    if (!config.campaign) throw context.config->Error("campaign", "--sample replays a draw of the campaign: section");
    draw = scenario::DrawSample(*config.campaign, arguments.seed, arguments.sample, arguments.scale);
    report["campaign_sample"] = draw->ToJson(*config.sim_plant);
  }
  const scenario::Flown flown = draw ? scenario::FlyDraw(prepared, designs, *draw) : prepared.Fly(designs);
  if (!flown.hover.feasible) {
    scenario::Verdict empty;
    empty.flown = &flown;
    empty.config = &config;
    report.update(scenario::CompareJson(empty, context.out_dir));
    throw NumericalFailure("hover_infeasible", "the simulated quadrotor cannot hover: " + flown.hover.message +
                                                   "; no controller was simulated");
  }
  scenario::Verdict verdict = scenario::Evaluate(flown, config);
  // Measured on the scenario's simulated plant, so not for the replay of a campaign draw.
  if (config.time_margins && !draw) {
    for (const scenario::ControllerDesign& d : designs.controllers) {
      if (!d.ok) continue;
      verdict.time_margins.push_back(
          scenario::MeasureTimeDomainMargins(prepared, *config.FindController(d.name), d, *config.time_margins));
      summary += verdict.time_margins.back().BriefReport() + "\n";
    }
  }
  const scenario::WrittenReports written =
      scenario::WriteReports(verdict, context.write_dir, mfd ? scenario::StagesMarkdown(prepared, *mfd, designs) : "");
  report.update(scenario::CompareJson(verdict, context.out_dir, &written));
  if (name == "pipeline") {
    nlohmann::json design = MakeReport("design");
    design["config"] = config.resolved;
    design["controllers"] = scenario::DesignsJson(designs, config, context.out_dir);
    WriteReport(context.write_dir, design);
    nlohmann::json compare = report;
    compare["command"] = "compare";
    compare["config"] = config.resolved;
    WriteReport(context.write_dir, compare);
  }
  summary += scenario::SummaryText(verdict, written, context.out_dir);
  if (!verdict.failures.empty()) {
    std::string message;
    for (const auto& f : verdict.failures) message += (message.empty() ? "" : "; ") + f;
    const bool one_failed_design = verdict.controllers.size() == 1 && verdict.controllers.front().design &&
                                   !verdict.controllers.front().design->ok;
    throw NumericalFailure(one_failed_design ? verdict.controllers.front().design->failure : "controller_failed",
                           message + " (the report, traces and plots of the others were written)");
  }
  return summary;
}

void RegisterScenarioCommand(CLI::App& app, int* exit_code, const std::string& name, const std::string& help) {
  CLI::App* command = app.add_subcommand(name, help);
  CommonOptions& options = AddCommonOptions(*command, true);
  auto arguments = std::make_shared<ScenarioArguments>();
  if (name == "simulate") {
    command->add_option("--controller", arguments->only,
                        "which controller of `controllers:` to run (needed when there are several)");
  }
  command->add_option("--gains", arguments->gains,
                      "NAME=FILE: fly controller NAME from a saved gain file instead of designing it (repeatable)");
  command->add_option("--sample", arguments->sample, "fly draw I of the campaign: section (a campaign's replay)");
  command->add_option("--seed", arguments->seed, "the campaign's seed (with --sample)")->capture_default_str();
  command->add_option("--scale", arguments->scale, "the draw's dispersion scale (with --sample)")->capture_default_str();
  command->callback([exit_code, &options, arguments, name] {
    *exit_code = RunCommand(name, options, [&](const CommandContext& context, nlohmann::json& report) {
      return RunScenario(name, *arguments, context, report);
    });
  });
}

}  // namespace

void RegisterScenarioCommands(CLI::App& app, int* exit_code) {
  RegisterScenarioCommand(app, exit_code, "simulate", "closed-loop simulation of one controller on the nonlinear plant");
  RegisterScenarioCommand(app, exit_code, "compare", "all configured controllers on one scenario: metrics, plots, report");
  RegisterScenarioCommand(app, exit_code, "pipeline", "trim, linearize, mfd, design and compare in one go");
}

}  // namespace heliadapt::app
