#include "scenario/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/units.h"
#include "scenario/internal.h"

namespace heliadapt::scenario {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The trace column that holds a tracked output as the controller saw it.
int OutputColumn(const sim::TraceTable& trace, const std::string& name) {
  const int out = trace.Find(name + "_out");
  return out >= 0 ? out : trace.Find(name);
}

WindowFigures MetricsOver(const Flight& flight, const Phase& window, bool with_effort, const model::Plant& plant) {
  WindowFigures figures;
  figures.window = window;
  const sim::TraceTable& trace = flight.result.trace;
  const double t0 = window.t0_s, t1 = window.t1_s;
  for (const auto& name : flight.commanded) {
    const int y = OutputColumn(trace, name), r = trace.Find(name + "_cmd");
    if (y < 0 || r < 0) continue;
    std::vector<double> steps;
    for (const auto& s : flight.signals) {
      if (s.name == name) steps = s.StepTimes();
    }
    OutputFigures output{name, sim::ComputeOutputMetrics(trace, y, r, steps, t0, t1), std::nullopt};
    if (const int ref = trace.Find(name + "_ref"); ref >= 0) {
      double sum = 0.0;
      int count = 0;
      for (std::size_t i = 0; i < trace.num_rows(); ++i) {
        const double t = trace.at(i, 0);
        if (t < t0 || t >= t1 || !std::isfinite(trace.at(i, ref))) continue;
        const double e = trace.at(i, y) - trace.at(i, ref);
        sum += e * e;
        ++count;
      }
      output.rms_model_error = count ? std::sqrt(sum / count) : std::numeric_limits<double>::quiet_NaN();
    }
    figures.outputs.push_back(output);
  }
  if (with_effort) {
    // Control effort (sim/metrics.h: RMS of each input's deviation from its mean, summed, in
    // the inputs' own units).
    std::vector<int> input_columns;
    for (const auto& name : plant.inputs().Names()) input_columns.push_back(trace.Find(name));
    figures.control_effort = sim::ControlEffort(trace, input_columns, t0, t1);
  }
  return figures;
}

std::vector<PositionFigures> PositionErrors(const Flight& flight, const Flight* reference,
                                            const std::vector<Phase>& windows) {
  std::vector<PositionFigures> list;
  if (!reference || !reference->simulated || !flight.simulated) return list;
  const sim::TraceTable& a = flight.result.trace;
  const sim::TraceTable& b = reference->result.trace;
  const int ax = a.Find("x"), ay = a.Find("y"), bx = b.Find("x"), by = b.Find("y");
  if (ax < 0 || ay < 0 || bx < 0 || by < 0) return list;
  const std::size_t rows = std::min(a.num_rows(), b.num_rows());
  for (const Phase& w : windows) {
    PositionFigures figures{w, 0.0, std::numeric_limits<double>::quiet_NaN()};
    for (std::size_t i = 0; i < rows; ++i) {
      const double t = a.at(i, 0);
      if (t < w.t0_s || t > w.t1_s) continue;
      const double e = std::hypot(a.at(i, ax) - b.at(i, bx), a.at(i, ay) - b.at(i, by));
      figures.max_m = std::max(figures.max_m, e);
      figures.at_end_m = e;
    }
    list.push_back(figures);
  }
  return list;
}

// Seed 000's figures for a mass step while holding altitude: the lowest point, the recovery
// (last time outside 5 % of the largest drop, and outside 2 cm) and the overshoot above the
// command after the lowest point, in % of the drop. For plants whose trace has z and z_cmd.
std::optional<AltitudeFigures> Altitude(const Flight& flight) {
  const sim::TraceTable& trace = flight.result.trace;
  const int z = trace.Find("z"), z_cmd = trace.Find("z_cmd");
  if (z < 0 || z_cmd < 0) return std::nullopt;
  AltitudeFigures figures;
  double lowest = kInfinity, t_lowest = 0.0;
  for (std::size_t i = 0; i < trace.num_rows(); ++i) {
    const double altitude = -trace.at(i, z), drop = -trace.at(i, z_cmd) - altitude;
    if (altitude < lowest) lowest = altitude, t_lowest = trace.at(i, 0);
    figures.largest_drop_m = std::max(figures.largest_drop_m, drop);
  }
  double overshoot = 0.0;
  for (std::size_t i = 0; i < trace.num_rows(); ++i) {
    const double t = trace.at(i, 0), e = std::abs(trace.at(i, z) - trace.at(i, z_cmd));
    if (e > 0.05 * figures.largest_drop_m) figures.recovery_time_5pct_s = t;
    if (e > 0.02) figures.recovery_time_2cm_s = t;
    if (t > t_lowest) overshoot = std::max(overshoot, trace.at(i, z_cmd) - trace.at(i, z));
  }
  figures.lowest_altitude_m = lowest;
  figures.overshoot_after_drop_percent = figures.largest_drop_m > 0 ? 100.0 * overshoot / figures.largest_drop_m : 0.0;
  return figures;
}

double MetricValue(const OutputFigures& figures, ClaimMetric metric) {
  const sim::OutputMetrics& m = figures.metrics;
  switch (metric) {
    case ClaimMetric::kRmsError: return m.rms_error;
    case ClaimMetric::kMaxError: return m.max_error;
    case ClaimMetric::kSteadyStateError: return m.steady_state_error;
    case ClaimMetric::kOvershoot: return m.overshoot_percent;
    case ClaimMetric::kRiseTime: return m.rise_time_s;
    case ClaimMetric::kSettlingTime: return m.settling_time_s;
    case ClaimMetric::kRmsModelError:
      return figures.rms_model_error.value_or(std::numeric_limits<double>::quiet_NaN());
    case ClaimMetric::kPositionError:
    case ClaimMetric::kPositionErrorSelf:
    case ClaimMetric::kRecoveryTime:
    case ClaimMetric::kInputSettlingTime:
    case ClaimMetric::kMaxInput: break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The trace metrics of a claim that are not among the window's figures (spec.h ClaimMetric):
// recovery time of an output, settling time and peak of an input, over `window`.
std::optional<double> TraceClaimValue(const Flight& flight, const Phase& window, const Claim& claim) {
  const sim::TraceTable& trace = flight.result.trace;
  const bool on_input = claim.metric != ClaimMetric::kRecoveryTime;
  const int y = on_input ? trace.Find(claim.input) : OutputColumn(trace, claim.output);
  const int r = on_input ? -1 : trace.Find(claim.output + "_cmd");
  if (y < 0 || (!on_input && r < 0)) return std::nullopt;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < trace.num_rows(); ++i) {
    const double t = trace.at(i, 0);
    if (t >= window.t0_s && t < window.t1_s) rows.push_back(i);
  }
  if (rows.empty()) return std::nullopt;
  const double end_value = trace.at(rows.back(), y);
  double last_outside = -1.0, peak = 0.0;
  for (const std::size_t i : rows) {
    const double v = trace.at(i, y);
    peak = std::max(peak, std::abs(v));
    const double deviation = on_input ? v - end_value : v - trace.at(i, r);
    if (!(std::abs(deviation) < claim.band)) last_outside = trace.at(i, 0);
  }
  if (claim.metric == ClaimMetric::kMaxInput) return peak;
  // Still outside the band at the window's last samples: not recovered (not settled) within the
  // window, reported as the window's length (RecoveryNotReached).
  const std::size_t last = rows.size() >= 2 && on_input ? rows[rows.size() - 2] : rows.back();
  if (last_outside >= trace.at(last, 0)) return window.t1_s - window.t0_s;
  return last_outside < 0.0 ? 0.0 : last_outside - window.t0_s;
}

std::vector<Ranking> Rank(const Verdict& verdict) {
  std::vector<Ranking> rankings;
  for (const auto& name : verdict.plotted_outputs) {
    for (const ClaimMetric metric : {ClaimMetric::kRmsError, ClaimMetric::kMaxError, ClaimMetric::kSteadyStateError}) {
      std::vector<std::pair<double, std::string>> ranked;
      for (const ControllerFigures& c : verdict.controllers) {
        if (!c.flight || !c.flight->simulated || c.flight->result.diverged) continue;
        const OutputFigures* figures = c.whole.Find(name);
        if (!figures) continue;
        const double v = std::abs(MetricValue(*figures, metric));
        if (std::isfinite(v)) ranked.emplace_back(v, c.name);
      }
      if (ranked.size() < 2) continue;
      std::sort(ranked.begin(), ranked.end());
      const double margin = ranked[1].first > 0 ? 100.0 * (1.0 - ranked[0].first / ranked[1].first) : 0.0;
      rankings.push_back({name, ClaimMetricName(metric), ranked[0].second, ranked[1].second, ranked[0].first,
                          ranked[1].first, margin});
    }
  }
  return rankings;
}

}  // namespace

const OutputFigures* WindowFigures::Find(const std::string& output) const {
  for (const OutputFigures& figures : outputs) {
    if (figures.output == output) return &figures;
  }
  return nullptr;
}

std::optional<bool> ClaimCheck::holds() const {
  if (!reduction) return std::nullopt;
  return *reduction > 0.0;
}

ClaimVerdict ClaimCheck::verdict() const {
  if (controller_diverged || baseline_diverged) {
    if (controller_diverged && baseline_diverged) return ClaimVerdict::kNotMeasured;
    return controller_diverged ? ClaimVerdict::kDoesNotHold : ClaimVerdict::kHolds;
  }
  if (!reduction || !std::isfinite(*reduction)) return ClaimVerdict::kNotMeasured;
  if (std::abs(*reduction) < kTieFraction) return ClaimVerdict::kTie;
  return *reduction > 0.0 ? ClaimVerdict::kHolds : ClaimVerdict::kDoesNotHold;
}

const char* ClaimVerdictName(ClaimVerdict verdict) {
  switch (verdict) {
    case ClaimVerdict::kHolds: return "holds";
    case ClaimVerdict::kTie: return "tie";
    case ClaimVerdict::kDoesNotHold: return "does_not_hold";
    case ClaimVerdict::kNotMeasured: return "not_measured";
  }
  return "not_measured";
}

const ControllerFigures* Verdict::Find(const std::string& name) const {
  for (const ControllerFigures& figures : controllers) {
    if (figures.name == name) return &figures;
  }
  return nullptr;
}

std::optional<double> ClaimValue(const Verdict& verdict, const std::string& controller, const Claim& claim) {
  const ControllerFigures* c = verdict.Find(controller);
  if (!c || !c->flight) return std::nullopt;
  auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
  if (claim.metric == ClaimMetric::kPositionError || claim.metric == ClaimMetric::kPositionErrorSelf) {
    const auto& list = claim.metric == ClaimMetric::kPositionError ? c->position_error : c->position_error_self;
    for (const PositionFigures& w : list) {
      if (claim.phase.empty() || w.window.name == claim.phase) return finite(w.at_end_m / kFoot_m);
    }
    return std::nullopt;
  }
  const WindowFigures* window = &c->whole;
  if (!claim.phase.empty()) {
    window = nullptr;
    for (const auto* list : {&c->phases, &c->cycles}) {
      for (const WindowFigures& w : *list) {
        if (w.window.name == claim.phase) window = &w;
      }
    }
  }
  if (!window) return std::nullopt;
  if (claim.metric == ClaimMetric::kRecoveryTime || claim.metric == ClaimMetric::kInputSettlingTime ||
      claim.metric == ClaimMetric::kMaxInput) {
    if (!c->flight->simulated) return std::nullopt;
    const auto value = TraceClaimValue(*c->flight, window->window, claim);
    return value ? finite(*value) : std::nullopt;
  }
  const OutputFigures* figures = window->Find(claim.output);
  if (!figures) return std::nullopt;
  return finite(MetricValue(*figures, claim.metric));
}

Verdict Evaluate(const Flown& flown, const ScenarioConfig& config) {
  Verdict verdict;
  verdict.flown = &flown;
  verdict.config = &config;
  const ScenarioSpec& spec = *config.scenario;
  const double duration = spec.options.duration_s;
  verdict.cycles = spec.Cycles();
  const std::vector<Phase> windows = verdict.cycles.empty() ? std::vector<Phase>{{"whole", 0.0, duration}} : verdict.cycles;
  const auto reference = flown.nominal.find(spec.position_reference);
  const Flight* reference_flight = reference != flown.nominal.end() ? &reference->second : nullptr;
  for (const ControllerEntry& entry : config.controllers) {
    ControllerFigures c;
    c.name = entry.name;
    if (flown.designs) c.design = flown.designs->Find(entry.name);
    const Flight* flight = flown.Find(entry.name);
    if (c.design && !c.design->ok) {
      verdict.failures.push_back(entry.name + ": design failed (" + c.design->failure + "): " + c.design->message);
    }
    if (flight && flight->simulated) {
      c.flight = flight;
      const model::Plant& plant = *config.sim_plant;
      c.whole = MetricsOver(*flight, {"whole", 0.0, duration + 1e-9}, true, plant);
      for (const Phase& p : spec.phases) c.phases.push_back(MetricsOver(*flight, p, true, plant));
      for (const Phase& p : verdict.cycles) c.cycles.push_back(MetricsOver(*flight, p, false, plant));
      c.position_error = PositionErrors(*flight, reference_flight, windows);
      if (spec.position_self_reference) {
        const auto self = flown.nominal.find(entry.name);
        if (self != flown.nominal.end()) c.position_error_self = PositionErrors(*flight, &self->second, windows);
      }
      if (config.sim_plant->kind() == "quadrotor") c.altitude = Altitude(*flight);
      for (const auto& name : flight->commanded) {
        auto& plotted = verdict.plotted_outputs;
        if (std::find(plotted.begin(), plotted.end(), name) == plotted.end()) plotted.push_back(name);
      }
      if (flight->result.diverged) {
        verdict.failures.push_back(entry.name + ": diverged at t = " + std::to_string(flight->result.divergence_time_s) +
                                   " s (" + flight->result.divergence_reason + ")");
      }
    }
    verdict.controllers.push_back(std::move(c));
  }
  for (const Claim& claim : spec.claims) {
    ClaimCheck check;
    check.claim = &claim;
    check.controller_value = ClaimValue(verdict, claim.controller, claim);
    check.baseline_value = ClaimValue(verdict, claim.baseline, claim);
    auto diverged = [&](const std::string& name) {
      const ControllerFigures* c = verdict.Find(name);
      return c && c->flight && c->flight->simulated && c->flight->result.diverged;
    };
    check.controller_diverged = diverged(claim.controller);
    check.baseline_diverged = diverged(claim.baseline);
    if (check.controller_value && check.baseline_value && *check.baseline_value != 0.0) {
      check.reduction = 1.0 - std::abs(*check.controller_value) / std::abs(*check.baseline_value);
    }
    verdict.claims.push_back(check);
  }
  verdict.rankings = Rank(verdict);
  return verdict;
}

}  // namespace heliadapt::scenario
