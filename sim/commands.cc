#include "sim/commands.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "core/units.h"

namespace heliadapt::sim {

double CommandSignal::Evaluate(double t_s) const {
  // Steps and ramps act in time order on the running level; a ramp still under way ends the
  // scan (events are not meant to overlap a ramp).
  double level = initial;
  std::size_t i_step = 0, i_ramp = 0;
  constexpr double kNever = std::numeric_limits<double>::infinity();
  while (true) {
    const double t_step = i_step < steps.size() ? steps[i_step].first : kNever;
    const double t_ramp = i_ramp < ramps.size() ? ramps[i_ramp].t0_s : kNever;
    if (std::min(t_step, t_ramp) > t_s) break;
    if (t_step <= t_ramp) {
      level = steps[i_step++].second;
      continue;
    }
    const Ramp& ramp = ramps[i_ramp++];
    if (t_s >= ramp.t1_s) {
      level = ramp.value;
      continue;
    }
    level += (ramp.value - level) * (t_s - ramp.t0_s) / (ramp.t1_s - ramp.t0_s);
    break;
  }
  for (const auto& sine : sines) {
    if (t_s >= sine.start_s) {
      level += sine.amplitude *
               std::sin(2.0 * std::numbers::pi * (t_s - sine.start_s) / sine.period_s + sine.phase_rad);
    }
  }
  return level;
}

std::vector<double> CommandSignal::StepTimes() const {
  std::vector<double> times;
  for (const auto& step : steps) times.push_back(step.first);
  return times;
}

void CommandSet::Evaluate(double t_s, Eigen::VectorXd* command) const {
  for (int i = 0; i < size(); ++i) (*command)[i] = signals_[i].Evaluate(t_s);
}

double UnitToSi(const std::string& unit, const ConfigNode& where) {
  const Unit* found = FindUnit(unit);
  if (found == nullptr) throw where.Error("unit", "unknown unit '" + unit + "': expected " + UnitNames({}, " or "));
  return found->to_si;
}

namespace {

// A commanded value (SI) beyond this is a typing error, not a command a plant can follow.
double CommandMagnitude(const std::string& si_unit) {
  if (si_unit == "m/s") return 1e3;
  if (si_unit == "m") return 1e7;
  if (si_unit == "rad") return 1e3;
  if (si_unit == "rad/s") return 1e4;
  return 1e6;
}

double CheckedCommand(const ConfigNode& where, const std::string& key, double value_si, const std::string& si_unit) {
  const double bound = CommandMagnitude(si_unit);
  if (!(std::abs(value_si) <= bound)) {
    std::ostringstream message;
    message << "commanded value " << value_si << " " << si_unit << " (SI) is out of range: expected a magnitude up to "
            << bound << " " << si_unit;
    throw where.Error(key, message.str());
  }
  return value_si;
}

}  // namespace

CommandSet ReadCommands(const ConfigNode& commands, const SignalLayout& outputs) {
  std::vector<CommandSignal> signals;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const ConfigNode entry = commands.Child(outputs[i].name);
    CommandSignal signal;
    signal.name = outputs[i].name;
    signal.display_unit = entry.Get<std::string>("unit", outputs[i].unit);
    const double scale = UnitToSi(signal.display_unit, entry);
    // The unit must be one of the output's quantity unless the output is dimensionless or in a
    // unit of no quantity of the table (a blended output, whose values take any unit's factor).
    const std::string& si_unit = outputs[i].unit;
    if (si_unit != "1" && FindUnit(si_unit) != nullptr && FindUnit(signal.display_unit)->si_unit != si_unit) {
      throw entry.Error("unit", "unit '" + signal.display_unit + "' is not a unit of " + si_unit + " (output '" +
                                    signal.name + "' is in " + si_unit + ")");
    }
    signal.initial = CheckedCommand(entry, "initial", scale * entry.Get<double>("initial", 0.0), si_unit);
    if (auto steps = entry.OptionalChild("steps")) {
      for (const ConfigNode& step : steps->Elements()) {
        const auto pair = step.As<std::vector<double>>();
        if (pair.size() != 2 || pair[0] < 0.0) throw step.Error("", "expected [time_s >= 0, value]");
        signal.steps.emplace_back(pair[0], CheckedCommand(step, "", scale * pair[1], si_unit));
      }
    }
    if (auto ramps = entry.OptionalChild("ramps")) {
      for (const ConfigNode& ramp : ramps->Elements()) {
        const auto triple = ramp.As<std::vector<double>>();
        if (triple.size() != 3 || !(triple[1] > triple[0]) || triple[0] < 0.0) {
          throw ramp.Error("", "expected [t0_s, t1_s > t0_s, value at t1]");
        }
        signal.ramps.push_back({triple[0], triple[1], CheckedCommand(ramp, "", scale * triple[2], si_unit)});
      }
    }
    if (auto sine = entry.OptionalChild("sine")) {
      // One sinusoid, or a list of them summed.
      const std::vector<ConfigNode> terms = sine->IsSequence() ? sine->Elements() : std::vector<ConfigNode>{*sine};
      for (const ConfigNode& term : terms) {
        Sinusoid s;
        s.amplitude = CheckedCommand(term, "amplitude", scale * term.Get<double>("amplitude"), si_unit);
        s.period_s = term.GetInRange("period_s", 1e-3, 1e6, "a period in seconds, > 0");
        s.phase_rad = term.Get<double>("phase_deg", 0.0) * std::numbers::pi / 180.0;
        s.start_s = term.GetInRange("start_s", 0.0, 0.0, 1e9, "a start time >= 0 s");
        signal.sines.push_back(s);
      }
    }
    std::sort(signal.steps.begin(), signal.steps.end());
    std::sort(signal.ramps.begin(), signal.ramps.end(),
              [](const CommandSignal::Ramp& a, const CommandSignal::Ramp& b) { return a.t0_s < b.t0_s; });
    signals.push_back(std::move(signal));
  }
  for (const std::string& key : commands.Keys()) {
    if (outputs.Find(key) < 0) {
      std::string names;
      for (const auto& name : outputs.Names()) names += (names.empty() ? "" : ", ") + name;
      throw commands.Error(key, "no commanded output named '" + key + "': the controller tracks " + names);
    }
  }
  return CommandSet(std::move(signals));
}

}  // namespace heliadapt::sim
