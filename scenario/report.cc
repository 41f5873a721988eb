#include "scenario/report.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/report.h"
#include "core/units.h"
#include "design/gain_file.h"
#include "design/mat_export.h"
#include "scenario/internal.h"
#include "scenario/report_parts.h"
#include "sim/markdown.h"

namespace heliadapt::scenario {
namespace {

nlohmann::json Number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }
nlohmann::json Number(const std::optional<double>& value) { return value ? Number(*value) : nlohmann::json(nullptr); }

nlohmann::json WindowJson(const WindowFigures& window) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const OutputFigures& figures : window.outputs) {
    nlohmann::json m = figures.metrics.ToJson();
    if (figures.rms_model_error) m["rms_model_error"] = Number(*figures.rms_model_error);
    metrics[figures.output] = m;
  }
  return metrics;
}

nlohmann::json PositionJson(const std::vector<PositionFigures>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const PositionFigures& w : list) {
    out.push_back({{"name", w.window.name}, {"start", w.window.t0_s}, {"end", w.window.t1_s}, {"max_m", w.max_m},
                   {"max_ft", w.max_m / kFoot_m}, {"at_end_m", Number(w.at_end_m)},
                   {"at_end_ft", Number(w.at_end_m / kFoot_m)}});
  }
  return out;
}

void FlightJson(const ControllerFigures& c, const model::Plant& plant, const std::filesystem::path& out_dir,
                nlohmann::json* entry) {
  const Flight& flight = *c.flight;
  const sim::SimulationResult& r = flight.result;
  nlohmann::json& e = *entry;
  e["simulated"] = true;
  e["trace_file"] = (out_dir / "traces" / (c.name + ".csv")).string();
  e["diverged"] = r.diverged;
  if (r.diverged) {
    e["divergence"] = {{"time_s", r.divergence_time_s}, {"reason", r.divergence_reason},
                       {"state", VectorToJson(r.divergence_state)}, {"state_names", plant.states().Names()}};
  }
  e["sim_time_s"] = r.sim_time_s;
  nlohmann::json usage = nlohmann::json::object();
  for (const sim::InputUsage& u : r.input_usage) {
    usage[u.name] = {{"min_demand", Number(u.min_demand)},       {"max_demand", Number(u.max_demand)},
                     {"lower_limit", Number(u.lower_limit)},     {"upper_limit", Number(u.upper_limit)},
                     {"fraction_beyond_limits", u.fraction_beyond()}, {"peak_excess_of_range", u.peak_excess()},
                     {"rms_rate_per_s", u.rms_rate()}};
    if (std::isfinite(u.rate_limit)) {
      usage[u.name]["rate_limit_per_s"] = u.rate_limit;
      usage[u.name]["fraction_rate_limited"] = u.fraction_rate_limited();
    }
  }
  e["input_usage"] = usage;
  e["wall_time_s"] = r.wall_time_s;
  e["real_time_factor"] = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  e["num_parameters"] = flight.num_parameters;
  e["num_filter_states"] = flight.num_filter_states;
  const ControllerFacts& facts = flight.facts;
  if (facts.servo_compensation) e["servo_compensation"] = facts.servo_compensation->ToJson();
  if (facts.num_trim_parameters) e["num_trim_parameters"] = *facts.num_trim_parameters;
  if (facts.realized_filter_states) e["realized_filter_states"] = *facts.realized_filter_states;
  if (facts.unmeasured_design_states) e["unmeasured_design_states"] = *facts.unmeasured_design_states;
  e["adaptive"] = flight.adaptive;
  e["tracked_outputs"] = flight.tracked;
  e["commanded_outputs"] = flight.commanded;
  e["metrics"] = WindowJson(c.whole);
  e["control_effort"] = Number(c.whole.control_effort);
  nlohmann::json phases = nlohmann::json::array();
  for (const WindowFigures& p : c.phases) {
    phases.push_back({{"name", p.window.name}, {"start", p.window.t0_s}, {"end", p.window.t1_s},
                      {"metrics", WindowJson(p)}, {"control_effort", Number(p.control_effort)}});
  }
  e["phases"] = phases;
  if (!c.cycles.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const WindowFigures& p : c.cycles) {
      list.push_back({{"name", p.window.name}, {"start", p.window.t0_s}, {"end", p.window.t1_s}, {"metrics", WindowJson(p)}});
    }
    e["cycles"] = list;
  }
  if (!c.position_error.empty()) e["position_error"] = PositionJson(c.position_error);
  if (!c.position_error_self.empty()) e["position_error_self"] = PositionJson(c.position_error_self);
  if (c.altitude) {
    e["lowest_altitude_m"] = c.altitude->lowest_altitude_m;
    e["largest_drop_m"] = c.altitude->largest_drop_m;
    e["recovery_time_5pct_s"] = c.altitude->recovery_time_5pct_s;
    e["recovery_time_2cm_s"] = c.altitude->recovery_time_2cm_s;
    e["overshoot_after_drop_percent"] = c.altitude->overshoot_after_drop_percent;
  }
  e["learned"] = flight.learned;
  e["trim_estimate"] = VectorToJson(flight.trim_estimate);
}

