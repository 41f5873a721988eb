#include "heli_model/quadrotor.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace heliadapt::model {

// Ranges are the physically possible values (not typical ones): a mass must be positive, a
// time constant positive, a drag coefficient non-negative. Cross-parameter checks
// (omega_min < omega_max, command_min < command_max) are in the constructor.
const ParameterSpec<QuadrotorParams> kQuadrotorParameters[kNumQuadrotorParameters] = {
    {"mass", "kg", &QuadrotorParams::mass, 1e-3, 1e3, "total mass"},
    {"Ixx", "kg m^2", &QuadrotorParams::Ixx, 1e-9, 1e3, "body inertia about x_B (forward)"},
    {"Iyy", "kg m^2", &QuadrotorParams::Iyy, 1e-9, 1e3, "body inertia about y_B (right)"},
    {"Izz", "kg m^2", &QuadrotorParams::Izz, 1e-9, 1e3, "body inertia about z_B (down)"},
    {"arm_length", "m", &QuadrotorParams::arm_length, 1e-3, 10.0,
     "centre of mass to rotor hub distance"},
    {"layout", "1", &QuadrotorParams::layout, 0.0, 1.0, "rotor layout: 0 = X, 1 = +", true},
    {"k_f", "N/(rad/s)^2", &QuadrotorParams::k_f, 1e-15, 1.0,
     "rotor thrust gain, thrust = k_f Omega^2"},
    {"k_m", "N m/(rad/s)^2", &QuadrotorParams::k_m, 0.0, 1.0,
     "rotor drag-torque gain, torque = k_m Omega^2"},
    {"rotor_radius", "m", &QuadrotorParams::rotor_radius, 1e-3, 10.0,
     "rotor radius (ground effect)"},
    {"rotor_inertia", "kg m^2", &QuadrotorParams::rotor_inertia, 0.0, 10.0,
     "rotor inertia about its spin axis (gyroscopic term)"},
    {"command_to_w2_gain", "(rad/s)^2", &QuadrotorParams::command_to_w2_gain, 1e-9, 1e12,
     "steady rotor speed squared per unit motor command"},
    {"command_min", "1", &QuadrotorParams::command_min, 0.0, 1e6, "smallest motor command"},
    {"command_max", "1", &QuadrotorParams::command_max, 1e-9, 1e6, "largest motor command"},
    {"omega_min", "rad/s", &QuadrotorParams::omega_min, 0.0, 1e5, "smallest rotor speed"},
    {"omega_max", "rad/s", &QuadrotorParams::omega_max, 1e-3, 1e5, "largest rotor speed"},
    {"tau_up", "s", &QuadrotorParams::tau_up, 1e-5, 10.0, "motor time constant, speeding up"},
    {"tau_down", "s", &QuadrotorParams::tau_down, 1e-5, 10.0, "motor time constant, slowing down"},
    {"drag_x", "N/(m/s)", &QuadrotorParams::drag_x, 0.0, 1e3, "linear body drag along x_B"},
    {"drag_y", "N/(m/s)", &QuadrotorParams::drag_y, 0.0, 1e3, "linear body drag along y_B"},
    {"drag_z", "N/(m/s)", &QuadrotorParams::drag_z, 0.0, 1e3, "linear body drag along z_B"},
    {"rotor_drag", "N/((rad/s) (m/s))", &QuadrotorParams::rotor_drag, 0.0, 1.0,
     "in-plane rotor drag, F = -c Omega v_inplane per rotor"},
    {"ground_effect_max_gain", "1", &QuadrotorParams::ground_effect_max_gain, 1.0, 10.0,
     "largest ground-effect thrust gain (clip)"},
    {"g", "m/s^2", &QuadrotorParams::g, 0.1, 100.0, "gravitational acceleration"},
};

void QuadrotorOptions::Validate() const {
  if (!(nominal_altitude_m >= 0.0) || !std::isfinite(nominal_altitude_m)) {
    throw InputError("", 0, "nominal_altitude_m", "must be a finite altitude >= 0 m");
  }
  if (!(quaternion_norm_gain_1_s >= 0.0) || !std::isfinite(quaternion_norm_gain_1_s)) {
    throw InputError("", 0, "quaternion_norm_gain_1_s", "must be finite and >= 0 1/s");
  }
  if (!(motor_lag_blend_fraction > 0.0) || !(motor_lag_blend_fraction <= 1.0)) {
    throw InputError("", 0, "motor_lag_blend_fraction", "must be in (0, 1]");
  }
}

