#include "adapt/mrac.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "heli_model/attitude.h"
#include "heli_model/quadrotor.h"

namespace heliadapt::adapt {

namespace {

const model::Quadrotor& AsQuadrotor(const model::Plant& plant) {
  const auto* adapter = dynamic_cast<const model::PlantAdapter<model::Quadrotor>*>(&plant.Unwrapped());
  HELIADAPT_CHECK(adapter != nullptr, "the seed-000 altitude controllers need a Quadrotor plant");
  return adapter->model();
}

bool IsWholeMultiple(double ratio) {
  return ratio >= 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) <= 1e-6 * ratio;
}

double WrapAngle(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

const char* LawName(QuadAltitudeLaw law) {
  switch (law) {
    case QuadAltitudeLaw::kCascade:
      return "cascade";
    case QuadAltitudeLaw::kMit:
      return "mit_mrac";
    case QuadAltitudeLaw::kSpr:
      return "spr_mrac";
    case QuadAltitudeLaw::kModified:
      return "modified_mrac";
  }
  return "cascade";
}

}  // namespace

SecondOrderReference SeedReferenceModel(const std::string& name) {
  // Seed 000 section 4.3; the DC gain is one for each (b = c2).
  if (name == "g1") return {2.995, 55.78, 8.042, 55.78};
  if (name == "g2") return {0.0, 45.69, 6.665, 45.69};
  if (name == "gs") return {0.0, 90.0, 17.0, 90.0};
  HELIADAPT_CHECK(false, "unknown seed reference model " + name);
  return {};
}

std::string QuadAltitudeOptions::Validate() const {
  if (!(controller_rate_hz > 0.0)) return "controller_rate_hz must be > 0";
  if (!(speed_loop_rate_hz > 0.0) || !IsWholeMultiple(controller_rate_hz / speed_loop_rate_hz)) {
    return "controller_rate_hz (" + std::to_string(controller_rate_hz) +
           " Hz) must be a whole multiple of speed_loop_rate_hz (" +
           std::to_string(speed_loop_rate_hz) + " Hz)";
  }
  if (!(altitude_loop_rate_hz > 0.0) ||
      !IsWholeMultiple(controller_rate_hz / altitude_loop_rate_hz) ||
      !IsWholeMultiple(speed_loop_rate_hz / altitude_loop_rate_hz)) {
    return "controller_rate_hz and speed_loop_rate_hz must be whole multiples of "
           "altitude_loop_rate_hz (" +
           std::to_string(altitude_loop_rate_hz) + " Hz)";
  }
  if (!(kp_altitude_1_s > 0.0)) return "kp_altitude_1_s must be > 0";
  if (!(max_climb_rate_m_s > 0.0)) return "max_climb_rate_m_s must be > 0";
  if (!(kp_speed_pct_per_m_s >= 0.0)) return "kp_speed_pct_per_m_s must be >= 0";
  if (!(ki_speed_pct_per_m >= 0.0)) return "ki_speed_pct_per_m must be >= 0";
  if (!(attitude_bandwidth_rad_s > 0.0)) return "attitude_bandwidth_rad_s must be > 0";
  if (!(yaw_bandwidth_rad_s > 0.0)) return "yaw_bandwidth_rad_s must be > 0";
  if (!(attitude_damping > 0.0)) return "attitude_damping must be > 0";
  if (law == QuadAltitudeLaw::kCascade) return {};
  if (!(reference.c1 > 0.0 && reference.c2 > 0.0)) {
    return "reference model: c1 and c2 must be > 0 (a stable second-order denominator)";
  }
  if (!(reference.b > 0.0)) return "reference model: b must be > 0";
  if (derivative_average_samples < 1) return "derivative_average_samples must be >= 1";
  if (!(gamma_s_m2 >= 0.0)) return "gamma_s_m2 must be >= 0";
  if (!(theta_min > 0.0 && theta_min < theta_max)) return "theta_min must be in (0, theta_max)";
  if (!(theta_initial > theta_min && theta_initial <= theta_max)) {
    return "theta_initial must be in (theta_min, theta_max]";
  }
  if (!(composite_rate_1_s >= 0.0) || !std::isfinite(composite_rate_1_s)) return "composite_rate_1_s must be >= 0";
  if (!(composite_filter_rad_s > 0.0) || !std::isfinite(composite_filter_rad_s)) {
    return "composite_filter_rad_s must be > 0";
  }
  if (law != QuadAltitudeLaw::kModified) return {};
  if (!(kp_error_pct_per_m_s >= 0.0 && ki_error_pct_per_m >= 0.0 && kd_error_pct_per_m_s2 >= 0.0)) {
    return "kp_error_pct_per_m_s, ki_error_pct_per_m and kd_error_pct_per_m_s2 must be >= 0";
  }
  if (!(error_integral_limit_m > 0.0)) return "error_integral_limit_m must be > 0";
  return {};
}

HoverFeasibility QuadHoverFeasibility(const model::Plant& plant, double mass_scale) {
  HELIADAPT_CHECK(mass_scale > 0.0, "mass_scale must be > 0");
  const model::Quadrotor& quad = AsQuadrotor(plant);
  HoverFeasibility result;
  result.thrust_to_weight = quad.ThrustToWeight() / mass_scale;
  result.hover_command = quad.HoverCommand() * mass_scale;
  result.command_max = quad.params().command_max;
  result.hover_throttle_percent = 100.0 * result.hover_command / result.command_max;
  result.feasible = result.thrust_to_weight > 1.0;
  std::ostringstream message;
  message << "mass x" << mass_scale << ": thrust-to-weight " << result.thrust_to_weight
          << ", hover command " << result.hover_command << " of " << result.command_max << " ("
          << result.hover_throttle_percent << " %)";
  if (!result.feasible) message << ": infeasible, the motors cannot lift the weight";
  result.message = message.str();
  return result;
}

DiscreteReferenceModel::DiscreteReferenceModel(const SecondOrderReference& g,
                                               int derivative_average_samples)
    : g_(g), derivatives_(Eigen::VectorXd::Zero(std::max(derivative_average_samples, 1))) {}

double DiscreteReferenceModel::Step(double input, double dt_s) {
  // The printed appendix reads (lastData - data)/dt; only the positive derivative reproduces
  // the seed's own G1 step figures (16.2 % overshoot, 0.24 s rise), see docs/mrac.md.
  derivatives_[next_] = (input - last_input_) / dt_s;
  next_ = (next_ + 1) % static_cast<int>(derivatives_.size());
  last_input_ = input;
  const double alpha = g_.a * derivatives_.mean() + g_.b * input;
  i1_ += (alpha - feedback_) * dt_s;
  i2_ += i1_ * dt_s;
  feedback_ = g_.c1 * i1_ + g_.c2 * i2_;
  return i2_;
}

void DiscreteReferenceModel::Reset() {
  i1_ = i2_ = feedback_ = last_input_ = 0.0;
  derivatives_.setZero();
  next_ = 0;
}

QuadAltitudeController::QuadAltitudeController(const QuadAltitudeOptions& options,
                                               const model::Plant& plant, const Eigen::VectorXd& x0,
                                               const Eigen::VectorXd& u0)
    : options_(options),
      reference_(options.reference, options.derivative_average_samples),
      ideal_reference_(options.reference, options.derivative_average_samples) {
  const std::string invalid = options_.Validate();
  if (!invalid.empty()) throw InputError("<controller options>", 0, LawName(options_.law), invalid);
  const model::Quadrotor& quad = AsQuadrotor(plant);
  HELIADAPT_CHECK(x0.size() == model::Quadrotor::kNumStates, "x0 needs the quadrotor's 17 states");
  HELIADAPT_CHECK(u0.size() == model::Quadrotor::kNumInputs, "u0 needs the quadrotor's 4 inputs");

  const int z_index = plant.outputs().IndexOf("z");
  commanded_ = plant.outputs().Subset({z_index});
  speed_divider_ =
      static_cast<int>(std::lround(options_.controller_rate_hz / options_.speed_loop_rate_hz));
  altitude_divider_ =
      static_cast<int>(std::lround(options_.controller_rate_hz / options_.altitude_loop_rate_hz));
  period_s_ = 1.0 / options_.controller_rate_hz;

  // Throttle percent: 100 % = every motor at command_max (seed 4.4: output range 0..100; the
  // Mambo hovers near the middle, 47 %, like the seed's 0 of -50..+50).
  const model::QuadrotorParams& params = quad.params();
  command_min_ = params.command_min;
  command_max_ = params.command_max;
  thrust_per_pct_N_ = quad.Unmix(Eigen::Vector4d::Constant(0.01 * command_max_)).thrust_N;
  hover_throttle_pct_ = quad.Unmix(Eigen::Vector4d(u0)).thrust_N / thrust_per_pct_N_;
  // The mixer is linear: its columns are the commands for a unit thrust and unit torques.
  mixer_.col(0) = quad.Mix(1.0, Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) mixer_.col(i + 1) = quad.Mix(0.0, Eigen::Vector3d::Unit(i));
  inertia_ = Eigen::Vector3d(params.Ixx, params.Iyy, params.Izz);
  double trim_euler_rad[3];
  model::UnitQuaternionToEuler(x0.data(), trim_euler_rad);
  phi_trim_rad_ = trim_euler_rad[0];
  theta_trim_rad_ = trim_euler_rad[1];
  psi_trim_rad_ = trim_euler_rad[2];

  Reset();
}

std::string QuadAltitudeController::name() const { return LawName(options_.law); }

int QuadAltitudeController::num_parameters() const {
  const int cascade = 3 + 6;  // kp_altitude, kp_speed, ki_speed; (w^2, 2 zeta w) per axis
  switch (options_.law) {
    case QuadAltitudeLaw::kCascade:
      return cascade;
    case QuadAltitudeLaw::kMit:
    case QuadAltitudeLaw::kSpr:
      return cascade + 1;
    case QuadAltitudeLaw::kModified:
      return cascade + 1 + 3;
  }
  return cascade;
}

int QuadAltitudeController::num_filter_states() const {
  if (options_.law == QuadAltitudeLaw::kCascade) return 1;
  const int derivative_buffer =
      options_.reference.a != 0.0 ? options_.derivative_average_samples + 1 : 0;
  const int one_model = 2 + derivative_buffer;
  const int states = 1 + 2 * one_model + 1;  // PI integral, two reference copies, ideal altitude
  return options_.law == QuadAltitudeLaw::kModified ? states + 2 : states;
}

void QuadAltitudeController::Reset() {
  calls_ = 0;
  initialized_ = false;
  adapting_ = adaptive();
  v_c_ = v_ref_ = 0.0;
  speed_integral_m_ = 0.0;
  theta_ = options_.theta_initial;
  error_integral_m_ = previous_error_m_s_ = 0.0;
  throttle_pct_ = hover_throttle_pct_;
  reference_.Reset();
  ideal_reference_.Reset();
  ideal_altitude_m_ = 0.0;
  ideal_v_c_ = 0.0;
  composite_started_ = false;
  climb_f_m_s_ = throttle_f_pct_ = prediction_error_m_s2_ = 0.0;
}

double QuadAltitudeController::ThetaRate(double gamma, double e, double regressor,
                                         bool absolute_regressor) {
  return -gamma * e * (absolute_regressor ? std::abs(regressor) : regressor);
}

void QuadAltitudeController::Update(double /*t_s*/, double dt_s, const Eigen::VectorXd& y,
                                    const Eigen::VectorXd& command, Eigen::VectorXd* u) {
  HELIADAPT_CHECK(std::abs(dt_s - period_s_) <= 1e-9 + 1e-6 * period_s_,
                  "Update() must be called at the configured controller_rate_hz");
  HELIADAPT_CHECK(y.size() == model::Quadrotor::kNumOutputs && command.size() == 1, "signal sizes");
  // Vertical speed up = -(third row of R_NB(e)) . v_B, e = y[0..3].
  const std::array<double, 9> R_NB = model::QuaternionToRotation(y[0], y[1], y[2], y[3]);
  const double climb_rate_m_s = -(R_NB[6] * y[4] + R_NB[7] * y[5] + R_NB[8] * y[6]);
  const double altitude_m = -y[12];
  const double altitude_command_m = -command[0];
  const bool mrac = adaptive();

  if (!initialized_) {
    ideal_altitude_m_ = altitude_m;
    initialized_ = true;
  }

  const double v_limit = options_.max_climb_rate_m_s;
  if (calls_ % altitude_divider_ == 0) {
    v_c_ =
        std::clamp(options_.kp_altitude_1_s * (altitude_command_m - altitude_m), -v_limit, v_limit);
    ideal_v_c_ = std::clamp(options_.kp_altitude_1_s * (altitude_command_m - ideal_altitude_m_),
                            -v_limit, v_limit);
  }

  if (calls_ % speed_divider_ == 0) {
    const double dt = period_s_ * speed_divider_;
    const double speed_error = v_c_ - climb_rate_m_s;
    const double pi_pct = options_.kp_speed_pct_per_m_s * speed_error +
                          options_.ki_speed_pct_per_m * speed_integral_m_;
    double throttle = hover_throttle_pct_ + pi_pct;
    if (mrac) {
      v_ref_ = reference_.Step(v_c_, dt);
      ideal_altitude_m_ += ideal_reference_.Step(ideal_v_c_, dt) * dt;
      const double e = climb_rate_m_s - v_ref_;
      const bool composite = options_.composite_rate_1_s > 0.0;
      double composite_rate = 0.0;
      if (composite) {
        // Header: e_Y = theta phi - k_nom P_f, theta_dot_c = -gamma_c e_Y phi / g^2.
        if (!composite_started_) {
          climb_f_m_s_ = climb_rate_m_s;
          throttle_f_pct_ = throttle_pct_;
          composite_started_ = true;
        }
        // Sampled filters: v_f from the samples before this one, P_f through the throttle held
        // over the last period (throttle_pct_ is still the previous step's).
        constexpr double kG = 9.81;
        const double a = std::exp(-options_.composite_filter_rad_s * dt);
        throttle_f_pct_ = a * throttle_f_pct_ + (1.0 - a) * throttle_pct_;
        const double k_nom = kG / hover_throttle_pct_;
        const double phi = options_.composite_filter_rad_s * (climb_rate_m_s - climb_f_m_s_) + kG;
        prediction_error_m_s2_ = theta_ * phi - k_nom * throttle_f_pct_;
        composite_rate = -options_.composite_rate_1_s * prediction_error_m_s2_ * phi / (kG * kG);
        climb_f_m_s_ = a * climb_f_m_s_ + (1.0 - a) * climb_rate_m_s;
      }
      if (adapting_) {
        // Seed appendix: a step that would leave (theta_min, theta_max] is skipped.
        const double regressor = options_.law == QuadAltitudeLaw::kSpr ? v_c_ : v_ref_;
        const double next =
            composite ? theta_ + (ThetaRate(options_.gamma_s_m2, e, regressor, options_.absolute_regressor) +
                                  composite_rate) * dt
                      : theta_ + ThetaRate(options_.gamma_s_m2, e, regressor, options_.absolute_regressor) * dt;
        if (next > options_.theta_min && next <= options_.theta_max) theta_ = next;
      }
      throttle = theta_ * throttle;
      if (options_.law == QuadAltitudeLaw::kModified) {
        // Seed appendix: the error integral skips steps that would leave +-limit.
        const double next_integral = error_integral_m_ + e * dt;
        if (std::abs(next_integral) <= options_.error_integral_limit_m)
          error_integral_m_ = next_integral;
        const double derivative = calls_ == 0 ? 0.0 : (e - previous_error_m_s_) / dt;
        previous_error_m_s_ = e;
        throttle -= options_.kp_error_pct_per_m_s * e +
                    options_.ki_error_pct_per_m * error_integral_m_ +
                    options_.kd_error_pct_per_m_s2 * derivative;
      }
    }
    // Anti-windup: no integration while the throttle is past a motor limit in the error's
    // direction.
    const double low_pct = 100.0 * command_min_ / command_max_;
    const bool saturated_high = throttle >= 100.0 && speed_error > 0.0;
    const bool saturated_low = throttle <= low_pct && speed_error < 0.0;
    if (!options_.speed_anti_windup || !(saturated_high || saturated_low))
      speed_integral_m_ += speed_error * dt;
    throttle_pct_ = throttle;
  }

  // Attitude PD, every call: level at the trim's roll/pitch, the trim's heading.
  double euler_rad[3];  // of y[0..3] as it is measured (near unit, not normalised)
  model::UnitQuaternionToEuler(y.data(), euler_rad);
  const double phi = euler_rad[0], theta = euler_rad[1], psi = euler_rad[2];
  const double w_att = options_.attitude_bandwidth_rad_s, w_yaw = options_.yaw_bandwidth_rad_s;
  const double zeta = options_.attitude_damping;
  const Eigen::Vector3d torque_Nm(
      inertia_.x() * (w_att * w_att * (phi_trim_rad_ - phi) - 2.0 * zeta * w_att * y[7]),
      inertia_.y() * (w_att * w_att * (theta_trim_rad_ - theta) - 2.0 * zeta * w_att * y[8]),
      inertia_.z() * (w_yaw * w_yaw * WrapAngle(psi_trim_rad_ - psi) - 2.0 * zeta * w_yaw * y[9]));
  double thrust_N = throttle_pct_ * thrust_per_pct_N_;
  if (options_.tilt_compensation) thrust_N /= std::max(std::cos(phi) * std::cos(theta), 0.5);

  *u = mixer_ * Eigen::Vector4d(thrust_N, torque_Nm.x(), torque_Nm.y(), torque_Nm.z());
  ++calls_;
}

Eigen::VectorXd QuadAltitudeController::ReferenceOutputs() const {
  if (!adaptive()) return {};
  return Eigen::VectorXd::Constant(1, -ideal_altitude_m_);
}

nlohmann::json QuadAltitudeController::ParametersJson() const {
  nlohmann::json json = {
      {"law", name()},
      {"hover_throttle_percent", hover_throttle_pct_},
      {"speed_integral_m", speed_integral_m_},
  };
  if (adaptive()) {
    json["theta"] = theta_;
    json["theta_initial"] = options_.theta_initial;
    json["reference_model"] = {{"name", options_.reference_model_name},
                               {"a", options_.reference.a},
                               {"b", options_.reference.b},
                               {"c1", options_.reference.c1},
                               {"c2", options_.reference.c2}};
  }
  if (options_.law == QuadAltitudeLaw::kModified) json["error_integral_m"] = error_integral_m_;
  if (adaptive() && options_.composite_rate_1_s > 0.0) {
    json["composite_rate_1_s"] = options_.composite_rate_1_s;
    json["prediction_error_m_s2"] = prediction_error_m_s2_;
  }
  return json;
}

bool IsQuadAltitudeController(const std::string& name) {
  return name == "cascade" || name == "mit_mrac" || name == "spr_mrac" || name == "modified_mrac";
}

QuadAltitudeOptions ReadQuadAltitudeOptions(const std::string& name, const ConfigNode* node,
                                            double controller_rate_hz) {
  HELIADAPT_CHECK(IsQuadAltitudeController(name), "not a seed-000 altitude controller: " + name);
  if (node != nullptr && !node->IsMap()) {
    // An empty section (`cascade:`) is YAML null: every default. Anything else is an error.
    if (node->IsScalar() || node->IsSequence())
      throw node->Error("", "expected a map of controller options");
    node = nullptr;
  }
  QuadAltitudeOptions o;
  o.law = name == "cascade"    ? QuadAltitudeLaw::kCascade
          : name == "mit_mrac" ? QuadAltitudeLaw::kMit
          : name == "spr_mrac" ? QuadAltitudeLaw::kSpr
                               : QuadAltitudeLaw::kModified;
  o.controller_rate_hz = controller_rate_hz;
  // Seed 3.4.2: SPR stayed stable up to gamma 32, the least tracking error was at gamma 4.
  if (o.law == QuadAltitudeLaw::kSpr) o.gamma_s_m2 = 4.0;

  const auto number = [node](const char* key, double* value, double lo, double hi,
                             const char* expected) {
    if (node != nullptr) *value = node->GetInRange(key, *value, lo, hi, expected);
  };
  const auto flag = [node](const char* key, bool* value) {
    if (node != nullptr) *value = node->Get<bool>(key, *value);
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  number("speed_loop_rate_hz", &o.speed_loop_rate_hz, 1e-3, 1e6, "a rate in Hz");
  number("altitude_loop_rate_hz", &o.altitude_loop_rate_hz, 1e-3, 1e6, "a rate in Hz");
  number("kp_altitude_1_s", &o.kp_altitude_1_s, 1e-6, 100.0, "a gain in 1/s");
  number("max_climb_rate_m_s", &o.max_climb_rate_m_s, 1e-6, 100.0, "a speed in m/s");
  number("kp_speed_pct_per_m_s", &o.kp_speed_pct_per_m_s, 0.0, 1e4, "a gain in %/(m/s)");
  number("ki_speed_pct_per_m", &o.ki_speed_pct_per_m, 0.0, 1e4, "a gain in %/m");
  flag("speed_anti_windup", &o.speed_anti_windup);
  number("attitude_bandwidth_rad_s", &o.attitude_bandwidth_rad_s, 1e-3, 1e3, "rad/s");
  number("yaw_bandwidth_rad_s", &o.yaw_bandwidth_rad_s, 1e-3, 1e3, "rad/s");
  number("attitude_damping", &o.attitude_damping, 1e-3, 10.0, "a damping ratio");
  flag("tilt_compensation", &o.tilt_compensation);

  if (o.law != QuadAltitudeLaw::kCascade && node != nullptr) {
    o.reference_model_name = node->GetChoice("reference_model", {"g1", "g2", "gs", "custom"}, "g1");
    if (o.reference_model_name == "custom") {
      const std::vector<double> c = node->Get<std::vector<double>>("reference_coefficients");
      if (c.size() != 4) {
        throw node->Error("reference_coefficients",
                          "expected [a, b, c1, c2] of (a s + b)/(s^2 + c1 s + c2)");
      }
      o.reference = {c[0], c[1], c[2], c[3]};
    } else {
      o.reference = SeedReferenceModel(o.reference_model_name);
    }
    o.derivative_average_samples =
        node->Get<int>("derivative_average_samples", o.derivative_average_samples);
    number("gamma_s_m2", &o.gamma_s_m2, 0.0, 1e4, "an adaptation gain in s/m^2");
    flag("absolute_regressor", &o.absolute_regressor);
    number("theta_initial", &o.theta_initial, 0.0, kInf, "a gain, 1");
    number("theta_min", &o.theta_min, 0.0, kInf, "a gain, 1");
    number("theta_max", &o.theta_max, 0.0, kInf, "a gain, 1");
    number("composite_rate_1_s", &o.composite_rate_1_s, 0.0, 1e4, "gamma_c of the CMRAC term, 1/s (0: off)");
    if (o.composite_rate_1_s > 0.0) {
      number("composite_filter_rad_s", &o.composite_filter_rad_s, 1e-6, 1e4, "lambda_f of the CMRAC filters, 1/s");
    }
  }
  if (o.law == QuadAltitudeLaw::kModified) {
    number("kp_error_pct_per_m_s", &o.kp_error_pct_per_m_s, 0.0, 1e4, "a gain in %/(m/s)");
    number("ki_error_pct_per_m", &o.ki_error_pct_per_m, 0.0, 1e4, "a gain in %/m");
    number("kd_error_pct_per_m_s2", &o.kd_error_pct_per_m_s2, 0.0, 1e4, "a gain in %/(m/s^2)");
    number("error_integral_limit_m", &o.error_integral_limit_m, 1e-9, 1e6, "a limit in m");
  }
  const std::string invalid = o.Validate();
  if (!invalid.empty()) {
    if (node != nullptr) throw node->Error("", invalid);
    throw InputError("<defaults>", 0, name, invalid);
  }
  return o;
}

std::unique_ptr<Controller> MakeQuadAltitudeController(
    const std::string& name, const ConfigNode* node, const model::Plant& plant,
    const Eigen::VectorXd& x0, const Eigen::VectorXd& u0, double controller_rate_hz) {
  return std::make_unique<QuadAltitudeController>(
      ReadQuadAltitudeOptions(name, node, controller_rate_hz), plant, x0, u0);
}

std::unique_ptr<Controller> MakeQuadAltitudeController(
    const std::string& name, const ConfigNode& node, const model::Plant& plant,
    const Eigen::VectorXd& x0, const Eigen::VectorXd& u0, double controller_rate_hz) {
  return MakeQuadAltitudeController(name, &node, plant, x0, u0, controller_rate_hz);
}

}  // namespace heliadapt::adapt
