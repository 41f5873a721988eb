#pragma once
// The nonlinear single-rotor helicopter  Xdot = f(X, U, Theta)  (paper eqs. 1-5).
//
// Structure: Heffley & Mnich, "Minimum-Complexity Helicopter Simulation Math Model"
// (NASA CR-177476, 1988) -- blade-element main and tail rotor thrust with momentum inflow,
// fuselage and tail surfaces with |u| u drag / lift terms and stall limits -- extended as in
// the Draper model the paper uses (shared/docs/helicopter_model.md): first-order tip-path-plane
// flapping, Bell-Hiller flybar, engine and drive train with rotor-speed dynamics, fuel burn and
// ground effect. SI units throughout; body axes x forward, y right, z down; NED earth axes.
//
// Vectors (keep the paper's order):
//   X (19) = [e0 e1 e2 e3 | u v w | p q r | x y z | Omega | a1 b1 | a1_fb b1_fb | lambda_f]
//            (+ 10 servo states [delta_i, delta_dot_i] per input when options.servos)
//   U (5)  = [U_rcyc U_pcyc U_ped U_col U_thr]
//   Y (14) = X without a1 b1 a1_fb b1_fb lambda_f (paper eq. 5).
//
// Modelling choices (where the specification is silent):
//  - Sign conventions: U_rcyc > 0 tilts the tip-path plane right (b1 > 0, roll right),
//    U_pcyc > 0 tilts it aft (a1 > 0, nose up), U_col > 0 more main-rotor thrust, U_ped > 0
//    more tail-rotor thrust (pushing the tail in the direction that cancels the main-rotor
//    torque), U_thr in [0, 1]. a1 > 0 tilts the thrust aft, b1 > 0 to the right.
//  - spin_mr = +1: main rotor turns counter-clockwise seen from above; -1 clockwise (X-Cell).
//    The rotation direction sets the sign of the torque reaction, the tail-rotor thrust side
//    and the hinge-offset flapping cross-coupling, so that the model with spin_mr = +1 is the
//    exact mirror image (y -> -y) of the one with spin_mr = -1.
//  - Main-rotor inflow: T = k (w_b - v_i), k = rho Omega R^2 a b c / 4, w_b = w_r + 2/3
//    Omega R theta0 (untwisted blades); momentum T = 2 rho A G v_i sqrt(V_xy^2 + (w_r -
//    v_i)^2 + eps_inflow^2) with G the ground-effect factor, for either sign of the thrust
//    (a tail rotor at strong left pedal pushes the other way). v_i is the root of the residual
//    R(v) = 2 rho A G v s(v) - k (w_b - v), solved to round-off on double by Newton steps
//    kept inside a bracket that always holds a root (detail::SolveInflow); for Jets and complex
//    steps one Newton step in T from that root adds the derivatives -R_theta / R_v (implicit
//    function theorem), exact without iterating in Jet arithmetic.
//  - Ground effect: G = 1 + K_GE (1 - h/(2 R))^2 for hub height h = -z_hub below one rotor
//    diameter, G = 1 above (C1-continuous at h = 2 R). G > 1 lowers the induced velocity at a
//    given thrust, i.e. more thrust for the same power.
//  - Rotor torque: Q = T (v_i - w_r) / Omega + rho A sigma CD0 R^3 / 8 (Omega^2 +
//    K_mu_profile V_xy^2 / R^2) (induced + profile power, profile growing with mu^2); the
//    profile part is written Omega |Omega|, V_xy^2 sign(Omega) with |Omega| smoothed by
//    eps_Omega (relative change 2e-5 at 157 rad/s) so that a stopped rotor feels no torque.
//  - Flapping (tip-path plane, first order, tau = 16 / (gamma Omega)):
//      da1/dt = -q + (-a1 + theta_lon + s K_x b1) / tau + flap-back(u)
//      db1/dt = -p + (-b1 + theta_lat - s K_x a1) / tau + flap-back(v)
//    with K_x = 8 (nu^2 - 1) / gamma the hinge-offset cross-coupling (nu^2 - 1 = 3/2 e/(R - e)),
//    flap-back 2 mu (4/3 theta0 - lambda) / tau, theta_lon = U_pcyc + K_fb_cyc a1_fb,
//    theta_lat = U_rcyc + K_fb_cyc b1_fb. Hub moment from the hinge offset
//    K_beta = 3/4 b (e/R) I_b Omega^2 per radian of tilt, plus the thrust tilt at (x_mr, z_mr).
//  - Flybar: da1_fb/dt = -q + (-a1_fb + K_cyc_fb U_pcyc) / tau_fb, likewise b1_fb with p.
//  - Engine: Q_e = P_bhp eta U_thr (x + x^2 - x^3) / Omega, x = D_e Omega / Omega_max;
//    I_rot dOmega/dt = Q_e - Q_mr - D_tr Q_tr. The fuselage receives the torque reaction
//    s (Q_mr + I_rot dOmega/dt) about z (the lumped drive inertia turns with the main rotor).
//    Rotor blade gyroscopics reach the fuselage only through the flapping (hub moments).
//  - Fuel: dlambda_f/dt = -mdot_max U_thr / m_f; inertias do not change with fuel (tank near
//    the centre of gravity); fuel exhaustion is not modelled (keep lambda_f >= 0 yourself).
//  - Fuselage: X = 1/2 rho X_uu |u| u, Y = 1/2 rho Y_vv |v| v, Z = 1/2 rho Z_ww |w_a| w_a,
//    w_a = w - v_i, acting at (0, 0, z_fus). Horizontal tail in the wake (w_ht = w - q x_ht -
//    K_wake_ht v_i), vertical fin partly in the tail-rotor wash (K_wake_vt). Tail lift
//    1/2 rho (Z_uu |u| u + Z_uw |u| w + Z_ww |w| w), limited smoothly to
//    1/2 rho |Z_VV_max| (u^2 + w^2) (stall); likewise the fin with Y_*.
//  - Every |s| is smoothed to sqrt(s^2 + eps_speed^2) (method.md: the kink at u = 0 would give
//    a one-sided Jet derivative at hover); the stall limit is the smooth minimum
//    L / (1 + (L / L_max)^n)^(1/n), n = stall_sharpness.
//  - Quaternion kinematics with the norm-restoring term K_quat (1 - |e|^2) e.
//  - Optional second-order servos (omega_n, zeta) per input, optional saturation of the inputs
//    at [U_*_min, U_*_max], optional servo rate limits U_*_rate_max (need servos).
//  - Wind (the four-argument Derivatives): a uniform air velocity v_wind_B over the vehicle,
//    body axes, m/s. Every aerodynamic term (main- and tail-rotor inflow and flap-back,
//    fuselage drag, horizontal tail, fin) sees the air-relative (u, v, w) - v_wind_B at its
//    point; the rigid body and the position kinematics keep the inertial velocity. Gust
//    gradients (rotary gusts p_g, q_g, r_g) are not modelled.

