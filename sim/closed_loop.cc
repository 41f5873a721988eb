#include "sim/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "core/error.h"
#include "heli_model/attitude.h"
#include "sim/measurement.h"
#include "sim/rk4.h"

namespace heliadapt::sim {

std::string SimulationOptions::Validate() const {
  if (!(duration_s > 0.0)) return "duration_s must be > 0";
  if (!(plant_step_s > 0.0 && plant_step_s <= 0.1)) return "plant_step_s must be in (0, 0.1] s";
  if (!(controller_rate_hz > 0.0)) return "controller_rate_hz must be > 0";
  const double ratio = 1.0 / (controller_rate_hz * plant_step_s);
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6) {
    return "controller_rate_hz: the controller period must be a whole multiple of plant_step_s";
  }
  if (!(trace_interval_s > 0.0)) return "trace_interval_s must be > 0";
  for (double sigma : output_noise_std) {
    if (!(sigma >= 0.0)) return "output_noise_std entries must be >= 0";
  }
  if (!(max_speed_m_s > 0.0)) return "max_speed_m_s must be > 0";
  if (!(max_rate_rad_s > 0.0)) return "max_rate_rad_s must be > 0";
  if (!(input_delay_s >= 0.0 && input_delay_s <= 10.0)) return "input_delay_s must be in [0, 10] s";
  if (!std::isfinite(input_gain)) return "input_gain must be finite";
  if (input_gain != 1.0 && input_gain_about.size() == 0) return "input_gain_about: the trim input is needed with a gain";
  for (const InputEvent& event : input_events) {
    if (event.input < 0) return "input_events: input index must be >= 0";
    if (!(event.start_s >= 0.0 && event.end_s > event.start_s)) return "input_events: needs 0 <= start_s < end_s";
    if (!std::isfinite(event.factor) || !std::isfinite(event.add)) return "input_events: factor and add must be finite";
  }
  if (turbulence) {
    if (const std::string problem = turbulence->Validate(); !problem.empty()) return "turbulence." + problem;
  }
  return {};
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream out;
  out << "simulated " << sim_time_s << " s in " << wall_time_s << " s wall ("
      << (wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0) << "x real time), " << plant_steps << " plant steps";
  if (diverged) out << "; DIVERGED at t = " << divergence_time_s << " s: " << divergence_reason;
  return out.str();
}

double InputUsage::peak_excess() const {
  if (samples == 0) return 0.0;
  const double range = std::isfinite(upper_limit - lower_limit) && upper_limit > lower_limit ? upper_limit - lower_limit : 1.0;
  const double over = std::max({0.0, max_demand - upper_limit, lower_limit - min_demand});
  return std::isfinite(over) ? over / range : 0.0;
}

namespace {

struct Limits {
  std::vector<int> speed, rate;
  int z = -1;
};

// The states the divergence checks watch, by name: speeds u, v, w; rates p, q, r; altitude z.
Limits LimitsOf(const model::Plant& plant) {
  Limits limits;
  for (const char* name : {"u", "v", "w"}) {
    if (plant.states().Find(name) >= 0) limits.speed.push_back(plant.states().Find(name));
  }
  for (const char* name : {"p", "q", "r"}) {
    if (plant.states().Find(name) >= 0) limits.rate.push_back(plant.states().Find(name));
  }
  limits.z = plant.states().Find("z");
  return limits;
}

// Accumulates each input's InputUsage from the controller's demands (no allocation per sample).
class UsageRecorder {
 public:
  UsageRecorder(const model::Plant& plant, const Eigen::VectorXd& low, const Eigen::VectorXd& high, double period_s,
                std::vector<InputUsage>* usage)
      : plant_(plant), usage_(usage), previous_(plant.NominalInput()), period_s_(period_s) {
    usage->resize(plant.num_inputs());
    const Eigen::VectorXd rate_limits = plant.InputRateLimits();
    for (int i = 0; i < plant.num_inputs(); ++i) {
      (*usage)[i].name = plant.inputs()[i].name;
      (*usage)[i].lower_limit = low[i];
      (*usage)[i].upper_limit = high[i];
      (*usage)[i].rate_limit = rate_limits[i];
      rate_limited_ = rate_limited_ || std::isfinite(rate_limits[i]);
    }
    if (rate_limited_) limited_.assign(static_cast<std::size_t>(plant.num_inputs()), 0);
  }
  /// Whether each actuator is at its rate limit in the plant state x (at a controller sample).
  void AddState(const Eigen::VectorXd& x) {
    if (!rate_limited_) return;
    static_assert(sizeof(char) == sizeof(bool));
    plant_.RateLimitedInputs(x.data(), reinterpret_cast<bool*>(limited_.data()));
    for (std::size_t i = 0; i < limited_.size(); ++i) {
      InputUsage& u = (*usage_)[i];
      ++u.samples_rate_checked;
      if (limited_[i]) ++u.samples_rate_limited;
    }
  }
  void Add(const Eigen::VectorXd& demand) {
    for (Eigen::Index i = 0; i < demand.size(); ++i) {
      InputUsage& u = (*usage_)[static_cast<std::size_t>(i)];
      u.min_demand = std::min(u.min_demand, demand[i]);
      u.max_demand = std::max(u.max_demand, demand[i]);
      if (demand[i] < u.lower_limit || demand[i] > u.upper_limit) ++u.samples_beyond;
      if (u.samples > 0) {
        const double rate = (demand[i] - previous_[i]) / period_s_;
        u.rate_sum_squares += rate * rate;
      }
      ++u.samples;
    }
    previous_ = demand;
  }

