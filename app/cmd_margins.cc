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
#include "design/margins.h"
#include "scenario/config.h"
#include "scenario/report.h"
#include "scenario/scenario.h"
#include "scenario/stages.h"

namespace heliadapt::app {

namespace {

struct MarginsSummary {
  nlohmann::json points = nlohmann::json::array();  ///< one entry per design point
  std::string text;                                 ///< margins.txt
  std::string failure, message;                     ///< the first failed design or unstable loop
};

// margins.json's entries and margins.txt from the design stage (which computed the margins).
MarginsSummary Summarize(const scenario::DesignStage& stage) {
  MarginsSummary out;
  std::ostringstream text;
  for (std::size_t k = 0; k < stage.points.size(); ++k) {
    const std::string label = stage.scheduled ? "point " + std::to_string(k) : "";
    const design::PointDesign& d = stage.points[k];
    nlohmann::json entry = {{"design_ok", d.ok}, {"design_summary", d.summary}};
    if (stage.scheduled) entry["point_index"] = k;
    if (!d.ok || !stage.margins[k]) {
      entry["design_failure"] = {{"reason", d.failure}, {"message", d.message}};
      if (out.failure.empty()) out.failure = d.failure, out.message = label + " design failed: " + d.message;
      text << label << (label.empty() ? "" : ": ") << "design failed: " << d.failure << "\n";
      out.points.push_back(entry);
      continue;
    }
    const design::MarginAnalysis& margins = *stage.margins[k];
    entry["margins"] = d.report["margins"];
    out.points.push_back(entry);
    text << (label.empty() ? "" : label + ": ") << margins.BriefReport();
    if (!margins.ok() && out.failure.empty()) {
      out.failure = design::MarginTerminationName(margins.termination);
      out.message = label + " " + margins.message;
    }
  }
  out.text = text.str();
  return out;
}

}  // namespace

void RegisterMarginsCommand(CLI::App& app, int* exit_code) {
  CLI::App* command = app.add_subcommand("margins", "stability margins (gain, phase, delay, disk) of a designed loop");
  CommonOptions& options = AddCommonOptions(*command, true);
  command->callback([exit_code, &options] {
    *exit_code = RunCommand("margins", options, [](const CommandContext& context, nlohmann::json& report) {
      const scenario::ScenarioConfig config = scenario::ReadScenarioConfig(*context.config, {scenario::Stage::kDesign, {}, {}});
      if (!config.design) throw context.config->Error("design", "heliadapt margins needs a design: section");
      if (!config.margins) throw context.config->Error("margins.enabled", "heliadapt margins computes the margins");
      context.FinishReadingConfig();
      const scenario::Scenario prepared = scenario::Scenario::Prepare(config);
      if (const nlohmann::json trim = scenario::TrimJson(prepared); !trim.is_null()) report["trim"] = trim;
      if (!prepared.ok()) throw NumericalFailure(prepared.failure(), prepared.message());
      const scenario::DesignStage stage = scenario::RunDesignStage(prepared);
      report["kind"] = design::DesignKindName(config.design->spec.kind);
      const MarginsSummary margins = Summarize(stage);
      if (stage.scheduled) {
        report["points"] = margins.points;
      } else {
        report.update(margins.points.front());
      }
      WriteFileAtomically(context.write_dir / "margins.txt", margins.text);
      if (!margins.failure.empty()) throw NumericalFailure(margins.failure, margins.message);
      return margins.text + "summary: " + (context.out_dir / "margins.txt").string();
    });
  });
}

}  // namespace heliadapt::app
