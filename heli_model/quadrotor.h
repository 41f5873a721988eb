#pragma once
// The nonlinear quadrotor  Xdot = f(X, U, Theta)  of ../shared/docs/quadrotor_model.md (issue 3,
// quadrotor half): 17 states, 4 motor commands, templated on the scalar so that trim and
// linearization get exact Jacobians through ceres::Jet.
//
// Frames and conventions
//   - NED world frame (x north, y east, z down); the ground plane is z = 0, altitude = -z.
//   - Body frame FRD (x forward, y right, z down). Rotor thrust acts along -z_B.
//   - Quaternion e = (e0, e1, e2, e3), scalar first, rotates body vectors into NED:
//     v_N = R(e) v_B.
//   - Rotor i spins with angular velocity s_i Omega_i z_B, Omega_i >= 0 in rad/s; s_i = +1 is
//     clockwise seen from above (positive about z_B, which points down).
//   - Layouts (motor numbering, position in FRD, spin seen from above):
//       X:  1 front-right CCW, 2 rear-right CW, 3 rear-left CCW, 4 front-left CW,
//           hubs at (+-a, +-a) with a = arm_length sqrt(2)/2 (MathWorks vehicleVars.m "xy").
//       +:  1 front CW, 2 left CCW, 3 back CW, 4 right CCW (RotorS hummingbird.xacro order:
//           front cw, left ccw, back cw, right ccw), hubs at arm_length on the axes.
//
// Motor commands U_m1..U_m4 (dimensionless, "1"): the steady rotor speed squared is
// proportional to the command, Omega_ss^2 = command_to_w2_gain * U (the MathWorks Parrot
// Minidrone convention, w^2 = 13840.8 * command, command limits 10..500). For the Hummingbird
// file the same law is used with gain = omega_max^2, so there U is a normalised thrust command
// in 0..1. The command is clipped to [command_min, command_max] and the target speed to
// [omega_min, omega_max] inside Derivatives (motor limits).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "heli_model/attitude.h"
#include "heli_model/parameters.h"
#include "heli_model/plant.h"

namespace heliadapt::model {

/// Physical parameters of a quadrotor (one parameter file). Units in the comments are the
/// units of the file format (ParameterSpec table kQuadrotorParameters).
struct QuadrotorParams {
  double mass;                ///< total mass, kg
  double Ixx;                 ///< body inertia about x_B, kg m^2
  double Iyy;                 ///< body inertia about y_B, kg m^2
  double Izz;                 ///< body inertia about z_B, kg m^2
  double arm_length;          ///< centre of mass to rotor hub, m
  double layout;              ///< 0 = X layout, 1 = + layout (integer)
  double k_f;                 ///< thrust gain, thrust = k_f Omega^2, N/(rad/s)^2
  double k_m;                 ///< drag-torque gain, torque = k_m Omega^2, N m/(rad/s)^2
  double rotor_radius;        ///< rotor radius (ground effect), m
  double rotor_inertia;       ///< rotor inertia about its spin axis (gyroscopic term), kg m^2
  double command_to_w2_gain;  ///< Omega_ss^2 = gain * U, (rad/s)^2
  double command_min;         ///< smallest motor command, 1
  double command_max;         ///< largest motor command, 1
  double omega_min;           ///< smallest rotor speed the motor holds, rad/s
  double omega_max;           ///< largest rotor speed, rad/s
  double tau_up;              ///< motor time constant while speeding up, s
  double tau_down;            ///< motor time constant while slowing down, s
  double drag_x;              ///< linear body drag along x_B, N/(m/s)
  double drag_y;              ///< linear body drag along y_B, N/(m/s)
  double drag_z;              ///< linear body drag along z_B, N/(m/s)
  double rotor_drag;  ///< in-plane rotor drag per rotor, F = -c Omega v_inplane, N/((rad/s) (m/s))
  double ground_effect_max_gain;  ///< clip of the ground-effect thrust gain, 1
  double g;                       ///< gravitational acceleration, m/s^2
};

inline constexpr std::size_t kNumQuadrotorParameters = 23;
/// The parameter table (names, units, physical ranges) that drives loading, printing,
/// perturbation and round trip (heli_model/parameters.h).
extern const ParameterSpec<QuadrotorParams> kQuadrotorParameters[kNumQuadrotorParameters];

enum class QuadrotorLayout { kFromParameters, kX, kPlus };

struct QuadrotorOptions {
  /// Overrides the file's `layout` parameter when not kFromParameters.
  QuadrotorLayout layout = QuadrotorLayout::kFromParameters;
  /// Ground-effect thrust gain near z = 0 (Cheeseman-Bennett form, see Derivatives()).
  bool ground_effect = true;
  /// Altitude of NominalState()/NominalInput(), m (seed 000 holds 1.5 m).
  double nominal_altitude_m = 1.5;
  /// Gain k of the norm-restoring term k (1 - |e|^2) e in the quaternion kinematics, 1/s.
  double quaternion_norm_gain_1_s = 1.0;
  /// Width of the smooth blend between tau_up and tau_down, as a fraction of omega_max.
  double motor_lag_blend_fraction = 0.01;