#include <array>
#include <cmath>
#include <complex>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <ceres/jet.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/signals.h"
#include "heli_model/attitude.h"
#include "heli_model/parameters.h"
#include "heli_model/plant.h"

namespace heliadapt::model {

/// Physical parameters Theta (paper eq. 4, in its order, then the entries the physics needs
/// and eq. 4 lacks). Units in the comments and in kHelicopterParameters.
struct HelicopterParams {
  double m_e;          ///< empty mass, kg
  double m_f;          ///< fuel mass when full, kg
  double g;            ///< gravity, m/s^2
  double Ixx;          ///< roll inertia, kg m^2
  double Iyy;          ///< pitch inertia, kg m^2
  double Izz;          ///< yaw inertia, kg m^2
  double x_mr;         ///< main-rotor hub ahead of the CG, m
  double z_mr;         ///< main-rotor hub below the CG (negative: above), m
  double R_mr;         ///< main-rotor radius, m
  double a_mr;         ///< main-rotor blade lift-curve slope, 1/rad
  double b_mr;         ///< main-rotor blade count, 1
  double c_mr;         ///< main-rotor blade chord, m
  double CD0_mr;       ///< main-rotor blade profile drag coefficient, 1
  double I_b;          ///< main-rotor blade flap inertia about the hinge, kg m^2
  double K_GE;         ///< ground-effect gain (G = 1 + K_GE at the ground), 1
  double R_FB;         ///< flybar radius to the paddle tip, m
  double a_FB;         ///< flybar paddle lift-curve slope, 1/rad
  double c_FB;         ///< flybar paddle chord, m
  double s_FB;         ///< flybar paddle span, m
  double I_FB;         ///< flybar flap inertia, kg m^2
  double K_cyc_fb;     ///< cyclic input to paddle pitch gain, 1
  double K_fb_cyc;     ///< flybar flapping to main-rotor cyclic gain, 1
  double rho;          ///< air density, kg/m^3
  double x_tr;         ///< tail-rotor hub ahead of the CG (negative: behind), m
  double z_tr;         ///< tail-rotor hub below the CG, m
  double D_tr;         ///< tail-rotor to main-rotor speed ratio, 1
  double R_tr;         ///< tail-rotor radius, m
  double a_tr;         ///< tail-rotor blade lift-curve slope, 1/rad
  double b_tr;         ///< tail-rotor blade count, 1
  double c_tr;         ///< tail-rotor blade chord, m
  double CD0_tr;       ///< tail-rotor profile drag coefficient, 1
  double P_bhp;        ///< engine maximum brake power, W
  double eta;          ///< drive-train efficiency, 1
  double Omega_max;    ///< engine speed of maximum power, rad/s
  double mdot_max;     ///< fuel flow at full throttle, kg/s
  double D_e;          ///< engine to main-rotor speed ratio, 1
  double z_fus;        ///< fuselage aerodynamic centre below the CG, m
  double X_uu_fus;     ///< fuselage drag area, x, m^2 (negative)
  double Y_vv_fus;     ///< fuselage drag area, y, m^2 (negative)
  double Z_ww_fus;     ///< fuselage drag area, z, m^2 (negative)
  double x_ht;         ///< horizontal tail ahead of the CG, m
  double z_ht;         ///< horizontal tail below the CG, m
  double Z_uu_ht;      ///< horizontal tail incidence lift area, m^2
  double Z_uw_ht;      ///< horizontal tail lift-slope area (S CL_alpha, negative), m^2
  double Z_ww_ht;      ///< horizontal tail normal drag area, m^2
  double Z_VV_ht_max;  ///< horizontal tail stall limit area (negative), m^2
  double x_vt;         ///< vertical fin ahead of the CG, m
  double z_vt;         ///< vertical fin below the CG, m
  double Y_uu_vt;      ///< fin incidence side-force area, m^2
  double Y_uv_vt;      ///< fin lift-slope area (negative), m^2
  double Y_vv_vt;      ///< fin normal drag area, m^2
  double Y_VV_vt_max;  ///< fin stall limit area (negative), m^2
  // --- beyond eq. 4 ---
  double Ixz;                  ///< product of inertia (I = [Ixx 0 -Ixz; 0 Iyy 0; -Ixz 0 Izz]), kg m^2
  double e_mr;                 ///< main-rotor flapping hinge offset, m
  double spin_mr;              ///< +1 counter-clockwise seen from above, -1 clockwise, 1
  double I_rot;                ///< drive-train inertia referred to the main-rotor shaft, kg m^2
  double Omega_nom;            ///< nominal main-rotor speed, rad/s
  double K_mu_profile;         ///< profile power growth with mu^2, 1
  double K_wake_ht;            ///< main-rotor downwash at the horizontal tail / v_i, 1
  double K_wake_vt;            ///< tail-rotor wash at the fin / v_i,tr, 1
  double eps_speed;            ///< smoothing speed of |s| ~ sqrt(s^2 + eps^2), m/s
  double eps_inflow;           ///< smoothing speed of the momentum-theory flow, m/s
  double eps_Omega;            ///< smoothing of |Omega| (inflow ratio, profile torque), rad/s
  double stall_sharpness;      ///< exponent n of the smooth stall limit (even), 1
  double K_quat;               ///< quaternion norm-restoring gain, 1/s
  double servo_omega_n;        ///< servo natural frequency, rad/s
  double servo_zeta;           ///< servo damping ratio, 1
  double U_rcyc_min, U_rcyc_max;  ///< roll cyclic limits, rad
  double U_pcyc_min, U_pcyc_max;  ///< pitch cyclic limits, rad
  double U_ped_min, U_ped_max;    ///< tail-rotor collective limits, rad
  double U_col_min, U_col_max;    ///< main-rotor collective limits, rad
  double U_thr_min, U_thr_max;    ///< throttle limits, 1
  double U_rcyc_rate_max;         ///< roll cyclic servo rate limit, rad/s
  double U_pcyc_rate_max;         ///< pitch cyclic servo rate limit, rad/s
  double U_ped_rate_max;          ///< pedal servo rate limit, rad/s
  double U_col_rate_max;          ///< collective servo rate limit, rad/s
  double U_thr_rate_max;          ///< throttle servo rate limit, 1/s
};

inline constexpr int kNumHelicopterParameters = 82;
/// The table that drives loading, printing, perturbation and round trip of HelicopterParams.
extern const ParameterSpec<HelicopterParams> kHelicopterParameters[kNumHelicopterParameters];

struct HelicopterOptions {
  bool servos = false;       ///< second-order servo per input (10 more states)
  bool saturation = false;   ///< clamp inputs (and servo positions) to [U_*_min, U_*_max]
  bool rate_limits = false;  ///< limit servo position rates to U_*_rate_max (needs servos)
};

namespace detail {
/// The real value of a scalar (branches in templated code compare values, never derivatives).
inline double Value(double x) { return x; }
template <int N>
double Value(const ceres::Jet<double, N>& x) {
  return x.a;
}
inline double Value(const std::complex<double>& x) { return x.real(); }

/// The induced velocity v of momentum theory with blade-element thrust: the root of
///   R(v) = a v s(v) - k (w_b - v),   s(v) = sqrt(v_xy2 + (w_r - v)^2 + eps2),
/// a = 2 rho A G > 0 (kg/m), k = rho Omega R^2 a b c / 4 (kg/s), w_b = w_r + 2/3 Omega R theta
/// (m/s), on double, to round-off. R grows like a v |v| at both ends, so a root always exists;
/// for k >= 0 it lies between 0 and w_b (R(0) = -k w_b and R(w_b) = a w_b s(w_b) have opposite
/// signs), so the thrust k (w_b - v) has the sign of w_b. Newton steps are kept inside a
/// bracket of the root and replaced by bisection when they leave it, so the solve converges
/// from any start. R is monotonic except where (w_r - v)(w_r - 2 v) < -(v_xy2 + eps2) - k s / a
/// (the vortex-ring state of axial descent, outside momentum theory's validity); there it may
/// have three roots, and the one found may jump as the flow changes. `v_start` is the first
/// iterate (clamped into the bracket). Returns NaN for non-finite arguments.
double SolveInflow(double a, double k, double w_b, double w_r, double v_xy2, double eps2,
                   double v_start);

/// Constants derived once from the parameters (no work per derivative call).
struct RotorConstants {
  double radius_m = 0;
  double area_m2 = 0;
  double k_per_omega = 0;     ///< thrust slope k / Omega = rho R^2 a b c / 4, kg/m
  double two_rho_area = 0;    ///< 2 rho A, kg/m
  double profile_coef = 0;    ///< rho A sigma CD0 R^3 / 8, kg m^2
  double K_mu_profile = 0;    ///< 1
};
struct HelicopterConstants {
  RotorConstants main, tail;
  double gamma_mr = 0;         ///< Lock number rho a c R^4 / I_b, 1
  double gamma_fb = 0;         ///< flybar Lock number, 1
  double K_cross = 0;          ///< 8 (nu^2 - 1) / gamma, 1
  double K_beta_per_omega2 = 0;  ///< hub stiffness / Omega^2, kg m^2
  double inertia_det = 0;      ///< Ixx Izz - Ixz^2, kg^2 m^4
  int stall_half_power = 0;    ///< stall_sharpness / 2
  /// log2(stall_sharpness) when it is a power of two (the 1/n-th root is then that many
  /// square roots, cheaper than pow and the same to round-off), else -1.
  int stall_root_sqrts = -1;
};
}  // namespace detail

class Helicopter {
 public:
  static constexpr int kNumBaseStates = 19;
  static constexpr int kNumInputs = 5;
  // Indices into X and U (paper eqs. 2-3).
  enum State { kE0, kE1, kE2, kE3, kU, kV, kW, kP, kQ, kR, kX, kY, kZ, kOmega, kA1, kB1,
               kA1fb, kB1fb, kLambdaF };
  enum Input { kRcyc, kPcyc, kPed, kCol, kThr };