namespace {

SignalLayout MakeStates() {
  return SignalLayout({
      {"e0", "1", "attitude quaternion, scalar part (body to NED)"},
      {"e1", "1", "attitude quaternion, x part"},
      {"e2", "1", "attitude quaternion, y part"},
      {"e3", "1", "attitude quaternion, z part"},
      {"u", "m/s", "velocity along x_B (forward)"},
      {"v", "m/s", "velocity along y_B (right)"},
      {"w", "m/s", "velocity along z_B (down)"},
      {"p", "rad/s", "roll rate"},
      {"q", "rad/s", "pitch rate"},
      {"r", "rad/s", "yaw rate"},
      {"x", "m", "north position"},
      {"y", "m", "east position"},
      {"z", "m", "down position (altitude = -z, ground at z = 0)"},
      {"Omega1", "rad/s", "rotor 1 speed"},
      {"Omega2", "rad/s", "rotor 2 speed"},
      {"Omega3", "rad/s", "rotor 3 speed"},
      {"Omega4", "rad/s", "rotor 4 speed"},
  });
}

SignalLayout MakeInputs() {
  std::vector<SignalInfo> signals;
  for (int i = 1; i <= 4; ++i) {
    signals.push_back(
        {"U_m" + std::to_string(i), "1",
         "motor " + std::to_string(i) + " command: steady Omega^2 = command_to_w2_gain * U"});
  }
  return SignalLayout(std::move(signals));
}

}  // namespace

Quadrotor::Quadrotor(QuadrotorParams params, ParameterSource source, QuadrotorOptions options)
    : params_(params), source_(std::move(source)), options_(options) {
  options_.Validate();
  const QuadrotorParams& P = params_;
  if (!(P.omega_min < P.omega_max)) {
    throw CrossParameterError(source_, "parameters.omega_min", "omega_min must be below omega_max",
                              {"omega_min", "omega_max"});
  }
  if (!(P.command_min < P.command_max)) {
    throw CrossParameterError(source_, "parameters.command_min", "command_min must be below command_max",
                              {"command_min", "command_max"});
  }
  layout_ = options_.layout;
  if (layout_ == QuadrotorLayout::kFromParameters) {
    layout_ = P.layout == 0.0 ? QuadrotorLayout::kX : QuadrotorLayout::kPlus;
  }
  if (layout_ == QuadrotorLayout::kX) {
    const double a = P.arm_length * std::sqrt(2.0) / 2.0;
    rotor_x_ = {a, -a, -a, a};
    rotor_y_ = {a, a, -a, -a};
    spin_ = {-1.0, 1.0, -1.0, 1.0};
  } else {
    const double l = P.arm_length;
    rotor_x_ = {l, 0.0, -l, 0.0};
    rotor_y_ = {0.0, -l, 0.0, l};
    spin_ = {1.0, -1.0, 1.0, -1.0};
  }
  // Rows: thrust, roll, pitch, yaw of unit rotor thrusts (see Derivatives()).
  for (int i = 0; i < 4; ++i) {
    allocation_(0, i) = 1.0;
    allocation_(1, i) = -rotor_y_[i];
    allocation_(2, i) = rotor_x_[i];
    allocation_(3, i) = -spin_[i] * P.k_m / P.k_f;
  }
  // The allocation is singular only without drag torque (k_m = 0): then yaw cannot be mixed.
  if (std::abs(allocation_.determinant()) > 0.0) {
    allocation_inverse_ = allocation_.inverse();
  } else {
    allocation_inverse_.setZero();
  }
  states_ = MakeStates();
  inputs_ = MakeInputs();
  for (int i = 0; i < kNumOutputs; ++i) output_indices_.push_back(i);
  outputs_ = states_.Subset(output_indices_);
}

Quadrotor Quadrotor::FromFile(const std::filesystem::path& file,
                              const std::vector<ParameterPerturbation>& perturbations, QuadrotorOptions options) {
  return FromFile(ParameterFile::Read(file), perturbations, options);
}

Quadrotor Quadrotor::FromFile(const ParameterFile& file, const std::vector<ParameterPerturbation>& perturbations,
                              QuadrotorOptions options) {
  ParameterSource source;
  QuadrotorParams params = LoadParameters(file, "quadrotor", kQuadrotorParameters, &source);
  ApplyPerturbations(perturbations, kQuadrotorParameters, "quadrotor", file.path.string(), &params, &source);
  return Quadrotor(params, std::move(source), options);
}