  /// Throws InputError naming the bad field.
  void Validate() const;
};

/// Collective thrust and body torques: what the mixer maps to and from motor commands.
struct QuadrotorWrench {
  double thrust_N = 0.0;                                  ///< along -z_B
  Eigen::Vector3d torque_B_Nm = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw about FRD axes
};

class Quadrotor {
 public:
  static constexpr int kNumStates = 17;
  static constexpr int kNumInputs = 4;
  static constexpr int kNumOutputs = 13;

  /// Validates cross-parameter consistency (omega_min < omega_max, command_min < command_max)
  /// and the options; throws InputError naming source.file and the key.
  Quadrotor(QuadrotorParams params, ParameterSource source, QuadrotorOptions options = {});

  /// Loads a `model: quadrotor` parameter file, applies the perturbations (e.g. mass scale 1.5)
  /// and builds the model. Throws InputError for a missing, unknown, mis-united or physically
  /// impossible value.
  static Quadrotor FromFile(const std::filesystem::path& file,
                            const std::vector<ParameterPerturbation>& perturbations,
                            QuadrotorOptions options = {});
  /// The same, on a file already read and parsed (MakePlant's).
  static Quadrotor FromFile(const ParameterFile& file, const std::vector<ParameterPerturbation>& perturbations,
                     QuadrotorOptions options = {});

  std::string kind() const { return "quadrotor"; }
  /// e0 e1 e2 e3 u v w p q r x y z Omega1..Omega4 (17).
  const SignalLayout& states() const { return states_; }
  /// U_m1..U_m4 (4).
  const SignalLayout& inputs() const { return inputs_; }
  /// The first 13 states (rotor speeds are not measured).
  const SignalLayout& outputs() const { return outputs_; }
  const std::vector<int>& output_state_indices() const { return output_indices_; }