  /// Validates cross-parameter constraints (positive-definite inertia, hinge inside the
  /// rotor, paddle inside the flybar, spin +-1, ordered limits, rate limits need servos);
  /// throws InputError naming source.file and the key.
  Helicopter(HelicopterParams params, ParameterSource source, HelicopterOptions options = {});

  /// Loads a heliadapt.params/1 file with `model: helicopter`, applies the perturbations
  /// (recorded in ProvenanceJson) and builds the model. Throws InputError.
  static Helicopter FromFile(const std::filesystem::path& file,
                             const std::vector<ParameterPerturbation>& perturbations,
                             HelicopterOptions options = {});
  /// The same, on a file already read and parsed (MakePlant's).
  static Helicopter FromFile(const ParameterFile& file, const std::vector<ParameterPerturbation>& perturbations,
                     HelicopterOptions options = {});

  std::string kind() const { return "helicopter"; }
  const SignalLayout& states() const { return states_; }
  const SignalLayout& inputs() const { return inputs_; }
  const SignalLayout& outputs() const { return outputs_; }
  const std::vector<int>& output_state_indices() const { return output_indices_; }
  int num_states() const { return static_cast<int>(states_.size()); }

  /// xdot = f(x, u, Theta) (paper eq. 1): x has num_states() entries, u 5, xdot
  /// num_states(). T = double, ceres::Jet<double, N> or std::complex<double> (complex-step
  /// checks). No heap allocation.
  template <typename T>
  void Derivatives(const T* x, const T* u, T* xdot) const {
    Evaluate<T>(x, u, nullptr, xdot, nullptr);
  }
  /// The same in moving air: v_wind_B_m_s (3) is the air's velocity in body axes, m/s (see the
  /// file comment). A zero wind gives the three-argument result bit for bit.
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* v_wind_B_m_s, T* xdot) const {
    Evaluate<T>(x, u, v_wind_B_m_s, xdot, nullptr);
  }

