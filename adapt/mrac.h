#pragma once
// Seed 000's quadrotor altitude controllers (000_a13d343e327675f5.txt, sections 3.4, 4, 5 and
// its appendix code) as adapt::Controller implementations for the Quadrotor plant:
//
//   "cascade"        P on altitude (40 Hz) -> vertical-speed command v_c; PI on vertical speed
//                    (200 Hz) -> collective throttle; attitude held level by a PD loop.
//   "mit_mrac"       the same loop, the throttle multiplied by a gain theta adapted with the
//                    MIT rule  theta_dot = -gamma e |v_ref|                (eqs. 3.9, 3.23, 4.4)
//   "spr_mrac"       theta adapted with the Lyapunov (SPR) rule  theta_dot = -gamma e |v_c|
//                                                                          (eqs. 3.22, 3.23)
//   "modified_mrac"  MIT adaptation plus a PID on the model error e          (eq. 3.25, M-MRAC)
//
// with e = v - v_ref, v the measured vertical speed (up positive, m/s), v_ref = G(s) v_c the
// reference model (G1, G2 or G_s of section 4.3), and the throttle law of the appendix
//   P = theta (P_0 + P_PI) - (k_p e + k_i int e dt + k_d de/dt),
// P in throttle percent (100 % = every motor at command_max; P_0 the trim's hover throttle),
// i.e. theta multiplies the ABSOLUTE throttle (section 4.4: the output is read as 0..100, not
// -50..+50), which is why the regressor is |v_ref| and not v_ref (the sign fix).
//
// Composite option (CMRAC, adapt/cmrac.h, for the three MRAC laws; composite_rate_1_s > 0,
// off by default). The vertical dynamics under the throttle law are v_dot = k P - g with P the
// applied throttle (before the tilt compensation, which keeps the vertical thrust at P T_1%)
// and k = T_1% / m unknown through the mass; the design's k_nom = g / P_0 (the trim's hover
// throttle). theta multiplies the absolute throttle, so its ideal value theta* = k_nom / k
// (= m / m_nom: theta* P_0 holds the real weight) satisfies theta* (v_dot + g) = k_nom P, linear
// in theta*. Filtered with lambda_f / (s + lambda_f) (seed 004's filters; lambda_f (v - v_f)
// is the filtered v_dot, the constant g passes unchanged):
//   phi = lambda_f (v - v_f) + g,   Y = k_nom P_f,   e_Y = theta phi - Y = (theta - theta*) phi,
// and the prediction-error gradient, normalized by g^2 so that its gain is a rate,
//   theta_dot_c = -gamma_c e_Y phi / g^2      (theta - theta* decays as e^(-gamma_c t) near hover)
// is added to the law's theta_dot (the same step limits apply). The seed's MIT/SPR rules are not
// Lyapunov designs, so the sum has no global guarantee; the composite term alone has
// V = (theta - theta*)^2 / 2, V_dot = -gamma_c (theta - theta*)^2 phi^2 / g^2 <= 0.
//
// Signals: the plant's 13 outputs (e0..e3, u, v, w, p, q, r, x, y, z; NED, z down) in, the four
// absolute motor commands U_m1..U_m4 out. The commanded output is "z" (m, down: altitude
// 1.5 m is z = -1.5).

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "adapt/controller.h"
#include "core/config.h"
#include "core/signals.h"
#include "heli_model/plant.h"

namespace heliadapt::adapt {

enum class QuadAltitudeLaw { kCascade, kMit, kSpr, kModified };

/// G(s) = (a s + b) / (s^2 + c1 s + c2) from v_c to v_ref (seed section 4.3).
struct SecondOrderReference {
  double a = 0.0;    ///< numerator s coefficient, 1
  double b = 90.0;   ///< numerator constant, 1/s^2
  double c1 = 17.0;  ///< denominator s coefficient, 1/s
  double c2 = 90.0;  ///< denominator constant, 1/s^2
};

/// The seed's reference models by name: "g1" (2.995 s + 55.78)/(s^2 + 8.042 s + 55.78),
/// "g2" 45.69/(s^2 + 6.665 s + 45.69) (the printed s coefficient is OCR-damaged, see
/// docs/mrac.md), "gs" 90/(s^2 + 17 s + 90). Aborts on another name.
SecondOrderReference SeedReferenceModel(const std::string& name);

struct QuadAltitudeOptions {
  QuadAltitudeLaw law = QuadAltitudeLaw::kCascade;

  // Rates: Update() runs at controller_rate_hz; the speed loop every
  // controller_rate_hz / speed_loop_rate_hz calls, the altitude loop every
  // controller_rate_hz / altitude_loop_rate_hz calls (both must be whole numbers).
  double controller_rate_hz = 200.0;
  double speed_loop_rate_hz = 200.0;    ///< seed section 4.1: PI on vertical speed at 200 Hz
  double altitude_loop_rate_hz = 40.0;  ///< seed section 4.1: P on altitude at 40 Hz

