#include "adapt/options_config.h"

#include <limits>

namespace heliadapt::adapt {

PolePlacementOptions ReadPolePlacementOptions(const ConfigNode* node, bool adaptive, double rate_hz) {
  PolePlacementOptions o;
  o.adaptive = adaptive;
  o.controller_period_s = 1.0 / rate_hz;
  if (node == nullptr) return o;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  o.relative_degree = node->Get<int>("relative_degree", o.relative_degree);
  if (o.relative_degree != 1 && o.relative_degree != 2) throw node->Error("relative_degree", "1 or 2");
  o.w_a_pole_rad_s = node->GetInRange("w_a_pole", o.w_a_pole_rad_s, 1e-6, 1e4, "a of W_a = 1/(s + a), rad/s");
  o.adaptation_gain = node->GetInRange("gain", o.adaptation_gain, 0.0, 1e9, "gamma >= 0");
  o.trim_estimate_gain =
      node->GetInRange("trim_estimate_gain", o.trim_estimate_gain, 0.0, 1e9, "scale of the d_hat column, >= 0");
  o.normalization = node->GetInRange("normalization", o.normalization, 0.0, 1e9, "mu >= 0");
  o.sigma = node->GetInRange("sigma", o.sigma, 0.0, 1e6, "sigma-modification, 1/s, >= 0");
  o.sigma_toward = node->GetEnum<SigmaToward>(
      "sigma_toward", {{"initial", SigmaToward::kInitial}, {"zero", SigmaToward::kZero}}, o.sigma_toward);
  o.projection_bound = node->GetInRange("projection_bound", o.projection_bound, 0.0, kInfinity, "a norm bound >= 0");
  o.projection = node->GetEnum<ProjectionKind>(
      "projection", {{"clamp", ProjectionKind::kClamp}, {"lavretsky_gibson", ProjectionKind::kLavretskyGibson}},
      o.projection);
  o.projection_tolerance =
      node->GetInRange("projection_tolerance", o.projection_tolerance, 1e-9, 1e9, "eps of the projection's f, > 0");
  o.e_modification = node->GetInRange("e_modification", o.e_modification, 0.0, 1e6, "sigma_e >= 0, 1/(s unit of e)");
  o.dead_zone = node->GetInRange("dead_zone", o.dead_zone, 0.0, 1e9, "e_0 >= 0 on |e|, units of z");
  o.saturation_aware_error = node->Get<bool>("saturation_aware_error", o.saturation_aware_error);
  o.deficit_gain_rate = node->GetInRange("deficit_gain_rate", o.deficit_gain_rate, 0.0, 1e9, "gamma_D >= 0");
  o.deficit_gain_initial = node->GetEnum<DeficitGainInitial>(
      "deficit_gain_initial", {{"design", DeficitGainInitial::kDesign}, {"zero", DeficitGainInitial::kZero}},
      o.deficit_gain_initial);
  o.adapt_trim_estimate = node->Get<bool>("adapt_trim_estimate", o.adapt_trim_estimate);
  o.stop_time_s = node->GetInRange("stop_time", o.stop_time_s, 0.0, kInfinity, "s");
  o.stop_error_threshold = node->GetInRange("stop_error_threshold", o.stop_error_threshold, 0.0, 1e9, ">= 0");
  o.stop_error_hold_s = node->GetInRange("stop_error_hold", o.stop_error_hold_s, 0.0, 1e9, "s");
  if (node->Has("reference_initial")) {
    const std::vector<double> values = node->Get<std::vector<double>>("reference_initial");
    o.reference_initial = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  }
  o.lyapunov_q0 = node->GetEnum<LyapunovQ0>(
      "lyapunov_q0", {{"identity", LyapunovQ0::kIdentity}, {"balanced", LyapunovQ0::kBalanced}}, o.lyapunov_q0);
  o.high_frequency_gain_signs = node->GetEnum<HighFrequencyGainSigns>(
      "high_frequency_gain_signs",
      {{"diagonal", HighFrequencyGainSigns::kDiagonal}, {"none", HighFrequencyGainSigns::kNone}},
      o.high_frequency_gain_signs);
  return o;
}

FullStateOptions ReadFullStateOptions(const ConfigNode* node, bool adaptive, double rate_hz) {
  FullStateOptions o;
  o.adaptive = adaptive;
  o.controller_period_s = 1.0 / rate_hz;
  if (node == nullptr) return o;
  o.gamma_K = node->GetInRange("gamma_K", o.gamma_K, 0.0, 1e9, "gamma_1 of eq. 45, >= 0");
  o.gamma_Q = node->GetInRange("gamma_Q", o.gamma_Q, 0.0, 1e9, "gamma_2 of eq. 46, >= 0");
  o.gamma_d = node->GetInRange("gamma_d", o.gamma_d, 0.0, 1e9, "gamma_3 of eq. 47, >= 0");
  o.sigma_K = node->GetInRange("sigma_K", o.sigma_K, 0.0, 1e6, "leakage, 1/s");
  o.sigma_Q = node->GetInRange("sigma_Q", o.sigma_Q, 0.0, 1e6, "leakage, 1/s");
  o.sigma_d = node->GetInRange("sigma_d", o.sigma_d, 0.0, 1e6, "leakage, 1/s");
  o.adapt_trim_estimate = node->Get<bool>("adapt_trim_estimate", o.adapt_trim_estimate);
  o.stop_time_s =
      node->GetInRange("stop_time", o.stop_time_s, 0.0, std::numeric_limits<double>::infinity(), "s");
  o.lyapunov_weight = node->GetInRange("lyapunov_weight", o.lyapunov_weight, 1e-12, 1e12, "Q_e = weight * I, > 0");
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  o.e_modification = node->GetInRange("e_modification", o.e_modification, 0.0, 1e6, "sigma_e >= 0");
  o.dead_zone = node->GetInRange("dead_zone", o.dead_zone, 0.0, 1e9, "e_0 >= 0 on |e|");
  o.projection_bound_K = node->GetInRange("projection_bound_K", o.projection_bound_K, 1e-12, kInfinity, "a radius > 0");
  o.projection_bound_Q = node->GetInRange("projection_bound_Q", o.projection_bound_Q, 1e-12, kInfinity, "a radius > 0");
  o.projection_bound_d = node->GetInRange("projection_bound_d", o.projection_bound_d, 1e-12, kInfinity, "a radius > 0");
  o.projection_tolerance =
      node->GetInRange("projection_tolerance", o.projection_tolerance, 1e-9, 1e9, "eps of the projection's f, > 0");
  o.saturation_aware_error = node->Get<bool>("saturation_aware_error", o.saturation_aware_error);
  o.deficit_gain_rate = node->GetInRange("deficit_gain_rate", o.deficit_gain_rate, 0.0, 1e9, "gamma_D >= 0");
  o.deficit_gain_from_design =
      node->GetEnum<bool>("deficit_gain_initial", {{"design", true}, {"zero", false}}, o.deficit_gain_from_design);
  if (adaptive) ReadFullStateCompositeOptions(*node, &o);
  return o;
}

}  // namespace heliadapt::adapt
