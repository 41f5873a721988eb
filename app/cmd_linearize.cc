// heliadapt linearize --config FILE: the exact linear model at a trim point (issue 5), written to
// OUT/linearize.json. The configuration has `model:`, then either `trim:` (solved first, as
// `heliadapt trim` would) or an explicit `operating_point: {state: {...}, input: {...}}`, and an
// optional `linearize:` section (linearize/linearize.h ReadLinearizeOptions). A trim that does
// not converge or a Jacobian check that fails is a numerical failure (exit 3) after the report
// holds what was computed.
#include <sstream>

#include "app/command.h"
#include "app/stages.h"
#include "core/error.h"
#include "heli_model/model_factory.h"
#include "linearize/linearize.h"
#include "trim/trim.h"

namespace heliadapt::app {

void RegisterLinearizeCommand(CLI::App& app, int* exit_code) {
  CLI::App* command = app.add_subcommand("linearize", "exact linear model at a trim point");
  CommonOptions& options = AddCommonOptions(*command, true);
  command->callback([exit_code, &options] {
    *exit_code = RunCommand("linearize", options, [](const CommandContext& context, nlohmann::json& report) {
      const ConfigNode& config = *context.config;
      const auto plant = model::MakePlantFromConfig(config.Child("model"));
      const Sections sections = ReadSections(config, false);
      if (sections.trim) trim::ReadTrimSetup(*sections.trim, *plant);
      if (sections.operating_point) linearize::ReadOperatingPoint(*sections.operating_point, *plant);
      context.FinishReadingConfig();

      std::ostringstream summary;
      const OperatingModel at = LinearModelAt(*plant, sections, config);
      if (sections.trim) report["trim"] = at.trim_report;
      if (at.failure == "trim_not_converged") {
        throw NumericalFailure("trim_not_converged",
                               "trim point " + std::to_string(sections.trim_point) + ": " + at.message);
      }
      const Eigen::VectorXd& x0 = at.x0;
      const Eigen::VectorXd& u0 = at.u0;
      const linearize::LinearizeResult& result = at.linear;
      report.update(linearize::LinearizeResultToJson(result, *plant, x0, u0));
      report["operating_point"]["source"] = sections.trim ? "trim" : "operating_point";
      const auto& s = result.summary;
      summary << s.BriefReport() << "\n";
      summary << "states (" << result.model.num_states() << "):";
      for (const auto& name : result.model.states.Names()) summary << " " << name;
      summary << "\ninputs:";
      for (const auto& name : result.model.inputs.Names()) summary << " " << name;
      summary << "\noutputs:";
      for (const auto& name : result.model.outputs.Names()) summary << " " << name;
      summary << "\neigenvalues:";
      for (const auto& value : s.eigenvalues) {
        summary << " " << value.real();
        if (value.imag() != 0.0) summary << (value.imag() > 0 ? "+" : "") << value.imag() << "i";
      }
      summary << "\nwrote " << (context.out_dir / "linearize.json").string();
      if (!s.ok()) throw NumericalFailure(s.termination, s.message);
      return summary.str();
    });
  });
}

}  // namespace heliadapt::app
