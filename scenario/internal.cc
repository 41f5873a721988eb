#include "scenario/internal.h"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "core/error.h"
#include "core/units.h"

namespace heliadapt::scenario {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::optional<double> DisplayFactor(const std::string& unit) {
  if (unit.empty()) return 1.0;
  const Unit* found = FindUnit(unit);
  if (found == nullptr) return std::nullopt;
  return found->to_si;
}

std::string SignalUnit(const model::Plant& plant, const std::string& name) {
  if (const int i = plant.outputs().Find(name); i >= 0) return plant.outputs()[static_cast<std::size_t>(i)].unit;
  if (const int i = plant.states().Find(name); i >= 0) return plant.states()[static_cast<std::size_t>(i)].unit;
  return "1";
}

std::string ReadOutputFileName(const ConfigNode& node, const std::string& key, const std::string& default_value) {
  const std::string name = node.Get<std::string>(key, default_value);
  if (!node.Has(key)) return name;
  const std::filesystem::path path(name);
  bool inside = !name.empty() && path.is_relative() && !path.has_root_name();
  for (const auto& part : path) inside = inside && part != "..";
  if (!inside) throw node.Error(key, "a file name relative to --out, inside it (no '..', not absolute)");
  return name;
}

std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

design::MarginAnalysis AddMargins(const linearize::LinearModel& model, design::DesignKind kind, const design::MarginOptions& options,
                design::PointDesign* d) {
  HELIADAPT_CHECK(d->ok, "AddMargins: the design failed");
  const design::DesignedLoop loop =
      design::RealizeDesignedLoop(model, design::DesignKindName(kind), d->controller, d->point, "design");
  const design::MarginAnalysis margins = design::AnalyzeMargins(loop, options);
  d->report["margins"] = design::MarginAnalysisToJson(margins);
  d->summary += "\n" + design::MarginsOneLine(margins);
  return margins;
}

std::string DemandsBeyondLimits(const sim::SimulationResult& result) {
  std::string text;
  for (const sim::InputUsage& u : result.input_usage) {
    if (u.samples_beyond == 0) continue;
    // Below 0.05 % the share would print as 0.0 %: the sample count says it.
    const double percent = 100.0 * u.fraction_beyond();
    const std::string share = percent >= 0.05 ? Fixed(percent, 1) + " % of the time"
                                              : std::to_string(u.samples_beyond) + " of " + std::to_string(u.samples) +
                                                    " samples";
    text += (text.empty() ? "" : ", ") + u.name + " " + share + " (peak " + Fixed(100.0 * u.peak_excess(), 0) +
            " % of its range beyond)";
  }
  return text;
}

}  // namespace heliadapt::scenario
