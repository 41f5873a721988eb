// report.md of a comparison: the simulated plant, the controllers' sizes and statuses, the metric
// tables per output (whole run and phases), who wins, the position errors, the quadrotor's
// altitude figures, the paper's claims, the plots and the failures.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/units.h"
#include "scenario/internal.h"
#include "scenario/report.h"
#include "scenario/report_parts.h"
#include "sim/markdown.h"

namespace heliadapt::scenario {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Who-wins margins below this are ties: metric differences of a percent are within what a
/// step of the trace interval or a rounding of the design moves.
constexpr double kTieResolutionPercent = 100.0 * kTieFraction;

// Whether a model has the servos (and their rate limits): the designs may leave them out.
std::string DescribePlant(const model::Plant& plant) {
  const nlohmann::json provenance = plant.ProvenanceJson();
  const nlohmann::json options = provenance.value("options", nlohmann::json::object());
  std::string name = provenance.value("name", std::string());
  if (name.empty() && provenance.value("kind", std::string()) == "linear") {
    // An inline plant has no parameter set: say what it is and where it was given.
    name = (provenance.value("form", std::string()) == "transfer_function" ? "transfer function at " : "linear model at ") +
           std::filesystem::path(provenance.value("file", std::string())).filename().string() + ":" +
           std::to_string(provenance.value("line", 0));
  }
  std::string text = "`" + name + "`";
  if (options.value("servos", false)) {
    text += options.value("rate_limits", false) ? " with servos and servo rate limits" : " with servos";
  } else if (options.contains("servos")) {
    text += " without servos";
  }
  return text;
}

std::string Status(const ControllerFigures& c) {
  if (c.design && !c.design->ok) return "design failed: " + c.design->failure;
  if (!c.flight) return "-";
  const sim::SimulationResult& r = c.flight->result;
  return r.diverged ? "DIVERGED at " + Fixed(r.divergence_time_s, 2) + " s: " + r.divergence_reason : "ok";
}

void Header(const Verdict& verdict, std::ostringstream& md) {
  const ScenarioConfig& config = *verdict.config;
  const ScenarioSpec& spec = *config.scenario;
  md << "# " << spec.name << "\n\n";
  if (!spec.description.empty()) md << spec.description << "\n\n";
  md << "Simulated plant: " << DescribePlant(*config.sim_plant);
  const auto perturbations = config.sim_plant->ProvenanceJson().value("perturbations", nlohmann::json::array());
  if (!perturbations.empty()) md << " and perturbations `" << perturbations.dump() << "`";
  md << "; design model: " << DescribePlant(*config.design_plant) << ". " << spec.options.duration_s
     << " s, plant step " << spec.options.plant_step_s << " s (RK4), controllers at " << spec.options.controller_rate_hz
     << " Hz";
  if (std::isfinite(spec.options.adaptation_stop_s)) md << ", adaptation stopped at " << spec.options.adaptation_stop_s << " s";
  md << ".\n\n";
  // Shortest form (6 significant digits, no padding).
  auto Plain = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  const model::Plant& plant = *config.sim_plant;
  for (const auto& [index, value] : spec.initial_state) {
    const SignalInfo& state = plant.states()[static_cast<std::size_t>(index)];
    md << "Start: " << state.name << " = " << Plain(value) << " " << state.unit
       << " (instead of the design point's).\n\n";
  }
  for (const sim::InputEvent& e : spec.options.input_events) {
    const SignalInfo& input = plant.inputs()[static_cast<std::size_t>(e.input)];
    md << "Input event on " << input.name << " from " << Plain(e.start_s) << " s"
       << (std::isfinite(e.end_s) ? " to " + Plain(e.end_s) + " s" : "") << ": the plant receives "
       << (e.factor != 1.0 ? Plain(e.factor) + " x the demand" : "the demand")
       << (e.add != 0.0 ? " + " + Plain(e.add) + " " + input.unit : "") << ".\n\n";
  }
}

void ControllersTable(const Verdict& verdict, std::ostringstream& md) {
  sim::MarkdownTable sizes({"controller", "parameters", "filter states", "control effort", "sim time [s]",
                            "wall time [s]", "x real time", "status"});
  for (const ControllerFigures& c : verdict.controllers) {
    const Flight* f = c.flight;
    const sim::SimulationResult* r = f ? &f->result : nullptr;
    sizes.AddRow({c.name, f ? std::to_string(f->num_parameters) : "-", f ? std::to_string(f->num_filter_states) : "-",
                  f ? sim::FormatSignificant(c.whole.control_effort.value_or(kNaN), 3) : "-",
                  r ? sim::FormatSignificant(r->sim_time_s, 4) : "-", r ? sim::FormatSignificant(r->wall_time_s, 3) : "-",
                  r ? sim::FormatSignificant(r->wall_time_s > 0 ? r->sim_time_s / r->wall_time_s : 0.0, 3) : "-",
                  Status(c)});
  }
  md << "## Controllers\n\n" << sizes.ToString() << "\n";
  for (const ControllerFigures& c : verdict.controllers) {
    if (!c.flight || !c.flight->facts.servo_compensation) continue;
    const std::string pole = sim::FormatSignificant(c.flight->facts.servo_compensation->pole_rad_s, 3);
    md << "`" << c.name << "` drives the servos through a lead (sim/servo_compensation.h): they look like " << pole
       << "^2 / (s + " << pole << ")^2 to its design; its filter states include the lead's two per input.\n\n";
  }
}

// The unit an output is shown in: its command's (ft/s files report ft/s), else SI.
std::pair<std::string, double> ShownUnit(const Verdict& verdict, const std::string& output) {
  for (const sim::CommandSignal& command : verdict.config->scenario->commands) {
    if (command.name != output) continue;
    if (const auto factor = DisplayFactor(command.display_unit)) return {command.display_unit, *factor};
  }
  return {SignalUnit(*verdict.config->design_plant, output), 1.0};
}

void OutputTables(const Verdict& verdict, std::ostringstream& md) {
  const ScenarioSpec& spec = *verdict.config->scenario;
  for (const auto& name : verdict.plotted_outputs) {
    md << "## Output `" << name << "`\n\n";
    const auto [unit, factor] = ShownUnit(verdict, name);
    const std::string u = " [" + unit + "]";
    auto table_for = [&](const std::string& window_name, auto window_of) {
      sim::MarkdownTable table({"controller", "rms error" + u, "max error" + u, "steady-state error" + u,
                                "overshoot [%]", "rise [s]", "settling [s]", "rms vs reference model" + u});
      int rows = 0;
      for (const ControllerFigures& c : verdict.controllers) {
        const WindowFigures* w = c.flight ? window_of(c) : nullptr;
        const OutputFigures* x = w ? w->Find(name) : nullptr;
        if (!x) continue;
        const sim::OutputMetrics& m = x->metrics;
        auto shown = [factor](double v) { return sim::FormatSignificant(v / factor, 3); };
        table.AddRow({c.name, shown(m.rms_error), shown(m.max_error), shown(m.steady_state_error),
                      sim::FormatSignificant(m.overshoot_percent, 3), sim::FormatSignificant(m.rise_time_s, 3),
                      m.settled ? sim::FormatSignificant(m.settling_time_s, 3) : "not settled",
                      shown(x->rms_model_error.value_or(kNaN))});
        ++rows;
      }
      if (rows) md << "**" << window_name << "**\n\n" << table.ToString() << "\n";
    };
    table_for("whole run", [](const ControllerFigures& c) -> const WindowFigures* { return &c.whole; });
    for (std::size_t k = 0; k < spec.phases.size(); ++k) {
      const Phase& p = spec.phases[k];
      // A single phase over the whole run would repeat the table above.
      if (spec.phases.size() == 1 && p.t0_s <= 0.0 && p.t1_s >= spec.options.duration_s) continue;
      table_for("phase " + p.name + " (" + Fixed(p.t0_s, 0) + "-" + Fixed(p.t1_s, 0) + " s)",
                [k](const ControllerFigures& c) -> const WindowFigures* {
                  return k < c.phases.size() ? &c.phases[k] : nullptr;
                });
    }
  }
}

// Each input's RMS deviation from its mean over the whole run, in the input's own unit.
void EffortTable(const Verdict& verdict, std::ostringstream& md) {
  const model::Plant& plant = *verdict.config->sim_plant;
  std::vector<std::string> header = {"controller"};
  for (const SignalInfo& input : plant.inputs().signals()) header.push_back(input.name + " [" + input.unit + "]");
  sim::MarkdownTable table(header);
  int rows = 0;
  for (const ControllerFigures& c : verdict.controllers) {
    if (!c.flight) continue;
    const sim::TraceTable& trace = c.flight->result.trace;
    std::vector<int> columns;
    for (const auto& name : plant.inputs().Names()) columns.push_back(trace.Find(name));
    table.AddRow(c.name, sim::InputEfforts(trace, columns, 0.0, verdict.config->scenario->options.duration_s + 1e-9), 3);
    ++rows;
  }
  if (rows) md << "## Control effort per input (RMS deviation from its mean, whole run)\n\n" << table.ToString() << "\n";
}

// Per controller and input: the demand's range against the plant's limits, how often it left
// them, by how much, how fast it moved, and how often the actuator ran at its rate limit.
void ActuatorTable(const Verdict& verdict, std::ostringstream& md) {
  const bool saturating = verdict.config->scenario->options.saturate_inputs;
  sim::MarkdownTable table({"controller", "input", "demand min", "demand max", "limits", "beyond limits [% of time]",
                            "peak beyond [% of range]", "rms rate [1/s]", "rate-limited [% of time]"});
  std::vector<std::string> flagged;
  for (const ControllerFigures& c : verdict.controllers) {
    if (!c.flight) continue;
    for (const sim::InputUsage& u : c.flight->result.input_usage) {
      const bool bounded = std::isfinite(u.lower_limit) || std::isfinite(u.upper_limit);
      table.AddRow({c.name, u.name, sim::FormatSignificant(u.min_demand, 3), sim::FormatSignificant(u.max_demand, 3),
                    bounded ? "[" + sim::FormatSignificant(u.lower_limit, 3) + ", " + sim::FormatSignificant(u.upper_limit, 3) + "]"
                            : "none",
                    sim::FormatSignificant(100.0 * u.fraction_beyond(), 3), sim::FormatSignificant(100.0 * u.peak_excess(), 3),
                    sim::FormatSignificant(u.rms_rate(), 3),
                    std::isfinite(u.rate_limit) ? sim::FormatSignificant(100.0 * u.fraction_rate_limited(), 3) + " (limit " +
                                                      sim::FormatSignificant(u.rate_limit, 3) + "/s)"
                                                : "no rate limit"});
    }
    if (const std::string beyond = DemandsBeyondLimits(c.flight->result); !beyond.empty()) {
      flagged.push_back("**`" + c.name + "` demands beyond the input limits**: " + beyond + ".");
    }
  }
  md << "## Actuator use (the controllers' demands, before saturation)\n\n";
  md << (saturating ? "The simulator saturates the inputs at the plant's limits.\n\n"
                    : "**Input saturation is off in this scenario** (`simulation.saturate_inputs: false`): demands "
                      "beyond the limits reach the plant.\n\n");
  for (const std::string& line : flagged) md << line << "\n\n";
  md << table.ToString() << "\n";
}

void PositionTables(const Verdict& verdict, std::ostringstream& md) {
  const ScenarioSpec& spec = *verdict.config->scenario;
  auto position_table = [&](bool self, const std::string& title) {
    sim::MarkdownTable table({"controller", "window", "max [ft]", "at end [ft]"});
    for (const ControllerFigures& c : verdict.controllers) {
      for (const PositionFigures& w : self ? c.position_error_self : c.position_error) {
        table.AddRow({c.name, w.window.name, sim::FormatSignificant(w.max_m / kFoot_m, 3),
                      sim::FormatSignificant(w.at_end_m / kFoot_m, 3)});
      }
    }
    md << "## " << title << "\n\n" << table.ToString() << "\n";
  };
  if (verdict.flown->nominal.count(spec.position_reference)) {
    position_table(false, "Horizontal position error against the nominal path (" + spec.position_reference +
                              " on the design model)");
  }
  if (spec.position_self_reference) {
    position_table(true, "Horizontal displacement by the plant error (each controller against itself on the design model)");
  }
}

void AltitudeTable(const Verdict& verdict, std::ostringstream& md) {
  if (verdict.config->sim_plant->kind() != "quadrotor") return;
  sim::MarkdownTable table({"controller", "lowest altitude [m]", "largest drop [m]", "recovery to 5 % [s]",
                            "recovery to 2 cm [s]", "overshoot after the drop [%]"});
  for (const ControllerFigures& c : verdict.controllers) {
    if (!c.altitude) continue;
    const AltitudeFigures& a = *c.altitude;
    table.AddRow(c.name, {a.lowest_altitude_m, a.largest_drop_m, a.recovery_time_5pct_s, a.recovery_time_2cm_s,
                          a.overshoot_after_drop_percent},
                 4);
  }
  md << "## Altitude\n\n" << table.ToString() << "\n";
}

// The time-domain margins flown on the nonlinear plant, one row per controller.
void TimeMarginsTable(const Verdict& verdict, std::ostringstream& md) {
  if (verdict.time_margins.empty()) return;
  md << "## Time-domain margins on the nonlinear plant\n\nThe extra delay at every plant input, and the gains on "
        "every input's deviation from trim, at which the closed loop first diverges (bisection; the largest "
        "bounded value, then where it diverged).\n\n";
  sim::MarkdownTable table({"controller", "input delay [ms]", "gain up", "gain down", "flights"});
  auto show = [](const TimeMargin& m, double factor, const char* relation = ">= ") {
    if (m.beyond_limit) return relation + sim::FormatSignificant(m.bounded * factor, 3) + " (search limit)";
    return sim::FormatSignificant(m.bounded * factor, 3) + " (diverges " + sim::FormatSignificant(m.diverged * factor, 3) + ")";
  };
  for (const TimeDomainMargins& m : verdict.time_margins) {
    if (!m.nominal_bounded) {
      table.AddRow({m.controller, "diverges unperturbed", "-", "-", std::to_string(m.flights)});
      continue;
    }
    table.AddRow({m.controller, show(m.delay_s, 1e3), show(m.gain_up, 1.0), show(m.gain_down, 1.0, "<= "),
                  std::to_string(m.flights)});
  }
  md << table.ToString() << "\n";
}

// A controller's name, marked when its demand left the input limits (a claim it wins that way
// is not one a vehicle would show).
std::string BeyondMark(const Verdict& verdict, const std::string& name) {
  const ControllerFigures* c = verdict.Find(name);
  const bool beyond = c && c->flight && !DemandsBeyondLimits(c->flight->result).empty();
  return beyond ? name + " (demand beyond limits)" : name;
}

std::string VerdictText(ClaimVerdict verdict) {
  switch (verdict) {
    case ClaimVerdict::kHolds: return "holds";
    case ClaimVerdict::kTie: return "tie (under " + Fixed(kTieResolutionPercent, 0) + " %)";
    case ClaimVerdict::kDoesNotHold: return "does not hold";
    case ClaimVerdict::kNotMeasured: return "n/a";
  }
  return "n/a";
}

// A claim's value in the table: a recovery or settling time equal to its window's length is
// "not in N s" (it did not recover within the window).
std::string ClaimValueText(const Verdict& verdict, const Claim& claim, std::optional<double> value, double factor) {
  if (value && (claim.metric == ClaimMetric::kRecoveryTime || claim.metric == ClaimMetric::kInputSettlingTime)) {
    double length = verdict.config->scenario->options.duration_s;
    for (const Phase& p : verdict.config->scenario->phases) {
      if (p.name == claim.phase) length = p.t1_s - p.t0_s;
    }
    if (*value >= length) return "not in " + sim::FormatSignificant(length, 3) + " s";
  }
  return sim::FormatSignificant(value.value_or(kNaN) / factor, 3);
}

void ClaimsTable(const Verdict& verdict, std::ostringstream& md) {
  if (verdict.claims.empty()) return;
  md << "## The paper's claims on our model\n\n";
  sim::MarkdownTable table({"claim", "metric", "controller", "baseline", "ours", "baseline value", "reduction [%]",
                            "verdict", "paper"});
  for (const ClaimCheck& check : verdict.claims) {
    const Claim& c = *check.claim;
    // Errors of an output are shown in the output's unit (as its tables); percentages, times and
    // position errors as the metric defines them.
    const bool output_error = !c.output.empty() && (c.metric == ClaimMetric::kRmsError || c.metric == ClaimMetric::kMaxError ||
                                                    c.metric == ClaimMetric::kSteadyStateError ||
                                                    c.metric == ClaimMetric::kRmsModelError);
    auto [unit, factor] = output_error ? ShownUnit(verdict, c.output) : std::pair<std::string, double>{"", 1.0};
    if (c.metric == ClaimMetric::kRecoveryTime || c.metric == ClaimMetric::kInputSettlingTime) unit = "s";
    if (c.metric == ClaimMetric::kMaxInput) {
      const model::Plant& plant = *verdict.config->sim_plant;
      unit = plant.inputs()[static_cast<std::size_t>(plant.inputs().Find(c.input))].unit;
    }
    const std::string signal = !c.output.empty() ? c.output : c.input;
    table.AddRow({c.text,
                  std::string(ClaimMetricName(c.metric)) + (signal.empty() ? "" : " of " + signal) +
                      (unit.empty() || unit == "1" ? "" : " [" + unit + "]") + (c.phase.empty() ? "" : ", " + c.phase),
                  BeyondMark(verdict, c.controller), BeyondMark(verdict, c.baseline),
                  ClaimValueText(verdict, c, check.controller_value, factor) + (check.controller_diverged ? " (diverged)" : ""),
                  ClaimValueText(verdict, c, check.baseline_value, factor) + (check.baseline_diverged ? " (diverged)" : ""),
                  sim::FormatSignificant(check.reduction ? 100.0 * *check.reduction : kNaN, 3),
                  VerdictText(check.verdict()), c.paper});
  }
  md << table.ToString() << "\n";
}

}  // namespace