  /// Intermediate quantities at (x, u), for trim reports and checks.
  struct Diagnostics {
    double thrust_mr_N = 0, v_induced_mr_m_s = 0, torque_mr_N_m = 0;
    double thrust_tr_N = 0, v_induced_tr_m_s = 0, torque_tr_N_m = 0;
    double power_required_W = 0;   ///< (Q_mr + D_tr Q_tr) Omega
    double power_engine_W = 0;     ///< engine power delivered at U_thr
    double power_available_W = 0;  ///< engine power at full throttle, same speed
    double ground_factor = 1;      ///< G of the ground effect
  };
  Diagnostics Diagnose(const double* x, const double* u) const;

  /// Level, at rest, z = -20 m (out of ground effect), nominal rotor speed, full fuel, no
  /// flapping; servo positions at NominalInput().
  Eigen::VectorXd NominalState() const;
  /// Closed-form hover estimate (not a trim): collective for thrust = weight plus fuselage
  /// download, pedal for the torque, throttle for the power, zero cyclic.
  Eigen::VectorXd NominalInput() const;
  Eigen::VectorXd InputLowerBounds() const;
  Eigen::VectorXd InputUpperBounds() const;
  /// U_*_rate_max with servos and rate limits on, else +infinity (no rate is clamped).
  Eigen::VectorXd InputRateLimits() const;
  /// limited[i]: servo i's rate state beyond U_*_rate_max (its position rate clamped).
  void RateLimitedInputs(const double* x, bool* limited) const;
  /// m_e + lambda_f m_f, kg.
  double Mass(const double* x) const { return params_.m_e + x[kLambdaF] * params_.m_f; }
  nlohmann::json ParametersJson() const;
  nlohmann::json ProvenanceJson() const;
  const HelicopterParams& params() const { return params_; }
  const HelicopterOptions& options() const { return options_; }

 private:
  template <typename T>
  void Evaluate(const T* x, const T* u, const T* v_wind_B_m_s, T* xdot, Diagnostics* diagnostics) const;
  template <typename T>
  struct RotorSolution {
    T thrust_N, v_induced_m_s, torque_N_m;
  };
  /// The air-relative velocity at the CG and the body-to-NED rotation of the quaternion state.
  template <typename T>
  struct AirAndAttitude {
    T u_air, v_air, w_air;  ///< body axes, m/s
    T r00, r01, r02, r10, r11, r12, r20, r21, r22;
  };
  /// The main rotor's flow, disc orientation, control angles and solution.
  template <typename T>
  struct MainRotorState {
    T u_h, v_h, w_h;                 ///< hub velocity through the air, body axes
    T n_x, n_y, n_z;                 ///< thrust direction (unit)
    T w_r;                           ///< flow into the disc from below, m/s
    T ground;                        ///< ground-effect factor G
    T theta_lon, theta_lat, theta0;  ///< cyclic (with flybar feedback) and collective pitch
    RotorSolution<T> rotor;
    T k_beta;                        ///< hub stiffness
  };
  template <typename T>
  struct EngineState {
    T engine_ratio, engine_torque, omega_dot;
  };
  /// Aerodynamic forces of the fuselage, horizontal tail and vertical fin.
  template <typename T>
  struct AirframeForces {
    T X_fus, Y_fus, Z_fus, Z_ht, Y_vt;
  };
  /// Total force and moment about the CG, body axes.
  template <typename T>
  struct BodyLoads {
    T F_x, F_y, F_z, L, M, N;
  };
  /// Servo states' derivatives into xdot (with servos) and the effective inputs u_eff.
  template <typename T>
  void Actuators(const T* x, const T* u_cmd, T* xdot, T* u_eff) const;
  template <typename T>
  AirAndAttitude<T> AirVelocityAndAttitude(const T* x, const T* v_wind_B_m_s) const;
  template <typename T>
  MainRotorState<T> MainRotor(const T* x, const T* u_eff, const AirAndAttitude<T>& air) const;
  /// Tail rotor thrust along s * y_body.
  template <typename T>
  RotorSolution<T> TailRotor(const T* x, const T* u_eff, const AirAndAttitude<T>& air) const;
  template <typename T>
  EngineState<T> EngineAndDriveTrain(const T& omega, const T* u_eff, const RotorSolution<T>& main,
                                     const RotorSolution<T>& tail) const;
  template <typename T>
  AirframeForces<T> FuselageAndTails(const T* x, const AirAndAttitude<T>& air, const RotorSolution<T>& main,
                                     const RotorSolution<T>& tail) const;
  template <typename T>
  BodyLoads<T> ForcesAndMoments(const T* x, const T& mass_kg, const AirAndAttitude<T>& air,
                                const MainRotorState<T>& mr, const RotorSolution<T>& tail,
                                const EngineState<T>& engine, const AirframeForces<T>& airframe) const;
  /// Newton-Euler, quaternion kinematics and NED position into xdot.
  template <typename T>
  void RigidBody(const T* x, const T& mass_kg, const AirAndAttitude<T>& air, const BodyLoads<T>& loads,
                 T* xdot) const;
  /// Rotor flapping, flybar and fuel into xdot.
  template <typename T>
  void FlappingAndFuel(const T* x, const T* u_eff, const MainRotorState<T>& mr, T* xdot) const;
  /// Blade-element thrust with momentum inflow (detail::SolveInflow), torque.
  template <typename T>
  RotorSolution<T> SolveRotor(const detail::RotorConstants& rotor, const T& omega_rad_s,
                              const T& theta_rad, const T& w_r_m_s, const T& v_xy2_m2_s2,
                              const T& ground_factor) const;
  /// 1/2 rho (K_uu |a| a + K_ua |a| b + K_bb |b| b) limited to 1/2 rho |K_max| (a^2 + b^2).
  template <typename T>
  T SurfaceForce(const T& a, const T& b, double K_aa, double K_ab, double K_bb, double K_max) const;
  template <typename T>
  T SmoothAbs(const T& s) const {
    using std::sqrt;
    return sqrt(s * s + T(params_.eps_speed * params_.eps_speed));
  }
  HelicopterParams params_;
  ParameterSource source_;
  HelicopterOptions options_;
  detail::HelicopterConstants k_;
  SignalLayout states_, inputs_, outputs_;
  std::vector<int> output_indices_;
};

}  // namespace heliadapt::model

