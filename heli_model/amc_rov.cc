#include "heli_model/amc_rov.h"

#include <utility>

namespace heliadapt::model {

// Physical ranges: masses and inertias positive, added masses and damping coefficients
// non-positive (SNAME sign: they oppose the motion), offsets within a 10 m vehicle.
const ParameterSpec<AmcRovParams> kAmcRovParameters[kNumAmcRovParameters] = {
    {"m", "kg", &AmcRovParams::m, 1e-3, 1e5, "mass"},
    {"Ix", "kg m^2", &AmcRovParams::Ix, 1e-6, 1e5, "moment of inertia about x_b"},
    {"Iy", "kg m^2", &AmcRovParams::Iy, 1e-6, 1e5, "moment of inertia about y_b"},
    {"Iz", "kg m^2", &AmcRovParams::Iz, 1e-6, 1e5, "moment of inertia about z_b"},
    {"X_udot", "kg", &AmcRovParams::X_udot, -1e5, 0.0, "added mass, surge"},
    {"Y_vdot", "kg", &AmcRovParams::Y_vdot, -1e5, 0.0, "added mass, sway"},
    {"Z_wdot", "kg", &AmcRovParams::Z_wdot, -1e5, 0.0, "added mass, heave"},
    {"K_pdot", "kg m^2", &AmcRovParams::K_pdot, -1e5, 0.0, "added inertia, roll"},
    {"M_qdot", "kg m^2", &AmcRovParams::M_qdot, -1e5, 0.0, "added inertia, pitch"},
    {"N_rdot", "kg m^2", &AmcRovParams::N_rdot, -1e5, 0.0, "added inertia, yaw"},
    {"X_u", "kg/s", &AmcRovParams::X_u, -1e5, 0.0, "linear drag, surge"},
    {"Y_v", "kg/s", &AmcRovParams::Y_v, -1e5, 0.0, "linear drag, sway"},
    {"Z_w", "kg/s", &AmcRovParams::Z_w, -1e5, 0.0, "linear drag, heave"},
    {"K_p", "kg m^2/s", &AmcRovParams::K_p, -1e5, 0.0, "linear damping, roll"},
    {"M_q", "kg m^2/s", &AmcRovParams::M_q, -1e5, 0.0, "linear damping, pitch"},
    {"N_r", "kg m^2/s", &AmcRovParams::N_r, -1e5, 0.0, "linear damping, yaw"},
    {"X_uu", "kg/m", &AmcRovParams::X_uu, -1e5, 0.0, "quadratic drag, surge"},
    {"Y_vv", "kg/m", &AmcRovParams::Y_vv, -1e5, 0.0, "quadratic drag, sway"},
    {"Z_ww", "kg/m", &AmcRovParams::Z_ww, -1e5, 0.0, "quadratic drag, heave"},
    {"K_pp", "kg m^2", &AmcRovParams::K_pp, -1e5, 0.0, "quadratic damping, roll"},
    {"M_qq", "kg m^2", &AmcRovParams::M_qq, -1e5, 0.0, "quadratic damping, pitch"},
    {"N_rr", "kg m^2", &AmcRovParams::N_rr, -1e5, 0.0, "quadratic damping, yaw"},
    {"d1", "m", &AmcRovParams::d1, -10.0, 10.0, "CG to the horizontal thrusters along z_b"},
    {"d2", "m", &AmcRovParams::d2, 1e-3, 10.0, "spacing of the horizontal thrusters along y_b"},
    {"d4", "m", &AmcRovParams::d4, -10.0, 10.0, "CG to the vertical thruster along x_b"},
    {"z_b", "m", &AmcRovParams::z_b, -10.0, 10.0, "centre of buoyancy along z_b (negative: above CG)"},
    {"W_minus_FB", "N", &AmcRovParams::W_minus_FB, -1e6, 1e6, "weight minus buoyancy"},
    {"g", "m/s^2", &AmcRovParams::g, 0.1, 100.0, "gravitational acceleration"},
    {"thrust_max", "N", &AmcRovParams::thrust_max, 1e-3, 1e6, "largest thrust of one thruster"},
};

void AmcRovOptions::Validate() const {
  if (!std::isfinite(nominal_depth_m)) throw InputError("", 0, "nominal_depth_m", "must be finite, m");
}

namespace {

SignalLayout MakeStates() {
  return SignalLayout({
      {"north", "m", "north position (n-frame)"},
      {"east", "m", "east position (n-frame)"},
      {"depth", "m", "depth, down positive (n-frame d)"},
      {"phi", "rad", "roll angle"},
      {"theta", "rad", "pitch angle"},
      {"psi", "rad", "heading (yaw) angle"},
      {"u", "m/s", "surge velocity (b-frame)"},
      {"v", "m/s", "sway velocity (b-frame)"},
      {"w", "m/s", "heave velocity, down positive (b-frame)"},
      {"p", "rad/s", "roll rate"},
      {"q", "rad/s", "pitch rate"},
      {"r", "rad/s", "yaw rate"},
  });
}

SignalLayout MakeInputs() {
  return SignalLayout({
      {"tau_u", "N", "surge force T1 + T2 (seed 004 eq. 14)"},
      {"tau_w", "N", "heave force T3, down positive (seed 004 eq. 14)"},
      {"tau_r", "N m", "yaw moment (T1 - T2) d2 / 2 (seed 004 eq. 14)"},
  });
}

}  // namespace

AmcRov::AmcRov(AmcRovParams params, ParameterSource source, AmcRovOptions options)
    : params_(params), source_(std::move(source)), options_(options) {
  options_.Validate();
  const AmcRovParams& P = params_;
  mass_ << P.m - P.X_udot, P.m - P.Y_vdot, P.m - P.Z_wdot, P.Ix - P.K_pdot, P.Iy - P.M_qdot,
      P.Iz - P.N_rdot;
  // The ranges make every entry positive; this guards a perturbation that would not.
  for (int i = 0; i < 6; ++i) {
    if (!(mass_[i] > 0.0)) {
      throw InputError(source_.file, 0, "parameters", "M_RB + M_A must be positive definite");
    }
  }
  if (!(buoyancy_N() > 0.0)) {
    throw InputError(source_.file, 0, "parameters.W_minus_FB", "the buoyancy m g - (W - F_B) must be > 0");
  }
  states_ = MakeStates();
  inputs_ = MakeInputs();
  for (int i = 0; i < kNumStates; ++i) output_indices_.push_back(i);
}

AmcRov AmcRov::FromFile(const std::filesystem::path& file,
                        const std::vector<ParameterPerturbation>& perturbations, AmcRovOptions options) {
  return FromFile(ParameterFile::Read(file), perturbations, options);
}

AmcRov AmcRov::FromFile(const ParameterFile& file, const std::vector<ParameterPerturbation>& perturbations,
                        AmcRovOptions options) {
  ParameterSource source;
  AmcRovParams params = LoadParameters(file, "amc_rov", kAmcRovParameters, &source);
  ApplyPerturbations(perturbations, kAmcRovParameters, "amc_rov", file.path.string(), &params, &source);
  return AmcRov(params, std::move(source), options);
}

Eigen::VectorXd AmcRov::NominalState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumStates);
  x[kDepth] = options_.nominal_depth_m;
  return x;
}