  // Altitude P (the seed's "first controller").
  double kp_altitude_1_s = 0.5;  ///< seed section 5.1.1: k_p of the first controller 0.5
  double max_climb_rate_m_s =
      1.0;  ///< |v_c| limit, m/s (seed: "limitation of the first controller", no value)

  // Vertical-speed PI (the seed's "second controller"), throttle percent.
  // Not in the seed: chosen for G1's damping (zeta 0.54) at w_n = 6 rad/s on the nominal Mambo
  // (1 % throttle = 9.81/47.3 m/s^2), which reproduces the seed's lowest point without
  // adaptation (1.34 m at 1.5x mass; measured 1.347 m), docs/mrac.md.
  double kp_speed_pct_per_m_s = 31.2;  ///< %/(m/s)
  double ki_speed_pct_per_m = 173.6;   ///< %/m
  bool speed_anti_windup = true;       ///< hold the PI integral while the throttle saturates

  // Attitude PD (level, yaw held at the trim's heading): torque = J (w^2 angle_error - 2 zeta w
  // rate).
  double attitude_bandwidth_rad_s = 15.0;  ///< roll and pitch natural frequency
  double yaw_bandwidth_rad_s = 5.0;        ///< yaw natural frequency
  double attitude_damping = 0.8;           ///< zeta, 1
  bool tilt_compensation = true;           ///< thrust / (cos phi cos theta), cos product >= 0.5

  // MRAC (ignored by the cascade).
  std::string reference_model_name = "g1";  ///< g1 | g2 | gs | custom
  SecondOrderReference reference = SeedReferenceModel("g1");
  int derivative_average_samples = 10;  ///< seed appendix: D part averaged over 10 samples
  double gamma_s_m2 = 7.0;              ///< adaptation gain, s/m^2 (seed 5.1: 7; SPR default 4)
  bool absolute_regressor = true;       ///< section 4.4 sign fix: |v_ref| (|v_c| for SPR)
  double theta_initial = 1.0;
  double theta_min = 0.1;  ///< seed appendix: adaptation stops at theta <= 0.1
  double theta_max = 5.0;  ///< seed appendix: maxAdaptationIntegrationMIT = 5
  double composite_rate_1_s = 0.0;      ///< gamma_c of the composite term, 1/s (0: off)
  double composite_filter_rad_s = 10.0;  ///< lambda_f of its filters, 1/s (seed 004: 10)

  // Modified MRAC: PID on e (seed section 5.1: k_p 4, k_i 2, k_d 0.3).
  double kp_error_pct_per_m_s = 4.0;     ///< %/(m/s)
  double ki_error_pct_per_m = 2.0;       ///< %/m
  double kd_error_pct_per_m_s2 = 0.3;    ///< %/(m/s^2)
  double error_integral_limit_m = 15.0;  ///< seed appendix: maxAdaptationIntegration = 15

  /// Empty when valid, else the bad field and why.
  std::string Validate() const;
};

/// Whether the quadrotor can hover at `mass_scale` times its mass: the largest thrust out of
/// ground effect (4 k_f Omega_top^2) against the scaled weight.
struct HoverFeasibility {
  bool feasible = false;
  double thrust_to_weight = 0.0;        ///< at the scaled mass, 1
  double hover_command = 0.0;           ///< per motor at the scaled mass (not clipped), 1
  double command_max = 0.0;             ///< per motor, 1
  double hover_throttle_percent = 0.0;  ///< hover_command / command_max, %
  std::string message;
};
/// `plant` must be a Quadrotor (aborts otherwise); its mass is the reference for mass_scale.
HoverFeasibility QuadHoverFeasibility(const model::Plant& plant, double mass_scale);

/// The seed's discrete reference model (appendix "nextRef()"), one step per speed-loop sample:
/// the input's backward-difference derivative averaged over the last N samples, numerator
/// alpha = a d + b u, then the double integrator i1 += (alpha - c1 i1 - c2 i2) dt, i2 += i1 dt
/// (semi-implicit Euler, feedback from the previous step as printed), output i2.
class DiscreteReferenceModel {
 public:
  DiscreteReferenceModel(const SecondOrderReference& g, int derivative_average_samples);
  /// Next reference output for `input` held over `dt_s`. No heap allocation.
  double Step(double input, double dt_s);
  void Reset();
  double output() const { return i2_; }

 private:
  SecondOrderReference g_;
  double i1_ = 0.0, i2_ = 0.0, feedback_ = 0.0, last_input_ = 0.0;
  Eigen::VectorXd derivatives_;  // ring buffer of the last N derivatives
  int next_ = 0;
};

class QuadAltitudeController final : public Controller {
 public:
  /// `plant` must be a Quadrotor (its mixer, inertia and command limits are used; its mass is
  /// not: the hover throttle comes from u0, so a perturbed plant with the nominal trim is the
  /// seed's mass-step scenario). x0 (17), u0 (4): the trim the loops are built around.
  /// Throws InputError when options.Validate() fails.
  QuadAltitudeController(const QuadAltitudeOptions& options, const model::Plant& plant,
                         const Eigen::VectorXd& x0, const Eigen::VectorXd& u0);