 private:
  const model::Plant& plant_;
  std::vector<InputUsage>* usage_;
  Eigen::VectorXd previous_;
  double period_s_;
  bool rate_limited_ = false;   ///< some input has a finite rate limit
  std::vector<char> limited_;   ///< RateLimitedInputs' flags, allocated once
};

// The input perturbation of SimulationOptions (input_gain about input_gain_about, then
// input_delay_s as a ring of the last delay steps' inputs, allocated once).
class InputPerturbation {
 public:
  InputPerturbation(const SimulationOptions& options, const Eigen::VectorXd& u)
      : options_(options),
        delay_steps_(std::lround(options.input_delay_s / options.plant_step_s)),
        perturbed_(delay_steps_ > 0 || options.input_gain != 1.0),
        delay_line_(u.size(), std::max(1L, delay_steps_)),
        u_plant_(u) {}
  /// What the plant receives at time t when the controller's (saturated) demand is u.
  const Eigen::VectorXd& Apply(double t, const Eigen::VectorXd& u) {
    if (!perturbed_ && options_.input_events.empty()) return u;
    u_plant_ = u;
    if (options_.input_gain != 1.0) {
      u_plant_ = options_.input_gain_about + options_.input_gain * (u - options_.input_gain_about);
    }
    if (delay_steps_ > 0) {
      if (!filled_) delay_line_.colwise() = u_plant_, filled_ = true;
      delay_line_.col(head_).swap(u_plant_);  // u_plant_ becomes the input of delay_steps_ ago
      head_ = (head_ + 1) % delay_steps_;
    }
    for (const InputEvent& event : options_.input_events) {
      if (t >= event.start_s && t < event.end_s) u_plant_[event.input] = event.factor * u_plant_[event.input] + event.add;
    }
    return u_plant_;
  }

 private:
  const SimulationOptions& options_;
  const long delay_steps_;
  const bool perturbed_;
  Eigen::MatrixXd delay_line_;
  Eigen::VectorXd u_plant_;
  long head_ = 0;
  bool filled_ = false;
};

// One plant step: RK4 with the input held, in the current gust of the turbulence when the
// options have one (held over the step; the gust then advances to its next sample).
class PlantStepper {
 public:
  PlantStepper(const model::Plant& plant, const SimulationOptions& options) : integrator_(plant) {
    if (options.turbulence) {
      HELIADAPT_CHECK(plant.FeelsWind(), "turbulence: the " + plant.kind() + " plant takes no wind");
      turbulence_.emplace(*options.turbulence, options.plant_step_s, options.turbulence_seed);
    }
  }
  /// The turbulence (null without one).
  const DrydenTurbulence* turbulence() const { return turbulence_ ? &*turbulence_ : nullptr; }
  void Step(double dt_s, const Eigen::VectorXd& u, Eigen::VectorXd* x) {
    if (!turbulence_) return integrator_.Step(dt_s, u, x);
    integrator_.Step(dt_s, u, turbulence_->velocity_B_m_s().data(), x);
    turbulence_->Step();
  }