std::string StagesMarkdown(const Scenario& scenario, const MfdStage& mfd, const Designs& designs) {
  std::ostringstream md;
  const model::Plant& plant = *scenario.config().design_plant;
  const OperatingModel& at = scenario.points().front();
  md << "## Design point\n\n";
  if (!scenario.trims().empty()) {
    const trim::TrimResult& trim = scenario.trims().front();
    md << "Trim (" << trim.maneuver << "): " << trim.BriefReport() << "\n\n";
  }
  sim::MarkdownTable inputs({"input", "trim value", "unit"});
  for (std::size_t i = 0; i < plant.inputs().size(); ++i) {
    inputs.AddRow({plant.inputs()[i].name, sim::FormatSignificant(at.u0[static_cast<Eigen::Index>(i)], 5),
                   plant.inputs()[i].unit});
  }
  md << inputs.ToString() << "\n";
  const linearize::LinearModel& model = at.linear.model;
  md << "## Linear model\n\n" << at.linear.summary.BriefReport() << "\n\nStates (" << model.num_states()
     << "): " << JoinNames(model.states.Names()) << "; outputs: " << JoinNames(model.outputs.Names()) << ".\n\n";
  md << "## Coprime MFD and compensators\n\n" << mfd.analysis.summary.BriefReport() << "\n\n";
  if (mfd.square) {
    md << "Transmission zeros of T Z_p:";
    const Eigen::VectorXcd& zeros = mfd.analysis.transmission_zeros.zeros;
    for (Eigen::Index i = 0; i < zeros.size(); ++i) {
      md << (i ? ", " : " ") << sim::FormatSignificant(zeros[i].real(), 3);
      if (zeros[i].imag() != 0.0) md << (zeros[i].imag() > 0 ? " + " : " - ") << sim::FormatSignificant(std::abs(zeros[i].imag()), 3) << "i";
    }
    md << "; least stable real part " << sim::FormatSignificant(mfd.worst_real_part, 3)
       << (mfd.corners.empty() ? "" : " over the uncertainty box") << ".\n\n";
  }
  md << "## Designs\n\n";
  for (const ControllerDesign& design : designs.controllers) {
    std::string summary = design.ok ? design.summary : "DESIGN FAILED (" + design.failure + "): " + design.message;
    std::replace(summary.begin(), summary.end(), '\n', ' ');
    md << "- `" << design.name << "`: " << summary << "\n";
  }
  md << "\n";
  return md.str();
}