// ---- template bodies ----
namespace heliadapt::model {

template <typename T>
auto Helicopter::SolveRotor(const detail::RotorConstants& rotor, const T& omega_rad_s,
                            const T& theta_rad, const T& w_r_m_s, const T& v_xy2_m2_s2,
                            const T& ground_factor) const -> RotorSolution<T> {
  using std::sqrt;
  using detail::Value;
  const T k = T(rotor.k_per_omega) * omega_rad_s;  // dT/d(w_b - v_i), kg/s
  const T a = T(rotor.two_rho_area) * ground_factor;
  const T w_b = w_r_m_s + T(2.0 / 3.0 * rotor.radius_m) * omega_rad_s * theta_rad;
  const double eps2 = params_.eps_inflow * params_.eps_inflow;
  // First iterate: a v (v_t + |v|) = k (w_b - v) with s(v) ~ v_t + |v|, exact in hover
  // (w_r = V_xy = 0, eps -> 0) for either sign of w_b.
  const double a_value = Value(a), k_value = Value(k), w_b_value = Value(w_b);
  const double v_t = std::sqrt(Value(v_xy2_m2_s2) + Value(w_r_m_s) * Value(w_r_m_s) + eps2);
  const double b_coef = a_value * v_t + k_value;
  const double w_b_abs = std::abs(w_b_value);
  const double disc = std::max(b_coef * b_coef + 4.0 * a_value * k_value * w_b_abs, 0.01 * b_coef * b_coef);
  const double start = std::copysign(2.0 * k_value * w_b_abs / (b_coef + std::sqrt(disc)), w_b_value);
  T v = T(detail::SolveInflow(a_value, k_value, w_b_value, Value(w_r_m_s), Value(v_xy2_m2_s2), eps2,
                              std::isfinite(start) ? start : 0.0));
  if constexpr (!std::is_same_v<T, double>) {
    // One Newton step in T from the root: its value moves by round-off only, and its
    // derivative part becomes dv = -(dR at fixed v) / R_v, the implicit-function derivative.
    // SolveInflow ends at a root where R rises (R_v >= 0); within 1 % of a fold of R (R_v ->
    // 0, vortex-ring state, see SolveInflow) the slope is floored, and the derivative there is
    // that of a damped step, not exact.
    const T flow = w_r_m_s - v;
    const T s = sqrt(v_xy2_m2_s2 + flow * flow + T(eps2));
    const T residual = a * v * s - k * (w_b - v);
    T slope = a * (s - v * flow / s) + k;
    const T slope_floor = T(0.01) * (a * s + k);
    if (Value(slope) < Value(slope_floor)) slope = slope_floor;
    v = v - residual / slope;
  }
  RotorSolution<T> out{k * (w_b - v), v, T(0.0)};
  // Induced power T (v_i - w_r) divided by Omega without dividing: k / Omega is a constant.
  // Profile torque C (Omega |Omega| + K_mu V_xy^2 / R^2 sign(Omega)), with |Omega| and sign
  // smoothed by eps_Omega, so that it opposes the rotation and vanishes for a stopped rotor.
  const T omega_abs = sqrt(omega_rad_s * omega_rad_s + T(params_.eps_Omega * params_.eps_Omega));
  out.torque_N_m = T(rotor.k_per_omega) * (w_b - v) * (v - w_r_m_s) +
                   T(rotor.profile_coef) * omega_rad_s *
                       (omega_abs + T(rotor.K_mu_profile / (rotor.radius_m * rotor.radius_m)) *
                                        v_xy2_m2_s2 / omega_abs);
  return out;
}

template <typename T>
T Helicopter::SurfaceForce(const T& a, const T& b, double K_aa, double K_ab, double K_bb,
                           double K_max) const {
  using std::pow;
  const T half_rho = T(0.5 * params_.rho);
  const T abs_a = SmoothAbs(a), abs_b = SmoothAbs(b);
  const T linear = half_rho * (T(K_aa) * abs_a * a + T(K_ab) * abs_a * b + T(K_bb) * abs_b * b);
  const T limit = half_rho * T(std::abs(K_max)) *
                  (a * a + b * b + T(params_.eps_speed * params_.eps_speed));
  const T ratio = linear / limit;
  T ratio_power = ratio * ratio;  // (L / L_max)^n, n = 2 * stall_half_power
  const T ratio2 = ratio_power;
  for (int i = 1; i < k_.stall_half_power; ++i) ratio_power = ratio_power * ratio2;
  if (k_.stall_root_sqrts >= 0) {
    using std::sqrt;
    T root = T(1.0) + ratio_power;
    for (int i = 0; i < k_.stall_root_sqrts; ++i) root = sqrt(root);
    return linear / root;
  }
  return linear / pow(T(1.0) + ratio_power, 1.0 / (2.0 * k_.stall_half_power));
}

template <typename T>
void Helicopter::Actuators(const T* x, const T* u_cmd, T* xdot, T* u_eff) const {
  using detail::Value;
  const HelicopterParams& P = params_;
  const double lower[kNumInputs] = {P.U_rcyc_min, P.U_pcyc_min, P.U_ped_min, P.U_col_min, P.U_thr_min};
  const double upper[kNumInputs] = {P.U_rcyc_max, P.U_pcyc_max, P.U_ped_max, P.U_col_max, P.U_thr_max};
  const double rate_max[kNumInputs] = {P.U_rcyc_rate_max, P.U_pcyc_rate_max, P.U_ped_rate_max,
                                       P.U_col_rate_max, P.U_thr_rate_max};
  auto saturate = [&](const T& value, int i) {
    if (!options_.saturation) return value;
    if (Value(value) < lower[i]) return T(lower[i]);
    if (Value(value) > upper[i]) return T(upper[i]);
    return value;
  };
  for (int i = 0; i < kNumInputs; ++i) {
    if (options_.servos) {
      const T& position = x[kNumBaseStates + 2 * i];
      const T& rate = x[kNumBaseStates + 2 * i + 1];
      const T command = saturate(u_cmd[i], i);
      T position_rate = rate;
      if (options_.rate_limits) {
        if (Value(rate) > rate_max[i]) position_rate = T(rate_max[i]);
        if (Value(rate) < -rate_max[i]) position_rate = T(-rate_max[i]);
      }
      xdot[kNumBaseStates + 2 * i] = position_rate;
      xdot[kNumBaseStates + 2 * i + 1] =
          T(P.servo_omega_n * P.servo_omega_n) * (command - position) -
          T(2.0 * P.servo_zeta * P.servo_omega_n) * rate;
      u_eff[i] = saturate(position, i);
    } else {
      u_eff[i] = saturate(u_cmd[i], i);
    }
  }
}

template <typename T>
auto Helicopter::AirVelocityAndAttitude(const T* x, const T* v_wind_B_m_s) const -> AirAndAttitude<T> {
  const T &e0 = x[kE0], &e1 = x[kE1], &e2 = x[kE2], &e3 = x[kE3];
  const T &u = x[kU], &v = x[kV], &w = x[kW];
  // Air-relative velocity at the CG (body axes): what every aerodynamic term sees. Without a
  // wind it is the inertial velocity itself (no arithmetic, so the result is unchanged).
  const T u_air = v_wind_B_m_s ? u - v_wind_B_m_s[0] : u;
  const T v_air = v_wind_B_m_s ? v - v_wind_B_m_s[1] : v;
  const T w_air = v_wind_B_m_s ? w - v_wind_B_m_s[2] : w;

  // Body-to-NED rotation matrix of the (not necessarily unit) quaternion.
  const std::array<T, 9> R_NB = QuaternionToRotation(e0, e1, e2, e3);
  return {u_air, v_air, w_air, R_NB[0], R_NB[1], R_NB[2], R_NB[3], R_NB[4], R_NB[5], R_NB[6], R_NB[7], R_NB[8]};
}

template <typename T>
auto Helicopter::MainRotor(const T* x, const T* u_eff, const AirAndAttitude<T>& air) const -> MainRotorState<T> {
  using std::cos;
  using std::sin;
  using detail::Value;
  const HelicopterParams& P = params_;
  const T &u_air = air.u_air, &v_air = air.v_air, &w_air = air.w_air;
  const T &p = x[kP], &q = x[kQ], &r = x[kR];
  const T &omega = x[kOmega], &a1 = x[kA1], &b1 = x[kB1];
  const T &a1_fb = x[kA1fb], &b1_fb = x[kB1fb];
  // Hub velocity through the air (body axes) including the rotation of the body about the CG.
  const T u_h = u_air + q * T(P.z_mr), v_h = v_air + r * T(P.x_mr) - p * T(P.z_mr), w_h = w_air - q * T(P.x_mr);
  // Thrust direction: the tip-path-plane normal, tilted aft by a1 and right by b1 (unit).
  const T n_x = -sin(a1) * cos(b1), n_y = sin(b1), n_z = -cos(a1) * cos(b1);
  const T w_r = -(n_x * u_h + n_y * v_h + n_z * w_h);  // flow into the disc from below, m/s
  const T v_xy2 = u_h * u_h + v_h * v_h + w_h * w_h - w_r * w_r;
  // Ground effect on the hub height above z = 0.
  const T hub_height = -(x[kZ] + air.r20 * T(P.x_mr) + air.r22 * T(P.z_mr));
  const double diameter = 2.0 * P.R_mr;
  T ground = T(1.0);
  if (Value(hub_height) < diameter) {
    const T gap = Value(hub_height) > 0.0 ? T(1.0) - hub_height / T(diameter) : T(1.0);
    ground = T(1.0) + T(P.K_GE) * gap * gap;
  }
  const T theta_lon = u_eff[kPcyc] + T(P.K_fb_cyc) * a1_fb;
  const T theta_lat = u_eff[kRcyc] + T(P.K_fb_cyc) * b1_fb;
  const T theta0 = u_eff[kCol];
  const RotorSolution<T> main = SolveRotor(k_.main, omega, theta0, w_r, v_xy2, ground);
  const T k_beta = T(k_.K_beta_per_omega2) * omega * omega;
  return {u_h, v_h, w_h, n_x, n_y, n_z, w_r, ground, theta_lon, theta_lat, theta0, main, k_beta};
}

template <typename T>
auto Helicopter::TailRotor(const T* x, const T* u_eff, const AirAndAttitude<T>& air) const -> RotorSolution<T> {
  const HelicopterParams& P = params_;
  const double s = P.spin_mr;
  const T &u_air = air.u_air, &v_air = air.v_air, &w_air = air.w_air;
  const T &p = x[kP], &q = x[kQ], &r = x[kR];
  const T& omega = x[kOmega];
  const T u_t = u_air + q * T(P.z_tr), v_t = v_air + r * T(P.x_tr) - p * T(P.z_tr), w_t = w_air - q * T(P.x_tr);
  const T w_r_tr = T(-s) * v_t;
  const T v_xy2_tr = u_t * u_t + w_t * w_t;
  const T omega_tr = T(P.D_tr) * omega;
  return SolveRotor(k_.tail, omega_tr, u_eff[kPed], w_r_tr, v_xy2_tr, T(1.0));
}

template <typename T>
auto Helicopter::EngineAndDriveTrain(const T& omega, const T* u_eff, const RotorSolution<T>& main,
                                     const RotorSolution<T>& tail) const -> EngineState<T> {
  const HelicopterParams& P = params_;
  const T engine_ratio = T(P.D_e / P.Omega_max) * omega;
  const T engine_torque = T(P.P_bhp * P.eta * P.D_e / P.Omega_max) * u_eff[kThr] *
                          (T(1.0) + engine_ratio - engine_ratio * engine_ratio);
  const T omega_dot =
      (engine_torque - main.torque_N_m - T(P.D_tr) * tail.torque_N_m) / T(P.I_rot);
  return {engine_ratio, engine_torque, omega_dot};
}

template <typename T>
auto Helicopter::FuselageAndTails(const T* x, const AirAndAttitude<T>& air, const RotorSolution<T>& main,
                                  const RotorSolution<T>& tail) const -> AirframeForces<T> {
  const HelicopterParams& P = params_;
  const double s = P.spin_mr;
  const T &u_air = air.u_air, &v_air = air.v_air, &w_air = air.w_air;
  const T &p = x[kP], &q = x[kQ], &r = x[kR];
  // ---- fuselage (drag in the downwash) at (0, 0, z_fus) ----
  const T half_rho = T(0.5 * P.rho);
  const T w_a = w_air - main.v_induced_m_s;
  const T X_fus = half_rho * T(P.X_uu_fus) * SmoothAbs(u_air) * u_air;
  const T Y_fus = half_rho * T(P.Y_vv_fus) * SmoothAbs(v_air) * v_air;
  const T Z_fus = half_rho * T(P.Z_ww_fus) * SmoothAbs(w_a) * w_a;

  // ---- horizontal tail at (x_ht, 0, z_ht), in the main-rotor wake ----
  const T u_ht = u_air + q * T(P.z_ht);
  const T w_ht = w_air - q * T(P.x_ht) - T(P.K_wake_ht) * main.v_induced_m_s;
  const T Z_ht = SurfaceForce(u_ht, w_ht, P.Z_uu_ht, P.Z_uw_ht, P.Z_ww_ht, P.Z_VV_ht_max);

  // ---- vertical fin at (x_vt, 0, z_vt), partly in the tail-rotor wash ----
  const T u_vt = u_air + q * T(P.z_vt);
  const T v_vt = v_air + r * T(P.x_vt) - p * T(P.z_vt) + T(s * P.K_wake_vt) * tail.v_induced_m_s;
  const T Y_vt = SurfaceForce(u_vt, v_vt, P.Y_uu_vt, P.Y_uv_vt, P.Y_vv_vt, P.Y_VV_vt_max);
  return {X_fus, Y_fus, Z_fus, Z_ht, Y_vt};
}

template <typename T>
auto Helicopter::ForcesAndMoments(const T* x, const T& mass_kg, const AirAndAttitude<T>& air,
                                  const MainRotorState<T>& mr, const RotorSolution<T>& tail,
                                  const EngineState<T>& engine, const AirframeForces<T>& airframe) const
    -> BodyLoads<T> {
  const HelicopterParams& P = params_;
  const double s = P.spin_mr;
  const T &a1 = x[kA1], &b1 = x[kB1];
  const RotorSolution<T>& main = mr.rotor;
  const T &X_fus = airframe.X_fus, &Y_fus = airframe.Y_fus, &Z_fus = airframe.Z_fus;
  const T &Z_ht = airframe.Z_ht, &Y_vt = airframe.Y_vt;
  // ---- forces (body axes) ----
  const T F_mr_x = main.thrust_N * mr.n_x, F_mr_y = main.thrust_N * mr.n_y, F_mr_z = main.thrust_N * mr.n_z;
  const T F_tr_y = T(s) * tail.thrust_N;
  const T F_x = F_mr_x + X_fus + mass_kg * T(P.g) * air.r20;
  const T F_y = F_mr_y + F_tr_y + Y_fus + Y_vt + mass_kg * T(P.g) * air.r21;
  const T F_z = F_mr_z + Z_fus + Z_ht + mass_kg * T(P.g) * air.r22;

  // ---- moments about the CG ----
  const T x_mr = T(P.x_mr), z_mr = T(P.z_mr);
  T L = -z_mr * F_mr_y + mr.k_beta * b1;                 // r_mr x F_mr, y_mr = 0
  T M = z_mr * F_mr_x - x_mr * F_mr_z + mr.k_beta * a1;
  T N = x_mr * F_mr_y + T(s) * (main.torque_N_m + T(P.I_rot) * engine.omega_dot);
  L += -T(P.z_tr) * F_tr_y;
  N += T(P.x_tr) * F_tr_y;
  L += -T(P.z_fus) * Y_fus;
  M += T(P.z_fus) * X_fus;
  M += -T(P.x_ht) * Z_ht;
  L += -T(P.z_vt) * Y_vt;
  N += T(P.x_vt) * Y_vt;
  return {F_x, F_y, F_z, L, M, N};
}

template <typename T>
void Helicopter::RigidBody(const T* x, const T& mass_kg, const AirAndAttitude<T>& air, const BodyLoads<T>& loads,
                           T* xdot) const {
  const HelicopterParams& P = params_;
  const T &e0 = x[kE0], &e1 = x[kE1], &e2 = x[kE2], &e3 = x[kE3];
  const T &u = x[kU], &v = x[kV], &w = x[kW];
  const T &p = x[kP], &q = x[kQ], &r = x[kR];
  // ---- rigid body (paper: Newton's second law in body axes) ----
  const T inv_m = T(1.0) / mass_kg;
  xdot[kU] = loads.F_x * inv_m - (q * w - r * v);
  xdot[kV] = loads.F_y * inv_m - (r * u - p * w);
  xdot[kW] = loads.F_z * inv_m - (p * v - q * u);
  const T Ixx = T(P.Ixx), Iyy = T(P.Iyy), Izz = T(P.Izz), Ixz = T(P.Ixz);
  const T h_x = Ixx * p - Ixz * r, h_y = Iyy * q, h_z = Izz * r - Ixz * p;  // I omega
  const T L_net = loads.L - (q * h_z - r * h_y);
  const T M_net = loads.M - (r * h_x - p * h_z);
  const T N_net = loads.N - (p * h_y - q * h_x);
  const T inv_det = T(1.0 / k_.inertia_det);
  xdot[kP] = (Izz * L_net + Ixz * N_net) * inv_det;
  xdot[kQ] = M_net / Iyy;
  xdot[kR] = (Ixz * L_net + Ixx * N_net) * inv_det;

  // ---- quaternion kinematics with norm restoring, NED position ----
  const T norm_gain = T(P.K_quat) * (T(1.0) - (e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3));
  xdot[kE0] = T(-0.5) * (e1 * p + e2 * q + e3 * r) + norm_gain * e0;
  xdot[kE1] = T(0.5) * (e0 * p + e2 * r - e3 * q) + norm_gain * e1;
  xdot[kE2] = T(0.5) * (e0 * q + e3 * p - e1 * r) + norm_gain * e2;
  xdot[kE3] = T(0.5) * (e0 * r + e1 * q - e2 * p) + norm_gain * e3;
  xdot[kX] = air.r00 * u + air.r01 * v + air.r02 * w;
  xdot[kY] = air.r10 * u + air.r11 * v + air.r12 * w;
  xdot[kZ] = air.r20 * u + air.r21 * v + air.r22 * w;
}

template <typename T>
void Helicopter::FlappingAndFuel(const T* x, const T* u_eff, const MainRotorState<T>& mr, T* xdot) const {
  using std::sqrt;
  const HelicopterParams& P = params_;
  const double s = P.spin_mr;
  const T &p = x[kP], &q = x[kQ];
  const T &omega = x[kOmega], &a1 = x[kA1], &b1 = x[kB1];
  const T &a1_fb = x[kA1fb], &b1_fb = x[kB1fb];
  const T inv_tau_mr = T(k_.gamma_mr / 16.0) * omega;
  const T inv_tau_fb = T(k_.gamma_fb / 16.0) * omega;
  // Flap-back 2 mu (4/3 theta0 - lambda) / tau with mu = V / (Omega R): Omega cancels except
  // in the inflow ratio lambda, whose 1/Omega is smoothed (eps_Omega) so that Omega = 0 works.
  const T omega_smooth = sqrt(omega * omega + T(P.eps_Omega * P.eps_Omega));
  const T lambda = (mr.rotor.v_induced_m_s - mr.w_r) / (omega_smooth * T(P.R_mr));
  const T flap_back = T(k_.gamma_mr / (8.0 * P.R_mr)) * (T(4.0 / 3.0) * mr.theta0 - lambda);
  const T K_x = T(s * k_.K_cross);
  xdot[kA1] = -q + inv_tau_mr * (-a1 + mr.theta_lon + K_x * b1) + flap_back * mr.u_h;
  xdot[kB1] = -p + inv_tau_mr * (-b1 + mr.theta_lat - K_x * a1) - flap_back * mr.v_h;
  xdot[kA1fb] = -q + inv_tau_fb * (-a1_fb + T(P.K_cyc_fb) * u_eff[kPcyc]);
  xdot[kB1fb] = -p + inv_tau_fb * (-b1_fb + T(P.K_cyc_fb) * u_eff[kRcyc]);
  xdot[kLambdaF] = T(-P.mdot_max / P.m_f) * u_eff[kThr];
}

template <typename T>
void Helicopter::Evaluate(const T* x, const T* u_cmd, const T* v_wind_B_m_s, T* xdot,
                          Diagnostics* diagnostics) const {
  (void)diagnostics;  // filled for T = double only
  const HelicopterParams& P = params_;

  // Actuators: effective inputs (servo positions or commands).
  T u_eff[kNumInputs];
  Actuators(x, u_cmd, xdot, u_eff);

  const T &omega = x[kOmega], &lambda_f = x[kLambdaF];
  const T mass_kg = T(P.m_e) + lambda_f * T(P.m_f);
  const AirAndAttitude<T> air = AirVelocityAndAttitude(x, v_wind_B_m_s);
  const MainRotorState<T> mr = MainRotor(x, u_eff, air);
  const RotorSolution<T>& main = mr.rotor;
  const RotorSolution<T> tail = TailRotor(x, u_eff, air);
  const EngineState<T> engine = EngineAndDriveTrain(omega, u_eff, main, tail);
  const AirframeForces<T> airframe = FuselageAndTails(x, air, main, tail);
  const BodyLoads<T> loads = ForcesAndMoments(x, mass_kg, air, mr, tail, engine, airframe);
  RigidBody(x, mass_kg, air, loads, xdot);

  // Rotor speed, flapping, flybar, fuel.
  xdot[kOmega] = engine.omega_dot;
  FlappingAndFuel(x, u_eff, mr, xdot);

  if constexpr (std::is_same_v<T, double>) {
    if (diagnostics != nullptr) {
      diagnostics->thrust_mr_N = main.thrust_N;
      diagnostics->v_induced_mr_m_s = main.v_induced_m_s;
      diagnostics->torque_mr_N_m = main.torque_N_m;
      diagnostics->thrust_tr_N = tail.thrust_N;
      diagnostics->v_induced_tr_m_s = tail.v_induced_m_s;
      diagnostics->torque_tr_N_m = tail.torque_N_m;
      diagnostics->power_required_W = (main.torque_N_m + P.D_tr * tail.torque_N_m) * omega;
      diagnostics->power_engine_W = engine.engine_torque * omega;
      const T& engine_ratio = engine.engine_ratio;
      diagnostics->power_available_W =
          P.P_bhp * P.eta * engine_ratio * (1.0 + engine_ratio - engine_ratio * engine_ratio);
      diagnostics->ground_factor = mr.ground;
    }
  }
}

}  // namespace heliadapt::model