 private:
  Rk4Integrator integrator_;
  std::optional<DrydenTurbulence> turbulence_;
};

std::string CheckState(const Eigen::VectorXd& x, const model::Plant& plant, const Limits& limits,
                       const SimulationOptions& options) {
  for (int i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return "state " + plant.states()[i].name + " is not finite";
  }
  for (int i : limits.speed) {
    if (std::abs(x[i]) > options.max_speed_m_s) return "|" + plant.states()[i].name + "| above max_speed_m_s";
  }
  for (int i : limits.rate) {
    if (std::abs(x[i]) > options.max_rate_rad_s) return "|" + plant.states()[i].name + "| above max_rate_rad_s";
  }
  if (options.stop_at_ground && limits.z >= 0 && x[limits.z] > 0.0) return "altitude below ground (z > 0)";
  return {};
}

/// The trace columns Simulate fills by index (see AddTraceColumns).
struct TraceColumns {
  bool reports_tracked = false;  ///< the controller reports one tracked output per command
  int dhat = 0, norm = 0, adapting = 0;
};

/// Adds the trace's columns up to the traced states: time, commands, plant outputs, Euler
/// angles (for a quaternion attitude), tracked and reference outputs, inputs, the trim
/// estimate, the parameter norm, the adaptation flag and options.trace_states.
TraceColumns AddTraceColumns(const model::Plant& plant, const adapt::Controller& controller,
                             const SimulationOptions& options, bool euler, TraceTable* trace) {
  const int m = plant.num_inputs();
  const int num_outputs = plant.num_outputs();
  TraceColumns columns;
  trace->AddColumn("t", "s");
  const SignalLayout& tracked = controller.commanded_outputs();
  for (std::size_t i = 0; i < tracked.size(); ++i) trace->AddColumn(tracked[i].name + "_cmd", tracked[i].unit);
  for (int i = 0; i < num_outputs; ++i) trace->AddColumn(plant.outputs()[i].name, plant.outputs()[i].unit);
  if (euler) {
    trace->AddColumn("phi", "rad");
    trace->AddColumn("theta", "rad");
    trace->AddColumn("psi", "rad");
  }
  columns.reports_tracked = controller.TrackedOutputs().size() == static_cast<Eigen::Index>(tracked.size());
  if (columns.reports_tracked) {
    for (std::size_t i = 0; i < tracked.size(); ++i) trace->AddColumn(tracked[i].name + "_out", tracked[i].unit);
  }
  for (std::size_t i = 0; i < tracked.size(); ++i) trace->AddColumn(tracked[i].name + "_ref", tracked[i].unit);
  for (int i = 0; i < m; ++i) trace->AddColumn(plant.inputs()[i].name, plant.inputs()[i].unit);
  columns.dhat = static_cast<int>(trace->num_columns());
  const Eigen::VectorXd dhat0 = controller.TrimEstimate();
  for (int i = 0; i < dhat0.size(); ++i) trace->AddColumn("d_hat_" + std::to_string(i), "1");
  columns.norm = trace->AddColumn("theta_norm", "1");
  columns.adapting = trace->AddColumn("adapting", "1");
  for (const int state : options.trace_states) {
    HELIADAPT_CHECK(state >= 0 && state < plant.num_states(), "trace_states: no such state");
    trace->AddColumn(plant.states()[static_cast<std::size_t>(state)].name, plant.states()[static_cast<std::size_t>(state)].unit);
  }
  return columns;
}

}  // namespace

const SignalLayout& MeasuredLayout(const model::Plant& plant, const SimulationOptions& options) {
  return options.measure_all_states ? plant.states() : plant.outputs();
}