std::string WinnersTable(const Verdict& verdict) {
  sim::MarkdownTable table({"output", "metric", "best", "value", "runner-up", "value ", "margin [%]"});
  for (const Ranking& r : verdict.rankings) {
    const bool tie = r.margin_percent < kTieResolutionPercent;
    // Every ranked metric is an error of the output: shown in the output's unit, as the tables above.
    const auto [unit, factor] = ShownUnit(verdict, r.output);
    const std::string suffix = unit.empty() || unit == "1" ? "" : " " + unit;
    auto shown = [&, factor = factor](double v) { return sim::FormatSignificant(v / factor, 3) + suffix; };
    table.AddRow({r.output, r.metric, tie ? "tie: " + r.best + ", " + r.runner_up : r.best, shown(r.best_value),
                  r.runner_up, shown(r.runner_up_value), sim::FormatSignificant(r.margin_percent, 3)});
  }
  return table.ToString();
}

std::string ReportMarkdown(const Verdict& verdict, const WrittenReports& written) {
  std::ostringstream md;
  Header(verdict, md);
  ControllersTable(verdict, md);
  OutputTables(verdict, md);
  if (!verdict.rankings.empty()) {
    md << "## Who wins (whole run; margin = how much smaller than the runner-up; under "
       << kTieResolutionPercent << " % is a tie)\n\n"
       << WinnersTable(verdict) << "\n";
  }
  EffortTable(verdict, md);
  ActuatorTable(verdict, md);
  PositionTables(verdict, md);
  AltitudeTable(verdict, md);
  TimeMarginsTable(verdict, md);
  ClaimsTable(verdict, md);
  if (!written.plots.empty()) {
    md << "## Plots\n\n";
    for (const auto& file : written.plots) md << "![" << file.string() << "](" << file.string() << ")\n\n";
  }
  if (!verdict.failures.empty()) {
    md << "## Failures\n\n";
    for (const auto& f : verdict.failures) md << "- " << f << "\n";
  }
  return md.str();
}

}  // namespace heliadapt::scenario
