#include "heli_model/helicopter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace heliadapt::model {

namespace {
using H = HelicopterParams;
constexpr double kBig = 1e6;
}  // namespace

// Ranges are what is physically possible (a mass is positive, an efficiency at most 1, a
// drag area opposes the motion), not what is plausible for one class of helicopter.
const ParameterSpec<HelicopterParams> kHelicopterParameters[kNumHelicopterParameters] = {
    {"m_e", "kg", &H::m_e, 1e-6, kBig, "empty mass (without fuel)"},
    {"m_f", "kg", &H::m_f, 1e-6, kBig, "fuel mass, full tank"},
    {"g", "m/s^2", &H::g, 0.0, 100.0, "gravitational acceleration"},
    {"Ixx", "kg m^2", &H::Ixx, 1e-9, kBig, "roll moment of inertia"},
    {"Iyy", "kg m^2", &H::Iyy, 1e-9, kBig, "pitch moment of inertia"},
    {"Izz", "kg m^2", &H::Izz, 1e-9, kBig, "yaw moment of inertia"},
    {"x_mr", "m", &H::x_mr, -100.0, 100.0, "main-rotor hub ahead of the CG"},
    {"z_mr", "m", &H::z_mr, -100.0, 100.0, "main-rotor hub below the CG (negative: above)"},
    {"R_mr", "m", &H::R_mr, 1e-3, 100.0, "main-rotor radius"},
    {"a_mr", "1/rad", &H::a_mr, 1e-3, 20.0, "main-rotor blade lift-curve slope"},
    {"b_mr", "1", &H::b_mr, 1.0, 12.0, "main-rotor blade count", true},
    {"c_mr", "m", &H::c_mr, 1e-4, 10.0, "main-rotor blade chord"},
    {"CD0_mr", "1", &H::CD0_mr, 0.0, 1.0, "main-rotor blade profile drag coefficient"},
    {"I_b", "kg m^2", &H::I_b, 1e-9, kBig, "main-rotor blade flap inertia about the hinge"},
    {"K_GE", "1", &H::K_GE, 0.0, 10.0, "ground-effect gain: inflow mass-flow factor 1 + K_GE at the ground"},
    {"R_FB", "m", &H::R_FB, 1e-3, 100.0, "flybar radius to the paddle tip"},
    {"a_FB", "1/rad", &H::a_FB, 1e-3, 20.0, "flybar paddle lift-curve slope"},
    {"c_FB", "m", &H::c_FB, 1e-4, 10.0, "flybar paddle chord"},
    {"s_FB", "m", &H::s_FB, 1e-4, 100.0, "flybar paddle span"},
    {"I_FB", "kg m^2", &H::I_FB, 1e-9, kBig, "flybar flap inertia"},
    {"K_cyc_fb", "1", &H::K_cyc_fb, -10.0, 10.0, "cyclic input to flybar paddle pitch gain"},
    {"K_fb_cyc", "1", &H::K_fb_cyc, -10.0, 10.0, "flybar flapping to main-rotor cyclic pitch gain"},
    {"rho", "kg/m^3", &H::rho, 1e-3, 10.0, "air density"},
    {"x_tr", "m", &H::x_tr, -100.0, 100.0, "tail-rotor hub ahead of the CG (negative: behind)"},
    {"z_tr", "m", &H::z_tr, -100.0, 100.0, "tail-rotor hub below the CG"},
    {"D_tr", "1", &H::D_tr, 1e-3, 100.0, "tail-rotor to main-rotor speed ratio"},
    {"R_tr", "m", &H::R_tr, 1e-3, 100.0, "tail-rotor radius"},
    {"a_tr", "1/rad", &H::a_tr, 1e-3, 20.0, "tail-rotor blade lift-curve slope"},
    {"b_tr", "1", &H::b_tr, 1.0, 12.0, "tail-rotor blade count", true},
    {"c_tr", "m", &H::c_tr, 1e-4, 10.0, "tail-rotor blade chord"},
    {"CD0_tr", "1", &H::CD0_tr, 0.0, 1.0, "tail-rotor blade profile drag coefficient"},
    {"P_bhp", "W", &H::P_bhp, 0.0, 1e8, "engine maximum brake power"},
    {"eta", "1", &H::eta, 0.0, 1.0, "drive-train efficiency"},
    {"Omega_max", "rad/s", &H::Omega_max, 1e-3, 1e5, "engine speed of maximum power"},
    {"mdot_max", "kg/s", &H::mdot_max, 0.0, 100.0, "fuel flow at full throttle"},
    {"D_e", "1", &H::D_e, 1e-3, 1000.0, "engine to main-rotor speed ratio"},
    {"z_fus", "m", &H::z_fus, -100.0, 100.0, "fuselage aerodynamic centre below the CG"},
    {"X_uu_fus", "m^2", &H::X_uu_fus, -1e4, 0.0, "fuselage drag area along x (negative)"},
    {"Y_vv_fus", "m^2", &H::Y_vv_fus, -1e4, 0.0, "fuselage drag area along y (negative)"},
    {"Z_ww_fus", "m^2", &H::Z_ww_fus, -1e4, 0.0, "fuselage drag area along z (negative)"},
    {"x_ht", "m", &H::x_ht, -100.0, 100.0, "horizontal tail ahead of the CG"},
    {"z_ht", "m", &H::z_ht, -100.0, 100.0, "horizontal tail below the CG"},
    {"Z_uu_ht", "m^2", &H::Z_uu_ht, -1e4, 1e4, "horizontal tail incidence lift area (|u| u term)"},
    {"Z_uw_ht", "m^2", &H::Z_uw_ht, -1e4, 0.0, "horizontal tail lift-slope area S CL_alpha (negative)"},
    {"Z_ww_ht", "m^2", &H::Z_ww_ht, -1e4, 0.0, "horizontal tail normal drag area (|w| w term)"},
    {"Z_VV_ht_max", "m^2", &H::Z_VV_ht_max, -1e4, -1e-9, "horizontal tail stall limit area (negative)"},
    {"x_vt", "m", &H::x_vt, -100.0, 100.0, "vertical fin ahead of the CG"},
    {"z_vt", "m", &H::z_vt, -100.0, 100.0, "vertical fin below the CG"},
    {"Y_uu_vt", "m^2", &H::Y_uu_vt, -1e4, 1e4, "fin incidence side-force area (|u| u term)"},
    {"Y_uv_vt", "m^2", &H::Y_uv_vt, -1e4, 0.0, "fin lift-slope area S CL_alpha (negative)"},
    {"Y_vv_vt", "m^2", &H::Y_vv_vt, -1e4, 0.0, "fin normal drag area (|v| v term)"},
    {"Y_VV_vt_max", "m^2", &H::Y_VV_vt_max, -1e4, -1e-9, "fin stall limit area (negative)"},
    {"Ixz", "kg m^2", &H::Ixz, -kBig, kBig, "product of inertia (I = [Ixx 0 -Ixz; 0 Iyy 0; -Ixz 0 Izz])"},
    {"e_mr", "m", &H::e_mr, 0.0, 100.0, "main-rotor flapping hinge offset"},
    {"spin_mr", "1", &H::spin_mr, -1.0, 1.0, "main-rotor rotation: +1 counter-clockwise seen from above, -1 clockwise", true},
    {"I_rot", "kg m^2", &H::I_rot, 1e-9, kBig, "drive-train inertia referred to the main-rotor shaft"},
    {"Omega_nom", "rad/s", &H::Omega_nom, 1e-3, 1e5, "nominal main-rotor speed"},
    {"K_mu_profile", "1", &H::K_mu_profile, 0.0, 100.0, "profile power growth with advance ratio squared"},
    {"K_wake_ht", "1", &H::K_wake_ht, 0.0, 10.0, "main-rotor downwash at the horizontal tail per v_i"},
    {"K_wake_vt", "1", &H::K_wake_vt, 0.0, 10.0, "tail-rotor wash at the fin per tail v_i"},
    {"eps_speed", "m/s", &H::eps_speed, 1e-9, 10.0, "smoothing of |s| as sqrt(s^2 + eps^2)"},
    {"eps_inflow", "m/s", &H::eps_inflow, 1e-9, 10.0, "smoothing of the momentum-theory flow speed"},
    {"eps_Omega", "rad/s", &H::eps_Omega, 1e-9, 1e3, "smoothing of |Omega| in the inflow ratio and the profile torque"},
    {"stall_sharpness", "1", &H::stall_sharpness, 2.0, 64.0, "exponent n of the smooth stall limit (even)", true},
    {"K_quat", "1/s", &H::K_quat, 0.0, 1e3, "quaternion norm-restoring gain"},
    {"servo_omega_n", "rad/s", &H::servo_omega_n, 1e-3, 1e5, "servo natural frequency"},
    {"servo_zeta", "1", &H::servo_zeta, 0.0, 100.0, "servo damping ratio"},
    {"U_rcyc_min", "rad", &H::U_rcyc_min, -1.6, 1.6, "roll cyclic lower limit"},
    {"U_rcyc_max", "rad", &H::U_rcyc_max, -1.6, 1.6, "roll cyclic upper limit"},
    {"U_pcyc_min", "rad", &H::U_pcyc_min, -1.6, 1.6, "pitch cyclic lower limit"},
    {"U_pcyc_max", "rad", &H::U_pcyc_max, -1.6, 1.6, "pitch cyclic upper limit"},
    {"U_ped_min", "rad", &H::U_ped_min, -1.6, 1.6, "tail-rotor collective lower limit"},
    {"U_ped_max", "rad", &H::U_ped_max, -1.6, 1.6, "tail-rotor collective upper limit"},
    {"U_col_min", "rad", &H::U_col_min, -1.6, 1.6, "main-rotor collective lower limit"},
    {"U_col_max", "rad", &H::U_col_max, -1.6, 1.6, "main-rotor collective upper limit"},
    {"U_thr_min", "1", &H::U_thr_min, 0.0, 1.0, "throttle lower limit"},
    {"U_thr_max", "1", &H::U_thr_max, 0.0, 1.0, "throttle upper limit"},
    {"U_rcyc_rate_max", "rad/s", &H::U_rcyc_rate_max, 1e-6, 1e4, "roll cyclic servo rate limit"},
    {"U_pcyc_rate_max", "rad/s", &H::U_pcyc_rate_max, 1e-6, 1e4, "pitch cyclic servo rate limit"},
    {"U_ped_rate_max", "rad/s", &H::U_ped_rate_max, 1e-6, 1e4, "pedal servo rate limit"},
    {"U_col_rate_max", "rad/s", &H::U_col_rate_max, 1e-6, 1e4, "collective servo rate limit"},
    {"U_thr_rate_max", "1/s", &H::U_thr_rate_max, 1e-6, 1e4, "throttle servo rate limit"},
};

