// heliadapt simulate / compare / pipeline (issue 7): closed-loop runs of designed controllers
// on the nonlinear plant, for one scenario (app/scenario.h has the configuration).
//   simulate  one controller (the only one in `controllers:`, or --controller NAME); simulate.json
//   compare   every controller of `controllers:`; compare.json, report.md, traces/, plots/
//   pipeline  trim, linearize, mfd, design and compare in one go: trim.json, linearize.json,
//             mfd.json, design.json, compare.json, gain files, report.md, traces, plots
#include <sstream>

#include "app/command.h"
#include "app/scenario.h"
#include "core/error.h"
#include "core/report.h"
#include "linearize/linearize.h"
#include "mfd/mfd.h"

namespace heliadapt::app {
namespace {

void RegisterScenarioCommand(CLI::App& app, int* exit_code, const std::string& name, const std::string& help) {
  CLI::App* command = app.add_subcommand(name, help);
  CommonOptions& options = AddCommonOptions(*command, true);
  auto only = std::make_shared<std::string>();
  if (name == "simulate") {
    command->add_option("--controller", *only, "which controller of `controllers:` to run (needed when there are several)");
  }
  command->callback([exit_code, &options, only, name] {
    *exit_code = RunCommand(name, options, [&](const CommandContext& context, nlohmann::json& report) {
      const ConfigNode& config = *context.config;
      ScenarioSetup setup = ReadScenarioSetup(config, *only, report);
      if (name == "simulate" && setup.controllers.size() > 1) {
        throw config.Error("controllers", "simulate runs one controller: pick it with --controller NAME (or use compare)");
      }
      context.FinishReadingConfig();
      std::ostringstream summary;
      if (name == "pipeline") {
        // The earlier stages' reports, each in the format its own command writes.
        const linearize::LinearModel& model = setup.operating().linear.model;
        if (setup.sections.trim && setup.trim_report.is_object()) {
          nlohmann::json trim = MakeReport("trim");
          trim["config"] = config.Resolved();
          trim.update(setup.trim_report);
          WriteReport(context.out_dir, trim);
        }
        nlohmann::json lin = MakeReport("linearize");
        lin["config"] = config.Resolved();
        lin.update(linearize::LinearizeResultToJson(setup.operating().linear, *setup.design_plant, setup.operating().x0,
                                                    setup.operating().u0));
        WriteReport(context.out_dir, lin);
        summary << setup.operating().linear.summary.BriefReport() << "\n";
        {
          const mfd::MfdAnalysis analysis =
              mfd::AnalyzeLinearModel(model, setup.context.postcompensator, setup.context.mfd_options);
          nlohmann::json m = MakeReport("mfd");
          m["config"] = config.Resolved();
          m["controllability_indices"] = analysis.mfd.controllability_indices;
          m["observability_index"] = analysis.mfd.observability_index;
          m["reconstruction_residual"] = analysis.summary.checks.reconstruction_residual;
          m["det_Rp_vs_charpoly_rel_err"] = analysis.summary.checks.det_Rp_vs_charpoly_rel_err;
          m["square"] = setup.context.postcompensator.size() > 0 || model.num_outputs() == model.num_inputs();
          m["relative_degrees"] = {{"column", analysis.relative_degrees.column}, {"row", analysis.relative_degrees.row}};
          m["Kp"] = MatrixToJson(analysis.interactor.Kp);
          m["det_Kp"] = analysis.interactor.det_Kp;
          m["hermite_form_diagonal"] = analysis.interactor.exists && analysis.interactor.diagonal;
          m["transmission_zeros"] = ZerosToJson(analysis.transmission_zeros.zeros);
          m["note"] = "nominal point only; `heliadapt mfd` also checks the uncertainty box";
          WriteReport(context.out_dir, m);
          summary << analysis.summary.BriefReport() << "\n";
        }
      }
      std::string body;
      std::optional<NumericalFailure> failure;
      try {
        body = RunScenario(setup, context.out_dir, config.Resolved(), report);
      } catch (const NumericalFailure& error) {
        failure = error;
      }
      if (name == "pipeline") {
        nlohmann::json design = MakeReport("design");
        design["config"] = config.Resolved();
        design["controllers"] = nlohmann::json::object();
        for (const auto& [controller, entry] : report["controllers"].items()) {
          design["controllers"][controller] = entry["design"];
          if (entry.contains("gain_file")) design["controllers"][controller]["gain_file"] = entry["gain_file"];
        }
        WriteReport(context.out_dir, design);
        nlohmann::json compare = report;
        compare["command"] = "compare";
        WriteReport(context.out_dir, compare);
      }
      if (failure) throw *failure;
      summary << body;
      return summary.str();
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