  /// xdot = f(x, u) for x (17), u (4), xdot (17). No heap allocation. Equations:
  ///   motor:      Omega_ss = clip(sqrt(gain clip(U, Umin, Umax)), omega_min, omega_max),
  ///               dOmega/dt = (Omega_ss - Omega) / tau,
  ///               tau = tau_down + (tau_up - tau_down) (1 + tanh((Omega_ss - Omega)/W)) / 2,
  ///               W = motor_lag_blend_fraction omega_max (smooth, so Jets stay defined; at an
  ///               equilibrium tau is the mean (tau_up + tau_down)/2).
  ///   rotor i:    T_i = G(h_i) k_f Omega_i^2 along -z_B, h_i = altitude of hub i,
  ///               G(h) = 1 / (1 - (R / 4h)^2) clipped to ground_effect_max_gain
  ///               (Cheeseman and Bennett 1955, the classical form Shi et al. 2019 compare
  ///               their learned ground effect with), G = 1 when ground effect is off;
  ///               drag torque -s_i k_m Omega_i^2 z_B;
  ///               rotor drag F_i = -c Omega_i (v_hub,x, v_hub,y, 0), v_hub = v_B + w x r_i.
  ///   forces:     m (dv_B/dt + w x v_B) = sum T_i + sum F_i - D v_B + m R^T (0, 0, g).
  ///   moments:    J dw/dt = sum r_i x (T_i + F_i) + drag torques - w x (J w + h_r)
  ///               - J_r sum s_i dOmega_i/dt z_B,  h_r = J_r sum s_i Omega_i z_B.
  ///   kinematics: de/dt = 1/2 e (x) (0, w) + k (1 - |e|^2) e,  dp_N/dt = R(e) v_B.
  template <typename T>
  void Derivatives(const T* x, const T* u, T* xdot) const {
    Derivatives<T>(x, u, nullptr, xdot);
  }
  /// The same in moving air: v_wind_B_m_s (3, or null for still air) is the air's velocity in
  /// body axes, m/s; the rotor drag and the body drag see the air-relative velocity
  /// v_B - v_wind_B (rotor drag: v_hub = v_B - v_wind_B + w x r_i), the rigid body and the
  /// kinematics the inertial v_B; thrust does not depend on the inflow in this model. A zero
  /// wind gives the still-air result bit for bit.
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* v_wind_B_m_s, T* xdot) const;

  /// Level, at rest, at options.nominal_altitude_m, rotors at the speed of NominalInput().
  Eigen::VectorXd NominalState() const;
  /// HoverCommand() clipped to the command limits (equal to it whenever CanHover()).
  Eigen::VectorXd NominalInput() const;
  Eigen::VectorXd InputLowerBounds() const;
  Eigen::VectorXd InputUpperBounds() const;

  /// The command of each motor that holds the weight at the nominal altitude (ground effect
  /// included when on): U = m g / (4 G k_f gain). Not clipped; above command_max when the
  /// vehicle is too heavy to hover.
  double HoverCommand() const;
  /// Rotor speed at HoverCommand(), rad/s (not clipped).
  double HoverRotorSpeed() const;
  /// True when HoverCommand() is within the command limits (and the speed within omega_max).
  bool CanHover() const;

  double Mass(const double* /*x*/) const { return params_.mass; }
  /// Largest total thrust out of ground effect over the weight: 4 k_f Omega_top^2 / (m g),
  /// Omega_top = min(omega_max, sqrt(gain command_max)).
  double ThrustToWeight() const;

  nlohmann::json ParametersJson() const;
  nlohmann::json ProvenanceJson() const;
  const QuadrotorParams& params() const { return params_; }
  const QuadrotorOptions& options() const { return options_; }
  /// The layout in use after the options' override.
  QuadrotorLayout layout() const { return layout_; }
  /// The parameter file text (ParametersToYaml) that loads back to these parameters.
  std::string ParametersYaml() const;

  /// Mixer: motor commands (4) for a collective thrust (N) and body torques (N m), from the
  /// 4x4 allocation [T; L; M; N] = A f with f_i = k_f Omega_i^2 (out of ground effect) and
  /// U_i = f_i / (k_f gain). Not clipped to the command limits.
  Eigen::Vector4d Mix(double thrust_N, const Eigen::Vector3d& torque_B_Nm) const;
  /// Inverse of Mix(): thrust and torques the commands give at steady rotor speed (no clip).
  QuadrotorWrench Unmix(const Eigen::Vector4d& commands) const;

  /// Rotor hub i (0..3) in body axes, m, and its spin sign s_i.
  Eigen::Vector3d RotorPosition(int i) const { return {rotor_x_[i], rotor_y_[i], 0.0}; }
  double SpinSign(int i) const { return spin_[i]; }