namespace detail {

// A hand-written safeguarded Newton iteration (Newton kept inside a bracket, bisection when a
// step leaves it, as in Press et al., Numerical Recipes, "rtsafe") rather than a library
// root finder: it runs inside every derivative evaluation, must not allocate, and the bracket
// comes from the physics (0 and w_b) for free. Boost.Math's newton_raphson_iterate would do the
// same but is not among the project's dependencies; GSL's solvers allocate their state.
double SolveInflow(double a, double k, double w_b, double w_r, double v_xy2, double eps2,
                   double v_start) {
  if (!std::isfinite(a) || !std::isfinite(k) || !std::isfinite(w_b) || !std::isfinite(w_r) ||
      !std::isfinite(v_xy2) || !std::isfinite(eps2)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  auto residual = [&](double v) {
    const double flow = w_r - v;
    return a * v * std::sqrt(v_xy2 + flow * flow + eps2) - k * (w_b - v);
  };
  double lo = std::min(0.0, w_b), hi = std::max(0.0, w_b);
  double r_lo = residual(lo), r_hi = residual(hi);
  // For k >= 0 the bracket [min(0, w_b), max(0, w_b)] holds a root; otherwise (a rotor turning
  // backwards) widen it: R ~ a v |v| for large |v|, so a few doublings suffice.
  for (int i = 0; i < 200 && r_lo > 0.0; ++i) r_lo = residual(lo = 2.0 * lo - 1.0);
  for (int i = 0; i < 200 && r_hi < 0.0; ++i) r_hi = residual(hi = 2.0 * hi + 1.0);
  if (r_lo == 0.0) return lo;
  if (r_hi == 0.0) return hi;
  HELIADAPT_CHECK(r_lo < 0.0 && r_hi > 0.0, "inflow residual has no sign change in its bracket");
  double v = std::clamp(v_start, lo, hi);
  // Bisection halves the bracket, Newton converges quadratically near the root: 200 steps
  // reach round-off from any bracket a double can hold.
  for (int i = 0; i < 200; ++i) {
    const double flow = w_r - v;
    const double s = std::sqrt(v_xy2 + flow * flow + eps2);
    const double r = a * v * s - k * (w_b - v);
    if (r == 0.0) return v;
    if (r < 0.0) {
      lo = v;
    } else {
      hi = v;
    }
    const double slope = a * (s - v * flow / s) + k;
    const double newton = slope > 0.0 ? v - r / slope : v;
    if (newton > lo && newton < hi) {
      // The error after a Newton step of size h is about h^2 R'' / (2 R') ~ h^2 / |v|: a
      // step below 1e-9 |v| leaves 1e-18 |v|, below round-off.
      const double step = newton - v;
      v = newton;
      if (std::abs(step) <= 1e-9 * std::abs(v) + 1e-12) break;
    } else {
      v = 0.5 * (lo + hi);
      if (hi - lo <= 4e-16 * std::abs(v) + 1e-300) break;
    }
  }
  return v;
}

}  // namespace detail

namespace {

detail::RotorConstants MakeRotor(double rho, double radius, double lift_slope, double blades,
                                 double chord, double cd0, double K_mu) {
  detail::RotorConstants rotor;
  rotor.radius_m = radius;
  rotor.area_m2 = std::numbers::pi * radius * radius;
  rotor.k_per_omega = rho * radius * radius * lift_slope * blades * chord / 4.0;
  rotor.two_rho_area = 2.0 * rho * rotor.area_m2;
  const double solidity = blades * chord / (std::numbers::pi * radius);
  rotor.profile_coef = rho * rotor.area_m2 * solidity * cd0 * radius * radius * radius / 8.0;
  rotor.K_mu_profile = K_mu;
  return rotor;
}

SignalLayout MakeStates(bool servos) {
  std::vector<SignalInfo> list = {
      {"e0", "1", "attitude quaternion (body to NED), scalar part"},
      {"e1", "1", "attitude quaternion, x part"},
      {"e2", "1", "attitude quaternion, y part"},
      {"e3", "1", "attitude quaternion, z part"},
      {"u", "m/s", "body-axis velocity, forward"},
      {"v", "m/s", "body-axis velocity, right"},
      {"w", "m/s", "body-axis velocity, down"},
      {"p", "rad/s", "body roll rate"},
      {"q", "rad/s", "body pitch rate"},
      {"r", "rad/s", "body yaw rate"},
      {"x", "m", "NED position, north"},
      {"y", "m", "NED position, east"},
      {"z", "m", "NED position, down (altitude = -z)"},
      {"Omega", "rad/s", "main-rotor speed"},
      {"a1", "rad", "main-rotor tip-path-plane longitudinal flapping (aft positive)"},
      {"b1", "rad", "main-rotor tip-path-plane lateral flapping (right positive)"},
      {"a1_fb", "rad", "flybar longitudinal flapping"},
      {"b1_fb", "rad", "flybar lateral flapping"},
      {"lambda_f", "1", "fraction of fuel left"},
  };
  if (servos) {
    const char* names[] = {"U_rcyc", "U_pcyc", "U_ped", "U_col", "U_thr"};
    const char* units[] = {"rad", "rad", "rad", "rad", "1"};
    const char* rate_units[] = {"rad/s", "rad/s", "rad/s", "rad/s", "1/s"};
    for (int i = 0; i < 5; ++i) {
      list.push_back({std::string(names[i]) + "_servo", units[i], std::string("servo position of ") + names[i]});
      list.push_back({std::string(names[i]) + "_servo_rate", rate_units[i], std::string("servo rate of ") + names[i]});
    }
  }
  return SignalLayout(std::move(list));
}

}  // namespace

Helicopter::Helicopter(HelicopterParams params, ParameterSource source, HelicopterOptions options)
    : params_(params), source_(std::move(source)), options_(options) {
  for (const auto& spec : kHelicopterParameters) {
    HELIADAPT_CHECK(spec.name != nullptr, "kHelicopterParameters has fewer entries than declared");
  }
  const HelicopterParams& P = params_;
  const std::string& file = source_.file;
  // `involved`: the parameters of the constraint (a perturbation of one of them is blamed).
  auto fail = [&](const std::string& key, const std::string& problem, const std::vector<std::string>& involved) {
    throw CrossParameterError(source_, key, problem, involved);
  };
  if (P.spin_mr != 1.0 && P.spin_mr != -1.0) fail("spin_mr", "must be +1 or -1", {"spin_mr"});
  if (P.Ixx * P.Izz - P.Ixz * P.Ixz <= 0.0) {
    fail("Ixz", "inertia matrix is not positive definite: Ixx Izz - Ixz^2 <= 0", {"Ixx", "Izz", "Ixz"});
  }
  if (P.e_mr >= P.R_mr) {
    fail("e_mr", "hinge offset must be smaller than the rotor radius R_mr", {"e_mr", "R_mr"});
  }
  if (P.s_FB > P.R_FB) fail("s_FB", "paddle span must not exceed the flybar radius R_FB", {"s_FB", "R_FB"});
  if (static_cast<int>(P.stall_sharpness) % 2 != 0) fail("stall_sharpness", "must be even", {"stall_sharpness"});
  const double limits[5][2] = {{P.U_rcyc_min, P.U_rcyc_max}, {P.U_pcyc_min, P.U_pcyc_max},
                               {P.U_ped_min, P.U_ped_max}, {P.U_col_min, P.U_col_max},
                               {P.U_thr_min, P.U_thr_max}};
  const char* limit_names[][2] = {{"U_rcyc_min", "U_rcyc_max"}, {"U_pcyc_min", "U_pcyc_max"}, {"U_ped_min", "U_ped_max"},
                                  {"U_col_min", "U_col_max"}, {"U_thr_min", "U_thr_max"}};
  for (int i = 0; i < 5; ++i) {
    if (!(limits[i][0] < limits[i][1])) {
      fail(limit_names[i][1], "upper limit must exceed the lower limit", {limit_names[i][0], limit_names[i][1]});
    }
  }
  if (options_.rate_limits && !options_.servos) {
    throw InputError(file, 0, "rate_limits", "servo rate limits need servos: true");
  }

  k_.main = MakeRotor(P.rho, P.R_mr, P.a_mr, P.b_mr, P.c_mr, P.CD0_mr, P.K_mu_profile);
  k_.tail = MakeRotor(P.rho, P.R_tr, P.a_tr, P.b_tr, P.c_tr, P.CD0_tr, P.K_mu_profile);
  k_.gamma_mr = P.rho * P.a_mr * P.c_mr * std::pow(P.R_mr, 4) / P.I_b;
  k_.gamma_fb = P.rho * P.a_FB * P.c_FB * (std::pow(P.R_FB, 4) - std::pow(P.R_FB - P.s_FB, 4)) / P.I_FB;
  const double nu2_minus_1 = 1.5 * P.e_mr / (P.R_mr - P.e_mr);
  k_.K_cross = 8.0 * nu2_minus_1 / k_.gamma_mr;
  k_.K_beta_per_omega2 = 0.75 * P.b_mr * (P.e_mr / P.R_mr) * P.I_b;
  k_.inertia_det = P.Ixx * P.Izz - P.Ixz * P.Ixz;
  k_.stall_half_power = static_cast<int>(P.stall_sharpness) / 2;
  for (int n = 2 * k_.stall_half_power, count = 0; n >= 2 && n % 2 == 0; n /= 2) {
    ++count;
    if (n == 2) k_.stall_root_sqrts = count;
  }

  states_ = MakeStates(options_.servos);
  inputs_ = SignalLayout({{"U_rcyc", "rad", "roll cyclic (right positive)"},
                          {"U_pcyc", "rad", "pitch cyclic (aft tilt, nose up positive)"},
                          {"U_ped", "rad", "tail-rotor collective"},
                          {"U_col", "rad", "main-rotor collective"},
                          {"U_thr", "1", "throttle, 0..1"}});
  for (int i = 0; i <= kOmega; ++i) output_indices_.push_back(i);
  outputs_ = states_.Subset(output_indices_);
}

Helicopter Helicopter::FromFile(const std::filesystem::path& file,
                                const std::vector<ParameterPerturbation>& perturbations, HelicopterOptions options) {
  return FromFile(ParameterFile::Read(file), perturbations, options);
}

Helicopter Helicopter::FromFile(const ParameterFile& file, const std::vector<ParameterPerturbation>& perturbations,
                                HelicopterOptions options) {
  ParameterSource source;
  HelicopterParams params = LoadParameters(file, "helicopter", kHelicopterParameters, &source);
  ApplyPerturbations(perturbations, kHelicopterParameters, "helicopter", file.path.string(), &params, &source);
  return Helicopter(params, std::move(source), options);
}

Eigen::VectorXd Helicopter::NominalState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(num_states());
  x[kE0] = 1.0;
  x[kZ] = -20.0;
  x[kOmega] = params_.Omega_nom;
  x[kLambdaF] = 1.0;
  if (options_.servos) {
    const Eigen::VectorXd u = NominalInput();
    for (int i = 0; i < kNumInputs; ++i) x[kNumBaseStates + 2 * i] = u[i];
  }
  return x;
}

