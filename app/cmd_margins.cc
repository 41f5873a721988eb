// heliadapt margins --config FILE --out DIR: designs as `heliadapt design` does (the same
// sections: model, trim or operating_point, linearize, mfd, design) and measures the stability
// margins of every designed loop on the linear model at its design point (design/margins.h):
// broken at the plant input and at the plant output, each channel alone with the others closed
// (gain, phase, delay and disk margins) and all at once (min sigma(I + L), the multiloop disk
// margin). An optional `margins:` section sets the analysis options (design::ReadMarginOptions).
// Writes OUT/margins.json (the report, per design point for a schedule) and OUT/margins.txt
// (the summary). Exit 3 when a design fails or a nominal closed loop is unstable (after the
// report).
#include <sstream>

#include "app/command.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "design/controller_realization.h"
#include "design/margins.h"
#include "scenario/config.h"
#include "scenario/report.h"
#include "scenario/scenario.h"
#include "scenario/stages.h"

namespace heliadapt::app {

void RegisterMarginsCommand(CLI::App& app, int* exit_code) {
  CLI::App* command = app.add_subcommand("margins", "stability margins (gain, phase, delay, disk) of a designed loop");
  CommonOptions& options = AddCommonOptions(*command, true);
  command->callback([exit_code, &options] {
    *exit_code = RunCommand("margins", options, [](const CommandContext& context, nlohmann::json& report) {
      const scenario::ScenarioConfig config = scenario::ReadScenarioConfig(*context.config, {scenario::Stage::kDesign, {}, {}});
      if (!config.design) throw context.config->Error("design", "heliadapt margins needs a design: section");
      design::MarginOptions margin_options;
      if (const auto node = context.config->OptionalChild("margins")) margin_options = design::ReadMarginOptions(*node);
      context.FinishReadingConfig();
      const scenario::Scenario prepared = scenario::Scenario::Prepare(config);
      if (const nlohmann::json trim = scenario::TrimJson(prepared); !trim.is_null()) report["trim"] = trim;
      if (!prepared.ok()) throw NumericalFailure(prepared.failure(), prepared.message());
      const scenario::DesignStage stage = scenario::RunDesignStage(prepared);
      const std::string kind = design::DesignKindName(config.design->spec.kind);
      report["kind"] = kind;

      std::ostringstream summary;
      nlohmann::json points = nlohmann::json::array();
      std::string failure, failure_message;
      for (std::size_t k = 0; k < stage.points.size(); ++k) {
        const std::string label = stage.scheduled ? "point " + std::to_string(k) : "";
        const design::PointDesign& d = stage.points[k];
        nlohmann::json entry = {{"design_ok", d.ok}, {"design_summary", d.summary}};
        if (stage.scheduled) entry["point_index"] = k;
        if (!d.ok) {
          entry["design_failure"] = {{"reason", d.failure}, {"message", d.message}};
          if (failure.empty()) failure = d.failure, failure_message = label + " design failed: " + d.message;
          summary << label << (label.empty() ? "" : ": ") << "design failed: " << d.failure << "\n";
          points.push_back(entry);
          continue;
        }
        const linearize::LinearModel& model = prepared.points()[k].linear.model;
        const design::DesignedLoop loop = design::RealizeDesignedLoop(model, kind, d.controller, d.point, "design");
        const design::MarginAnalysis margins = design::AnalyzeMargins(loop, margin_options);
        entry["controller_states"] = loop.controller.num_states();
        entry["measured_signals"] = loop.plant.outputs.Names();
        entry["margins"] = design::MarginAnalysisToJson(margins);
        points.push_back(entry);
        summary << (label.empty() ? "" : label + ": ") << margins.BriefReport();
        if (!margins.ok() && failure.empty())
          failure = design::MarginTerminationName(margins.termination), failure_message = label + " " + margins.message;
      }
      if (stage.scheduled) {
        report["points"] = points;
      } else {
        report.update(points.front());
      }
      WriteFileAtomically(context.write_dir / "margins.txt", summary.str());
      if (!failure.empty()) throw NumericalFailure(failure, failure_message);
      return summary.str() + "summary: " + (context.out_dir / "margins.txt").string();
    });
  });
}

}  // namespace heliadapt::app