nlohmann::json ClaimsJson(const Verdict& verdict) {
  nlohmann::json claims = nlohmann::json::array();
  for (const ClaimCheck& check : verdict.claims) {
    const Claim& claim = *check.claim;
    const std::optional<bool> holds = check.holds();
    claims.push_back({{"text", claim.text}, {"metric", ClaimMetricName(claim.metric)}, {"output", claim.output},
                      {"phase", claim.phase}, {"controller", claim.controller}, {"baseline", claim.baseline},
                      {"paper", claim.paper}, {"controller_value", Number(check.controller_value)},
                      {"baseline_value", Number(check.baseline_value)},
                      {"reduction_percent", check.reduction ? Number(100.0 * *check.reduction) : nlohmann::json(nullptr)},
                      {"holds_directionally", holds ? nlohmann::json(*holds) : nlohmann::json(nullptr)},
                      {"verdict", ClaimVerdictName(check.verdict())}});
    claims.back()["controller_diverged"] = check.controller_diverged;
    claims.back()["baseline_diverged"] = check.baseline_diverged;
    if (!claim.input.empty()) claims.back()["input"] = claim.input;
    if (claim.band > 0.0) claims.back()["band"] = claim.band;
  }
  return claims;
}

}  // namespace

nlohmann::json DesignReportJson(const ControllerDesign& design) {
  if (!design.loaded_from.empty()) return {{"loaded_from", design.loaded_from.string()}};
  if (design.points.empty()) return nlohmann::json::object();
  // A schedule's points carry their schedule value; a single design point does not.
  if (!design.points.front().point.schedule_value) return design.points.front().report;
  nlohmann::json points = nlohmann::json::array();
  for (const auto& point : design.points) points.push_back(point.report);
  return {{"points", points}};
}

nlohmann::json ComplexToJson(const Eigen::VectorXcd& values) {
  nlohmann::json list = nlohmann::json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) list.push_back({values[i].real(), values[i].imag()});
  return list;
}

nlohmann::json HoverJson(const HoverCheck& hover) {
  return {{"feasible", hover.feasible},
          {"thrust_to_weight", hover.thrust_to_weight},
          {"hover_command", hover.hover_command},
          {"command_max", hover.command_max},
          {"hover_throttle_percent", hover.hover_throttle_percent},
          {"mass_ratio", hover.mass_ratio},
          {"message", hover.message}};
}

nlohmann::json CompareJson(const Verdict& verdict, const std::filesystem::path& out_dir, const WrittenReports* written) {
  const ScenarioConfig& config = *verdict.config;
  const ScenarioSpec& spec = *config.scenario;
  const Flown& flown = *verdict.flown;
  nlohmann::json report = nlohmann::json::object();
  if (flown.hover.checked) report["hover_feasibility"] = HoverJson(flown.hover);
  if (!flown.hover.feasible) {
    report["scenario"] = {{"name", spec.name}, {"plant", config.sim_plant->ProvenanceJson()}};
    report["controllers"] = nlohmann::json::object();
    return report;
  }
  nlohmann::json controllers = nlohmann::json::object();
  for (const ControllerFigures& c : verdict.controllers) {
    const bool ok = c.design && c.design->ok;
    nlohmann::json entry = {{"design_ok", ok}, {"design", c.design ? DesignReportJson(*c.design) : nlohmann::json::object()}};
    const ControllerEntry* e = config.FindController(c.name);
    if (ok && c.design->gains && c.design->loaded_from.empty() && e && !e->gain_file.empty()) {
      entry["gain_file"] = (out_dir / e->gain_file).string();
    }
    if (!ok) {
      if (c.design) entry["design_failure"] = {{"kind", c.design->failure}, {"message", c.design->message}};
      entry["diverged"] = false;
      entry["simulated"] = false;
    } else if (c.flight) {
      FlightJson(c, *config.sim_plant, out_dir, &entry);
    }
    for (const TimeDomainMargins& m : verdict.time_margins) {
      if (m.controller == c.name) entry["time_domain_margins"] = TimeDomainMarginsJson(m);
    }
    controllers[c.name] = entry;
  }
  const double stop = spec.options.adaptation_stop_s;
  report["scenario"] = {{"name", spec.name},
                        {"description", spec.description},
                        {"duration_s", spec.options.duration_s},
                        {"adaptation_stop_s", Number(stop)},
                        {"plant", config.sim_plant->ProvenanceJson()},
                        {"design_model", config.design_plant->ProvenanceJson()},
                        {"measured", sim::MeasuredLayout(*config.sim_plant, spec.options).Names()},
                        {"plant_step_s", spec.options.plant_step_s},
                        {"controller_rate_hz", spec.options.controller_rate_hz}};
  report["controllers"] = controllers;
  report["claims"] = ClaimsJson(verdict);
  nlohmann::json plots = nlohmann::json::array();
  if (written) {
    for (const auto& path : written->plots) plots.push_back((out_dir / path).string());
    report["report_markdown"] = (out_dir / written->report_markdown).string();
  }
  report["plots"] = plots;
  if (!verdict.rankings.empty()) report["winners_markdown"] = WinnersTable(verdict);
  return report;
}

