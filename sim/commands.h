#pragma once
// Command signals for the tracked outputs: sums of constants, steps, ramps and sinusoids, in
// each output's own SI unit (configuration values may be given in ft/s or deg/s and are
// converted when read). A circle in the U_g-W_g plane is two sinusoids a quarter period
// apart; a turn sequence is steps in the turn rate.
//
// Configuration (one entry per commanded output):
//   commands:
//     u: {unit: ft/s, initial: 28, steps: [[60, 40], [120, 28]]}     # [time_s, new value]
//     w: {unit: ft/s, sine: {amplitude: 5, period_s: 60, phase_deg: 90}}
//     y: {sine: [{amplitude: 1, period_s: 6.28}, {amplitude: 0.5, period_s: 2.09}]}   # a sum
//     psi_dot: {unit: deg/s, initial: 2.5, ramps: [[30, 40, 5]]}     # [t0_s, t1_s, value at t1]

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/config.h"
#include "core/signals.h"

namespace heliadapt::sim {

struct Sinusoid {
  double amplitude = 0.0;  ///< in the signal's unit
  double period_s = 1.0;
  double phase_rad = 0.0;  ///< value = amplitude * sin(2 pi t / period + phase)
  double start_s = 0.0;    ///< zero before this time
};

/// One commanded signal r(t), SI units.
struct CommandSignal {
  std::string name;
  /// The unit the configuration gave the command in (its values are SI regardless); reports
  /// show this output in it. Empty: the output's SI unit.
  std::string display_unit;
  double initial = 0.0;
  std::vector<std::pair<double, double>> steps;  ///< (time_s, new level)
  struct Ramp {
    double t0_s, t1_s, value;  ///< level moves linearly from its value at t0 to `value` at t1
  };
  std::vector<Ramp> ramps;
  std::vector<Sinusoid> sines;

  double Evaluate(double t_s) const;
  /// Times at which the level changes abruptly (step metrics are measured after them).
  std::vector<double> StepTimes() const;
};

/// The command vector for a list of outputs.
class CommandSet {
 public:
  CommandSet() = default;
  explicit CommandSet(std::vector<CommandSignal> signals) : signals_(std::move(signals)) {}
  int size() const { return static_cast<int>(signals_.size()); }
  const CommandSignal& signal(int i) const { return signals_[i]; }
  void Evaluate(double t_s, Eigen::VectorXd* command) const;

 private:
  std::vector<CommandSignal> signals_;
};

/// Factor that converts a configuration unit to SI for a signal ("ft/s", "m/s", "deg/s",
/// "rad/s", "deg", "rad", "ft", "m"); throws InputError via `where` for an unknown unit.
double UnitToSi(const std::string& unit, const ConfigNode& where);

/// Reads a `commands:` section for the outputs named in `outputs` (every output must have an
/// entry, none other may). Throws InputError.
CommandSet ReadCommands(const ConfigNode& commands, const SignalLayout& outputs);

}  // namespace heliadapt::sim