Eigen::VectorXd Helicopter::NominalInput() const {
  // Hover, out of ground effect, at Omega_nom and full fuel: invert the rotor relations of
  // Derivatives() in closed form (fuselage download from the downwash included, tail wash on
  // the fin and the rolling moment of the tail rotor ignored: this is a starting point).
  const HelicopterParams& P = params_;
  const double omega = P.Omega_nom;
  const double weight = (P.m_e + P.m_f) * P.g;
  auto hover = [&](const detail::RotorConstants& rotor, double rotor_omega, double thrust,
                   double* v_i, double* torque) {
    const double t = thrust / rotor.two_rho_area;  // v^2 (v^2 + eps^2) = t^2
    const double e2 = P.eps_inflow * P.eps_inflow;
    *v_i = std::sqrt(0.5 * (-e2 + std::sqrt(e2 * e2 + 4.0 * t * t)));
    const double k = rotor.k_per_omega * rotor_omega;
    const double w_b = thrust / k + *v_i;
    *torque = rotor.k_per_omega * (w_b - *v_i) * *v_i +
              rotor.profile_coef * rotor_omega * std::hypot(rotor_omega, P.eps_Omega);
    return 1.5 * w_b / (rotor.radius_m * rotor_omega);
  };
  double thrust = weight, v_i = 0.0, q_mr = 0.0, collective = 0.0;
  for (int iteration = 0; iteration < 20; ++iteration) {
    collective = hover(k_.main, omega, thrust, &v_i, &q_mr);
    const double download = -0.5 * P.rho * P.Z_ww_fus * v_i * std::sqrt(v_i * v_i + P.eps_speed * P.eps_speed);
    thrust = weight + download;
  }
  const double tail_thrust = std::abs(q_mr / P.x_tr);
  double v_tr = 0.0, q_tr = 0.0;
  const double pedal = hover(k_.tail, P.D_tr * omega, tail_thrust, &v_tr, &q_tr);
  const double ratio = P.D_e * omega / P.Omega_max;
  const double torque_per_throttle = P.P_bhp * P.eta * P.D_e / P.Omega_max * (1.0 + ratio - ratio * ratio);
  const double throttle = (q_mr + P.D_tr * q_tr) / torque_per_throttle;
  Eigen::VectorXd u(kNumInputs);
  u << 0.0, 0.0, pedal, collective, std::clamp(throttle, P.U_thr_min, P.U_thr_max);
  return u;
}