std::vector<std::pair<std::string, std::filesystem::path>> WriteGainFiles(const Designs& designs,
                                                                          const ScenarioConfig& config,
                                                                          const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, std::filesystem::path>> written;
  for (const ControllerDesign& design : designs.controllers) {
    const ControllerEntry* entry = config.FindController(design.name);
    if (!design.ok || !design.gains || !design.loaded_from.empty() || !entry || entry->gain_file.empty()) continue;
    design::WriteGainFile(dir / entry->gain_file, *design.gains);
    if (!entry->mat_file.empty()) design::WriteGainFileMat(dir / entry->mat_file, *design.gains);
    written.emplace_back(design.name, std::filesystem::path(entry->gain_file));
  }
  return written;
}

WrittenReports WriteReports(const Verdict& verdict, const std::filesystem::path& dir, const std::string& stages) {
  WrittenReports written;
  std::filesystem::create_directories(dir / "traces");
  for (const ControllerFigures& c : verdict.controllers) {
    if (!c.flight) continue;
    const std::filesystem::path path = std::filesystem::path("traces") / (c.name + ".csv");
    c.flight->result.trace.WriteCsv(dir / path);
    written.traces.push_back(path);
  }
  written.plots = WritePlots(verdict, dir);
  written.report_markdown = "report.md";
  std::string markdown = ReportMarkdown(verdict, written);
  if (!stages.empty()) {
    // The stages go after the title and description, before the comparison's sections.
    const auto first_section = markdown.find("\n## ");
    markdown.insert(first_section == std::string::npos ? markdown.size() : first_section + 1, stages);
  }
  WriteFileAtomically(dir / written.report_markdown, markdown);
  return written;
}

std::string MarginsSummary(const Designs& designs) {
  std::string text;
  for (const ControllerDesign& d : designs.controllers) {
    if (d.margins.empty()) continue;
    // The point whose worst plant-input channel has the smallest gain margin.
    const design::MarginAnalysis* worst = &d.margins.front();
    double worst_gm = std::numeric_limits<double>::infinity();
    for (const design::MarginAnalysis& m : d.margins) {
      if (!m.ok()) {
        worst = &m;
        break;
      }
      if (const double gm = design::CheckTargets(m).gain_margin_db; gm < worst_gm) worst_gm = gm, worst = &m;
    }
    text += d.name + ": " + design::MarginsOneLine(*worst);
    if (d.margins.size() > 1) text += " (the worst of " + std::to_string(d.margins.size()) + " design points)";
    text += "\n";
  }
  return text;
}

std::string SummaryText(const Verdict& verdict, const WrittenReports& written, const std::filesystem::path& out_dir) {
  std::ostringstream summary;
  for (const ControllerFigures& c : verdict.controllers) {
    if (c.design && !c.design->ok) {
      summary << c.name << ": DESIGN FAILED (" << c.design->failure << ") " << c.design->message << "\n";
    } else if (c.flight) {
      summary << c.name << ": " << c.flight->result.BriefReport() << "\n";
      if (const std::string beyond = DemandsBeyondLimits(c.flight->result); !beyond.empty()) {
        summary << c.name << ": DEMAND BEYOND THE INPUT LIMITS: " << beyond << "\n";
      }
    }
  }
  summary << "wrote " << (out_dir / written.report_markdown).string() << ", " << written.plots.size()
          << " plots, traces in " << (out_dir / "traces").string();
  return summary.str();
}

nlohmann::json TrimJson(const Scenario& scenario) {
  const ScenarioConfig& config = scenario.config();
  if (!config.operating || !config.operating->trim) return nullptr;
  return trim::TrimReportJson(*config.operating->trim, scenario.trims(), *config.design_plant);
}

}  // namespace heliadapt::scenario