SimulationResult Simulate(const model::Plant& plant, adapt::Controller& controller,
                          const CommandSet& commands, const Eigen::VectorXd& x_initial,
                          const SimulationOptions& options) {
  const std::string invalid = options.Validate();
  HELIADAPT_CHECK(invalid.empty(), "SimulationOptions: " + invalid);
  HELIADAPT_CHECK(x_initial.size() == plant.num_states(), "initial state size");
  HELIADAPT_CHECK(commands.size() == static_cast<int>(controller.commanded_outputs().size()),
                  "one command per commanded output");
  const auto wall_start = std::chrono::steady_clock::now();

  const Limits limits = LimitsOf(plant);

  const int m = plant.num_inputs(), p = static_cast<int>(MeasuredLayout(plant, options).size());
  const int num_outputs = plant.num_outputs();
  const int steps_per_sample = static_cast<int>(std::lround(1.0 / (options.controller_rate_hz * options.plant_step_s)));
  const double dt_control = steps_per_sample * options.plant_step_s;
  const long total_steps = static_cast<long>(std::ceil(options.duration_s / options.plant_step_s - 1e-9));
  const long steps_per_trace = std::max(1L, std::lround(options.trace_interval_s / options.plant_step_s));
  const auto& output_indices = plant.output_state_indices();
  std::vector<int> measured_indices;
  if (options.measure_all_states) {
    for (int i = 0; i < plant.num_states(); ++i) measured_indices.push_back(i);
  } else {
    measured_indices = output_indices;
  }
  const int e0 = plant.states().Find("e0");
  const bool euler = e0 >= 0 && plant.states().Find("e3") == e0 + 3;
  const Eigen::VectorXd u_low = plant.InputLowerBounds(), u_high = plant.InputUpperBounds();

  SimulationResult result;
  TraceTable& trace = result.trace;
  const SignalLayout& tracked = controller.commanded_outputs();
  const TraceColumns columns = AddTraceColumns(plant, controller, options, euler, &trace);
  const bool reports_tracked = columns.reports_tracked;
  const int dhat_column = columns.dhat, norm_column = columns.norm, adapting_column = columns.adapting;
  PlantStepper stepper(plant, options);
  const DrydenTurbulence* turbulence = stepper.turbulence();
  if (turbulence) {
    for (const char* name : {"u_gust", "v_gust", "w_gust"}) trace.AddColumn(name, "m/s");
  }
  trace.Reserve(static_cast<std::size_t>(total_steps / steps_per_trace + 2));

  std::mt19937 generator(options.noise_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const bool noisy = !options.output_noise_std.empty();
  HELIADAPT_CHECK(!noisy || static_cast<int>(options.output_noise_std.size()) == p,
                  "output_noise_std needs one entry per measured signal");
  double psi_previous = 0.0;
  bool have_psi = false;

  Eigen::VectorXd x = x_initial, y(p), command(commands.size()), u = plant.NominalInput(), u_commanded = u;
  HELIADAPT_CHECK(options.input_gain == 1.0 || options.input_gain_about.size() == m, "input_gain_about size");
  for (const InputEvent& event : options.input_events) HELIADAPT_CHECK(event.input < m, "input_events: no such input");
  InputPerturbation perturbation(options, u);
  controller.SetInputLimits(u_low, u_high);
  controller.Reset();
  bool adapting = controller.adaptive();
  controller.SetAdaptation(adapting);

  auto record = [&](double t) {
    std::vector<double>& row = trace.NewRow();
    int c = 0;
    row[c++] = t;
    for (int i = 0; i < command.size(); ++i) row[c++] = command[i];
    for (int i = 0; i < num_outputs; ++i) row[c++] = x[output_indices[i]];
    if (euler) {
      double angles[3];  // phi, theta, psi
      model::QuaternionToEuler(x.data() + e0, angles);
      if (have_psi) angles[2] = UnwrapAngle(angles[2], psi_previous);
      have_psi = true;
      psi_previous = angles[2];
      for (const double angle : angles) row[c++] = angle;
    }
    if (reports_tracked) {
      const Eigen::VectorXd z = controller.TrackedOutputs();
      for (std::size_t i = 0; i < tracked.size(); ++i) row[c++] = z[static_cast<Eigen::Index>(i)];
    }
    const Eigen::VectorXd reference = controller.ReferenceOutputs();
    for (std::size_t i = 0; i < tracked.size(); ++i) {
      row[c++] = static_cast<long>(i) < reference.size() ? reference[i] : std::nan("");
    }
    for (int i = 0; i < m; ++i) row[c++] = u[i];
    const Eigen::VectorXd dhat = controller.TrimEstimate();
    for (int i = 0; i < dhat.size() && dhat_column + i < norm_column; ++i) row[dhat_column + i] = dhat[i];
    row[norm_column] = controller.ParameterNorm();
    row[adapting_column] = adapting ? 1.0 : 0.0;
    c = adapting_column + 1;
    for (const int state : options.trace_states) row[c++] = x[state];
    if (turbulence) {
      for (double gust : turbulence->velocity_B_m_s()) row[c++] = gust;
    }
  };

  UsageRecorder usage(plant, u_low, u_high, dt_control, &result.input_usage);

  long step = 0;
  for (; step < total_steps; ++step) {
    const double t = step * options.plant_step_s;
    if (step % steps_per_sample == 0) {
      if (adapting && t >= options.adaptation_stop_s) {
        adapting = false;
        controller.SetAdaptation(false);
      }
      for (int i = 0; i < p; ++i) {
        y[i] = x[measured_indices[i]] + (noisy ? options.output_noise_std[i] * normal(generator) : 0.0);
      }
      commands.Evaluate(t, &command);
      controller.Update(t, dt_control, y, command, &u);
      u_commanded = u;
      usage.Add(u_commanded);
      usage.AddState(x);
      if (options.saturate_inputs) u = u.cwiseMax(u_low).cwiseMin(u_high);
      controller.ObserveAppliedInput(u_commanded, u);
    }
    if (step % steps_per_trace == 0) {
      record(t);
      if (options.progress) options.progress(t);
    }
    stepper.Step(options.plant_step_s, perturbation.Apply(t, u), &x);
    const std::string problem = CheckState(x, plant, limits, options);
    if (!problem.empty()) {
      result.diverged = true;
      result.divergence_time_s = (step + 1) * options.plant_step_s;
      result.divergence_reason = problem;
      result.divergence_state = x;
      ++step;
      break;
    }
  }
  result.plant_steps = step;
  result.sim_time_s = step * options.plant_step_s;
  if (!result.diverged) record(result.sim_time_s);
  result.final_state = x;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace heliadapt::sim