  std::string name() const override;
  const SignalLayout& commanded_outputs() const override { return commanded_; }
  /// Gains of the law: cascade 3 altitude-loop + 6 attitude = 9; MIT/SPR + theta = 10;
  /// modified + 3 PID gains = 13.
  int num_parameters() const override;
  /// Cascade: 1 (PI integral). MRAC: + 2 reference-model states + the derivative averaging
  /// buffer when a != 0 + 2 ideal-altitude model states (for ReferenceOutputs); modified
  /// MRAC: + error integral + previous error.
  int num_filter_states() const override;

  void Reset() override;
  void Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
              Eigen::VectorXd* u) override;

  void SetAdaptation(bool enabled) override { adapting_ = enabled; }
  bool adaptive() const override { return options_.law != QuadAltitudeLaw::kCascade; }
  /// z of the ideal loop: the altitude P closed around the reference model, integrated (what
  /// the altitude would be if the inner loop behaved exactly like G(s)); empty for cascade.
  Eigen::VectorXd ReferenceOutputs() const override;
  double ParameterNorm() const override { return theta_; }
  nlohmann::json ParametersJson() const override;

  const QuadAltitudeOptions& options() const { return options_; }
  double theta() const { return theta_; }
  double reference_speed_m_s() const { return v_ref_; }
  double speed_command_m_s() const { return v_c_; }
  double hover_throttle_percent() const { return hover_throttle_pct_; }
  /// Throttle percent that Update() last applied (before the tilt compensation).
  double throttle_percent() const { return throttle_pct_; }

  /// theta_dot of the law for model error e = v - v_ref and regressor value `regressor`
  /// (v_ref for MIT, v_c for SPR): -gamma e |regressor| with the sign fix, -gamma e regressor
  /// without (eqs. 3.9, 3.22, section 4.4).
  static double ThetaRate(double gamma, double e, double regressor, bool absolute_regressor);

 private:
  QuadAltitudeOptions options_;
  SignalLayout commanded_;
  int altitude_divider_ = 1, speed_divider_ = 1;
  double period_s_ = 0.005;
  double hover_throttle_pct_ = 0.0;
  double thrust_per_pct_N_ = 0.0;  // collective thrust of 1 % throttle, N
  double command_min_ = 0.0, command_max_ = 0.0;
  Eigen::Matrix4d mixer_;    // U = mixer_ [T; L; M; N]
  Eigen::Vector3d inertia_;  // Ixx, Iyy, Izz
  double psi_trim_rad_ = 0.0, phi_trim_rad_ = 0.0, theta_trim_rad_ = 0.0;

  // State.
  long calls_ = 0;
  bool initialized_ = false;
  bool adapting_ = true;
  double v_c_ = 0.0, v_ref_ = 0.0;
  double speed_integral_m_ = 0.0;
  double theta_ = 1.0;
  double error_integral_m_ = 0.0, previous_error_m_s_ = 0.0;
  double throttle_pct_ = 0.0;
  DiscreteReferenceModel reference_, ideal_reference_;
  double ideal_altitude_m_ = 0.0, ideal_v_c_ = 0.0;
  // Composite term: filtered climb rate and throttle, the last prediction error.
  bool composite_started_ = false;
  double climb_f_m_s_ = 0.0, throttle_f_pct_ = 0.0, prediction_error_m_s2_ = 0.0;

 public:
  /// e_Y of the composite term at the last speed-loop step, m/s^2 (0 when off).
  double prediction_error_m_s2() const { return prediction_error_m_s2_; }
};

/// True for cascade, mit_mrac, spr_mrac, modified_mrac.
bool IsQuadAltitudeController(const std::string& name);

/// Reads the options of controller `name` from its configuration section (nullptr: every
/// default). Keys and defaults are listed in docs/mrac.md; keys of another law are not read,
/// so the caller's CheckAllKeysUsed() refuses them. Throws InputError.
QuadAltitudeOptions ReadQuadAltitudeOptions(const std::string& name, const ConfigNode* node,
                                            double controller_rate_hz);

/// name: cascade | mit_mrac | spr_mrac | modified_mrac. `node` is the controller's section
/// (nullptr: defaults from the seed). x0, u0: the trim the loops are built around (nominal
/// mass hover), controller_rate_hz the rate Update() is called at. Throws InputError.
std::unique_ptr<Controller> MakeQuadAltitudeController(
    const std::string& name, const ConfigNode* node, const model::Plant& plant,
    const Eigen::VectorXd& x0, const Eigen::VectorXd& u0, double controller_rate_hz);
/// Same, with a section that is present.
std::unique_ptr<Controller> MakeQuadAltitudeController(
    const std::string& name, const ConfigNode& node, const model::Plant& plant,
    const Eigen::VectorXd& x0, const Eigen::VectorXd& u0, double controller_rate_hz);

}  // namespace heliadapt::adapt