Helicopter::Diagnostics Helicopter::Diagnose(const double* x, const double* u) const {
  Diagnostics diagnostics;
  std::vector<double> xdot(num_states());
  Evaluate<double>(x, u, nullptr, xdot.data(), &diagnostics);
  return diagnostics;
}

Eigen::VectorXd Helicopter::InputLowerBounds() const {
  Eigen::VectorXd b(kNumInputs);
  b << params_.U_rcyc_min, params_.U_pcyc_min, params_.U_ped_min, params_.U_col_min, params_.U_thr_min;
  return b;
}

Eigen::VectorXd Helicopter::InputUpperBounds() const {
  Eigen::VectorXd b(kNumInputs);
  b << params_.U_rcyc_max, params_.U_pcyc_max, params_.U_ped_max, params_.U_col_max, params_.U_thr_max;
  return b;
}

Eigen::VectorXd Helicopter::InputRateLimits() const {
  Eigen::VectorXd limits = Eigen::VectorXd::Constant(kNumInputs, std::numeric_limits<double>::infinity());
  if (options_.servos && options_.rate_limits) {
    limits << params_.U_rcyc_rate_max, params_.U_pcyc_rate_max, params_.U_ped_rate_max, params_.U_col_rate_max,
        params_.U_thr_rate_max;
  }
  return limits;
}

void Helicopter::RateLimitedInputs(const double* x, bool* limited) const {
  const Eigen::VectorXd limits = InputRateLimits();
  for (int i = 0; i < kNumInputs; ++i) {
    // The servo rate state beyond the limit: Evaluate clamps the position rate there.
    limited[i] = options_.servos && options_.rate_limits && std::abs(x[kNumBaseStates + 2 * i + 1]) > limits[i];
  }
}

nlohmann::json Helicopter::ParametersJson() const {
  return ParametersToJson(params_, kHelicopterParameters, &source_);
}

nlohmann::json Helicopter::ProvenanceJson() const {
  nlohmann::json perturbations = nlohmann::json::array();
  for (const auto& perturbation : source_.perturbations) {
    perturbations.push_back({{"name", perturbation.name},
                             {"scale", perturbation.scale},
                             {"offset", perturbation.offset}});
  }
  return {{"file", source_.file},
          {"name", source_.name},
          {"sha256", source_.sha256},
          {"perturbations", perturbations},
          {"options",
           {{"servos", options_.servos},
            {"saturation", options_.saturation},
            {"rate_limits", options_.rate_limits}}}};
}

}  // namespace heliadapt::model