Eigen::VectorXd AmcRov::NominalInput() const {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(kNumInputs);
  u[kTauW] = -params_.W_minus_FB;
  return u;
}

Eigen::VectorXd AmcRov::InputUpperBounds() const {
  Eigen::VectorXd u(kNumInputs);
  u[kTauU] = 2.0 * params_.thrust_max;
  u[kTauW] = params_.thrust_max;
  u[kTauR] = params_.thrust_max * params_.d2;
  return u;
}

Eigen::VectorXd AmcRov::InputLowerBounds() const { return -InputUpperBounds(); }

nlohmann::json AmcRov::ParametersJson() const {
  return ParametersToJson(params_, kAmcRovParameters, &source_);
}

nlohmann::json AmcRov::ProvenanceJson() const {
  nlohmann::json perturbations = nlohmann::json::array();
  for (const auto& perturbation : source_.perturbations) {
    perturbations.push_back(
        {{"name", perturbation.name}, {"scale", perturbation.scale}, {"offset", perturbation.offset}});
  }
  return {{"model", kind()},
          {"file", source_.file},
          {"name", source_.name},
          {"sha256", source_.sha256},
          {"perturbations", perturbations}};
}

std::string AmcRov::ParametersYaml() const {
  return ParametersToYaml(params_, kAmcRovParameters, kind(), source_.name, &source_);
}

AmcRov::ControlModel AmcRov::HeadingControlModel() const {
  const double m_r = mass_[5];  // Iz - N_rdot
  return {params_.N_r / m_r, params_.N_rr, 1.0 / m_r, 0.0};
}

AmcRov::ControlModel AmcRov::DepthControlModel() const {
  const double m_w = mass_[2];  // m - Z_wdot
  return {params_.Z_w / m_w, params_.Z_ww, 1.0 / m_w, params_.W_minus_FB};
}

}  // namespace heliadapt::model
