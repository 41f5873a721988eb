#include "scenario/time_margins.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "scenario/internal.h"
#include "scenario/scenario.h"

namespace heliadapt::scenario {
namespace {

struct Probe {
  bool bounded = false;
  std::string divergence;
};

// Bisection between a bounded perturbation `lo` and the search limit `limit`. `geometric`
// bisects in log space (gains); otherwise on multiples of `quantum` (the simulator applies a
// delay in whole plant steps, so a finer delay would not be a different flight). `fly(p)` flies
// with perturbation p.
TimeMargin Bracket(double lo, double limit, bool geometric, double resolution, double quantum,
                   const std::function<Probe(double)>& fly) {
  TimeMargin margin;
  margin.bounded = lo;
  const Probe at_limit = fly(limit);
  if (at_limit.bounded) {
    margin.bounded = limit;
    margin.beyond_limit = true;
    return margin;
  }
  double hi = limit;
  margin.divergence = at_limit.divergence;
  auto narrow = [&] {
    if (geometric) return std::abs(std::log(hi / lo)) <= std::log1p(resolution);
    return hi - lo <= std::max(resolution * lo, 1.5 * quantum);
  };
  for (int k = 0; k < 60 && !narrow(); ++k) {
    const double mid = geometric ? std::sqrt(lo * hi) : quantum * std::round(0.5 * (lo + hi) / quantum);
    const Probe p = fly(mid);
    if (p.bounded) {
      lo = mid;
    } else {
      hi = mid, margin.divergence = p.divergence;
    }
  }
  margin.bounded = lo;
  margin.diverged = hi;
  return margin;
}

std::string Show(const TimeMargin& m, double factor, const std::string& unit, const char* relation) {
  std::ostringstream out;
  if (m.beyond_limit) {
    out << relation << " " << Fixed(m.bounded * factor, 3) << unit << " (bounded at the search limit)";
  } else {
    out << Fixed(m.bounded * factor, 3) << unit << " (diverges at " << Fixed(m.diverged * factor, 3) << unit;
    if (!m.divergence.empty()) out << ": " << m.divergence;
    out << ")";
  }
  return out.str();
}

nlohmann::json MarginJson(const TimeMargin& m) {
  nlohmann::json j = {{"bounded", m.bounded}, {"beyond_limit", m.beyond_limit}};
  j["diverged"] = m.beyond_limit ? nlohmann::json(nullptr) : nlohmann::json(m.diverged);
  if (!m.divergence.empty()) j["divergence"] = m.divergence;
  return j;
}

}  // namespace

std::string TimeMarginOptions::Validate() const {
  if (!(max_delay_s > 0.0 && max_delay_s <= 10.0)) return "max_delay: in (0, 10] s";
  if (!(max_gain > 1.0 && max_gain <= 1e3)) return "max_gain: in (1, 1000]";
  if (!(min_gain > 0.0 && min_gain < 1.0)) return "min_gain: in (0, 1)";
  if (!(resolution > 1e-6 && resolution <= 0.5)) return "resolution: in (1e-6, 0.5]";
  return {};
}

TimeMarginOptions ReadTimeMarginOptions(const ConfigNode& node) {
  TimeMarginOptions o;
  o.max_delay_s = node.GetInRange("max_delay", o.max_delay_s, 1e-9, 10.0, "the largest extra input delay flown, s");
  o.max_gain = node.GetInRange("max_gain", o.max_gain, 1.0 + 1e-9, 1e3, "the largest input gain flown, > 1");
  o.min_gain = node.GetInRange("min_gain", o.min_gain, 1e-9, 1.0 - 1e-9, "the smallest input gain flown, in (0, 1)");
  o.resolution = node.GetInRange("resolution", o.resolution, 1e-6, 0.5, "relative bracket width, in (1e-6, 0.5]");
  return o;
}

TimeDomainMargins MeasureTimeDomainMargins(const Scenario& scenario, const ControllerEntry& entry,
                                           const ControllerDesign& design, const TimeMarginOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw InputError("", 0, "margins.time_domain." + problem.substr(0, problem.find(':')), problem);
  }
  const auto start = std::chrono::steady_clock::now();
  const ScenarioConfig& config = scenario.config();
  HELIADAPT_CHECK(config.scenario.has_value(), "MeasureTimeDomainMargins needs a scenario: section");
  const model::Plant& plant = *config.sim_plant;
  const sim::SimulationOptions& base = config.scenario->options;
  TimeDomainMargins result;
  result.controller = entry.name;
  auto fly = [&](double delay_s, double gain) {
    sim::SimulationOptions o = base;
    o.input_delay_s = delay_s;
    o.input_gain = gain;
    const Eigen::VectorXd& u0 = scenario.context().operating().u0;
    o.input_gain_about = u0.size() == plant.num_inputs() ? u0 : Eigen::VectorXd(plant.NominalInput());
    const Flight flight = scenario.FlyOne(entry, design, plant, scenario.sim_x0(), o, false);
    ++result.flights;
    return Probe{!flight.result.diverged, flight.result.diverged ? flight.result.divergence_reason : ""};
  };
  result.nominal_bounded = design.ok && fly(0.0, 1.0).bounded;
  if (result.nominal_bounded) {
    const double step = base.plant_step_s;
    result.delay_s = Bracket(0.0, step * std::round(options.max_delay_s / step), false, options.resolution, step,
                             [&](double d) { return fly(d, 1.0); });
    result.gain_up = Bracket(1.0, options.max_gain, true, options.resolution, 0.0, [&](double k) { return fly(0.0, k); });
    result.gain_down =
        Bracket(1.0, options.min_gain, true, options.resolution, 0.0, [&](double k) { return fly(0.0, k); });
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string TimeDomainMargins::BriefReport() const {
  if (!nominal_bounded) return controller + ": time-domain margins: the unperturbed flight diverges (none)";
  const auto db = [](double k) { return 20.0 * std::log10(k); };
  std::ostringstream out;
  out << controller << ": time-domain margins on the nonlinear plant: input delay "
      << Show(delay_s, 1e3, " ms", ">=") << "; input gain up " << Show(gain_up, 1.0, "", ">=") << " (+"
      << Fixed(db(gain_up.bounded), 1) << " dB), down " << Show(gain_down, 1.0, "", "<=") << " ("
      << Fixed(db(gain_down.bounded), 1) << " dB); " << flights << " flights, " << Fixed(wall_time_s, 1) << " s";
  return out.str();
}

nlohmann::json TimeDomainMarginsJson(const TimeDomainMargins& m) {
  nlohmann::json j = {{"nominal_bounded", m.nominal_bounded}, {"flights", m.flights}, {"wall_time_s", m.wall_time_s}};
  if (!m.nominal_bounded) return j;
  j["input_delay_s"] = MarginJson(m.delay_s);
  j["input_gain_up"] = MarginJson(m.gain_up);
  j["input_gain_down"] = MarginJson(m.gain_down);
  return j;
}

}  // namespace heliadapt::scenario