namespace {

// Cheeseman-Bennett thrust gain at altitude h (the same clip as Derivatives()).
double GroundEffectGain(const QuadrotorParams& P, double altitude_m) {
  const double s_max = 1.0 - 1.0 / P.ground_effect_max_gain;
  if (s_max <= 0.0) return 1.0;
  const double ratio_sq = std::pow(0.25 * P.rotor_radius / std::max(altitude_m, 1e-12), 2);
  if (ratio_sq >= s_max) return P.ground_effect_max_gain;
  return 1.0 / (1.0 - ratio_sq);
}

}  // namespace

double Quadrotor::HoverCommand() const {
  const QuadrotorParams& P = params_;
  const double gain =
      options_.ground_effect ? GroundEffectGain(P, options_.nominal_altitude_m) : 1.0;
  return P.mass * P.g / (4.0 * gain * P.k_f * P.command_to_w2_gain);
}

double Quadrotor::HoverRotorSpeed() const {
  return std::sqrt(params_.command_to_w2_gain * HoverCommand());
}

bool Quadrotor::CanHover() const {
  const double command = HoverCommand();
  const double speed = HoverRotorSpeed();
  return command >= params_.command_min && command <= params_.command_max &&
         speed >= params_.omega_min && speed <= params_.omega_max;
}

double Quadrotor::ThrustToWeight() const {
  const QuadrotorParams& P = params_;
  const double top_sq = std::min(P.omega_max * P.omega_max, P.command_to_w2_gain * P.command_max);
  return 4.0 * P.k_f * top_sq / (P.mass * P.g);
}

Eigen::VectorXd Quadrotor::NominalInput() const {
  const double command = std::clamp(HoverCommand(), params_.command_min, params_.command_max);
  return Eigen::VectorXd::Constant(kNumInputs, command);
}

Eigen::VectorXd Quadrotor::NominalState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumStates);
  x(0) = 1.0;
  x(12) = -options_.nominal_altitude_m;
  const QuadrotorParams& P = params_;
  const double command = NominalInput()(0);
  const double speed_sq =
      std::clamp(P.command_to_w2_gain * command, std::max(P.omega_min * P.omega_min, 1e-6),
                 P.omega_max * P.omega_max);
  x.tail<4>().setConstant(std::sqrt(speed_sq));
  return x;
}

Eigen::VectorXd Quadrotor::InputLowerBounds() const {
  return Eigen::VectorXd::Constant(kNumInputs, params_.command_min);
}

Eigen::VectorXd Quadrotor::InputUpperBounds() const {
  return Eigen::VectorXd::Constant(kNumInputs, params_.command_max);
}

nlohmann::json Quadrotor::ParametersJson() const {
  return ParametersToJson(params_, kQuadrotorParameters, &source_);
}

nlohmann::json Quadrotor::ProvenanceJson() const {
  nlohmann::json perturbations = nlohmann::json::array();
  for (const auto& perturbation : source_.perturbations) {
    perturbations.push_back({{"name", perturbation.name},
                             {"scale", perturbation.scale},
                             {"offset", perturbation.offset}});
  }
  return {{"model", kind()},
          {"file", source_.file},
          {"name", source_.name},
          {"sha256", source_.sha256},
          {"perturbations", perturbations},
          {"layout", layout_ == QuadrotorLayout::kX ? "X" : "+"},
          {"ground_effect", options_.ground_effect}};
}

std::string Quadrotor::ParametersYaml() const {
  return ParametersToYaml(params_, kQuadrotorParameters, kind(), source_.name, &source_);
}

Eigen::Vector4d Quadrotor::Mix(double thrust_N, const Eigen::Vector3d& torque_B_Nm) const {
  HELIADAPT_CHECK(params_.k_m > 0.0, "the mixer needs k_m > 0 to allocate yaw torque");
  const Eigen::Vector4d wrench(thrust_N, torque_B_Nm.x(), torque_B_Nm.y(), torque_B_Nm.z());
  const Eigen::Vector4d rotor_thrust_N = allocation_inverse_ * wrench;
  return rotor_thrust_N / (params_.k_f * params_.command_to_w2_gain);
}

QuadrotorWrench Quadrotor::Unmix(const Eigen::Vector4d& commands) const {
  const Eigen::Vector4d wrench =
      allocation_ * (commands * (params_.k_f * params_.command_to_w2_gain));
  QuadrotorWrench result;
  result.thrust_N = wrench(0);
  result.torque_B_Nm = wrench.tail<3>();
  return result;
}

}  // namespace heliadapt::model