 private:
  QuadrotorParams params_;
  ParameterSource source_;
  QuadrotorOptions options_;
  QuadrotorLayout layout_;
  SignalLayout states_, inputs_, outputs_;
  std::vector<int> output_indices_;
  std::array<double, 4> rotor_x_{}, rotor_y_{}, spin_{};
  Eigen::Matrix4d allocation_;          ///< [T; L; M; N] = allocation_ f
  Eigen::Matrix4d allocation_inverse_;  ///< f = allocation_inverse_ [T; L; M; N]
};

namespace quadrotor_detail {
// Jet-safe helpers: comparisons act on the value part, so the result carries the derivative of
// the branch taken.
template <typename T>
T Max(const T& a, const T& b) {
  return a < b ? b : a;
}
template <typename T>
T Min(const T& a, const T& b) {
  return b < a ? b : a;
}
}  // namespace quadrotor_detail

template <typename T>
void Quadrotor::Derivatives(const T* x, const T* u, const T* v_wind_B_m_s, T* xdot) const {
  using quadrotor_detail::Max;
  using quadrotor_detail::Min;
  using std::sqrt;
  using std::tanh;
  const QuadrotorParams& P = params_;

  const T e0 = x[0], e1 = x[1], e2 = x[2], e3 = x[3];
  const T u_B = x[4], v_B = x[5], w_B = x[6];
  const T p = x[7], q = x[8], r = x[9];
  const T z_N = x[12];
  // Air-relative body velocity (the inertial one without a wind, with no arithmetic).
  const T u_air = v_wind_B_m_s ? u_B - v_wind_B_m_s[0] : u_B;
  const T v_air = v_wind_B_m_s ? v_B - v_wind_B_m_s[1] : v_B;
  const T w_air = v_wind_B_m_s ? w_B - v_wind_B_m_s[2] : w_B;

  // Body-to-NED rotation of the (not necessarily unit) quaternion. Its third row (NED z of each
  // body axis) is the body-axis components of "down".
  const std::array<T, 9> R_NB = QuaternionToRotation(e0, e1, e2, e3);
  const T& down_x = R_NB[6];
  const T& down_y = R_NB[7];
  const T& down_z = R_NB[8];

  // Motors: target speed from the clipped command, first-order lag with blended tau.
  T omega_dot[4];
  T omega[4];
  const double blend_width = options_.motor_lag_blend_fraction * P.omega_max;
  const double omega_min_sq = std::max(P.omega_min * P.omega_min, 1e-6);
  for (int i = 0; i < 4; ++i) {
    omega[i] = x[13 + i];
    const T command = Min(Max(u[i], T(P.command_min)), T(P.command_max));
    const T target_sq =
        Min(Max(T(P.command_to_w2_gain) * command, T(omega_min_sq)), T(P.omega_max * P.omega_max));
    const T target = sqrt(target_sq);
    const T error = target - omega[i];
    const T tau =
        T(P.tau_down) + T(0.5 * (P.tau_up - P.tau_down)) * (T(1.0) + tanh(error / T(blend_width)));
    omega_dot[i] = error / tau;
  }

  // Ground effect threshold: below h_floor the gain is clipped at its maximum.
  const double s_max = 1.0 - 1.0 / P.ground_effect_max_gain;
  const double quarter_radius = 0.25 * P.rotor_radius;
  const double h_floor = s_max > 0.0 ? quarter_radius / std::sqrt(s_max) : 0.0;

  T force_x = T(0.0), force_y = T(0.0), force_z = T(0.0);
  T moment_x = T(0.0), moment_y = T(0.0), moment_z = T(0.0);
  T rotor_momentum_z = T(0.0);  // h_r / J_r
  T rotor_accel_z = T(0.0);     // sum s_i dOmega_i/dt
  for (int i = 0; i < 4; ++i) {
    const T rx = T(rotor_x_[i]);
    const T ry = T(rotor_y_[i]);
    T gain = T(1.0);
    if (options_.ground_effect && s_max > 0.0) {
      const T hub_altitude = -(z_N + down_x * rx + down_y * ry);
      if (hub_altitude <= T(h_floor)) {
        gain = T(P.ground_effect_max_gain);
      } else {
        const T ratio = T(quarter_radius) / hub_altitude;
        gain = T(1.0) / (T(1.0) - ratio * ratio);
      }
    }
    const T thrust = gain * T(P.k_f) * omega[i] * omega[i];
    // In-plane velocity of the hub through the air: v_air + w x r_i with r_i = (rx, ry, 0).
    const T hub_u = u_air - r * ry;
    const T hub_v = v_air + r * rx;
    const T drag_fx = -T(P.rotor_drag) * omega[i] * hub_u;
    const T drag_fy = -T(P.rotor_drag) * omega[i] * hub_v;
    force_x += drag_fx;
    force_y += drag_fy;
    force_z -= thrust;
    // r_i x (drag_fx, drag_fy, -thrust) with r_i = (rx, ry, 0).
    moment_x += -ry * thrust;
    moment_y += rx * thrust;
    moment_z += rx * drag_fy - ry * drag_fx - T(spin_[i] * P.k_m) * omega[i] * omega[i];
    rotor_momentum_z += T(spin_[i]) * omega[i];
    rotor_accel_z += T(spin_[i]) * omega_dot[i];
  }
  force_x -= T(P.drag_x) * u_air;
  force_y -= T(P.drag_y) * v_air;
  force_z -= T(P.drag_z) * w_air;

  // Translational dynamics in the body frame.
  const T inv_mass = T(1.0 / P.mass);
  xdot[4] = force_x * inv_mass - (q * w_B - r * v_B) + T(P.g) * down_x;
  xdot[5] = force_y * inv_mass - (r * u_B - p * w_B) + T(P.g) * down_y;
  xdot[6] = force_z * inv_mass - (p * v_B - q * u_B) + T(P.g) * down_z;

  // Rotational dynamics: J dw/dt = M - w x (J w + h_r) - J_r sum s_i dOmega_i/dt z_B.
  const T h_x = T(P.Ixx) * p;
  const T h_y = T(P.Iyy) * q;
  const T h_z = T(P.Izz) * r + T(P.rotor_inertia) * rotor_momentum_z;
  xdot[7] = (moment_x - (q * h_z - r * h_y)) / T(P.Ixx);
  xdot[8] = (moment_y - (r * h_x - p * h_z)) / T(P.Iyy);
  xdot[9] = (moment_z - (p * h_y - q * h_x) - T(P.rotor_inertia) * rotor_accel_z) / T(P.Izz);

  // Quaternion kinematics with the norm-restoring term.
  const T restore =
      T(options_.quaternion_norm_gain_1_s) * (T(1.0) - (e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3));
  xdot[0] = T(0.5) * (-e1 * p - e2 * q - e3 * r) + restore * e0;
  xdot[1] = T(0.5) * (e0 * p + e2 * r - e3 * q) + restore * e1;
  xdot[2] = T(0.5) * (e0 * q + e3 * p - e1 * r) + restore * e2;
  xdot[3] = T(0.5) * (e0 * r + e1 * q - e2 * p) + restore * e3;

  // Position: dp_N/dt = R(e) v_B.
  xdot[10] = R_NB[0] * u_B + R_NB[1] * v_B + R_NB[2] * w_B;
  xdot[11] = R_NB[3] * u_B + R_NB[4] * v_B + R_NB[5] * w_B;
  xdot[12] = down_x * u_B + down_y * v_B + down_z * w_B;

  for (int i = 0; i < 4; ++i) xdot[13 + i] = omega_dot[i];
}

}  // namespace heliadapt::model
