#include "adapt/sliding_mrac.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/report.h"
#include "design/structure.h"
#include "mfd/polynomial_matrix.h"

namespace heliadapt::adapt {

namespace {

InputError Refuse(const std::string& key, const std::string& problem) { return InputError("", 0, key, problem); }

// Highest-power-first coefficients (the configuration's) to lowest-power-first.
Eigen::VectorXd Reversed(const std::vector<double>& c) {
  Eigen::VectorXd out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out[static_cast<Eigen::Index>(i)] = c[c.size() - 1 - i];
  return out;
}

}  // namespace

std::string SlidingMracOptions::Validate() const {
  if (!(controller_period_s > 0.0) || !std::isfinite(controller_period_s)) return "controller_period_s: must be > 0";
  if (filter_order < 0) return "filter_order: must be >= 0 (0: from the design)";
  if (!(filter_pole_rad_s > 0.0)) return "filter_pole_rad_s: must be > 0";
  if (!(delta >= 0.0) || !std::isfinite(delta)) return "delta: must be finite and >= 0";
  for (double b : parameter_bounds) {
    if (!(b >= 0.0) || !std::isfinite(b)) return "parameter_bounds: must be finite and >= 0";
  }
  if (!(bound_scale >= 0.0) || !(bound_offset >= 0.0)) return "bound_scale: bound_scale and bound_offset must be >= 0";
  if (!(norm_gain >= 0.0) || !(error_gain >= 0.0)) return "norm_gain: norm_gain and error_gain must be >= 0";
  for (double a : lead_poles_rad_s) {
    if (!(a > 0.0) || !std::isfinite(a)) return "lead_poles_rad_s: every lead pole must be > 0";
  }
  if (!(averaging_time_constant_s > 0.0)) return "averaging_time_constant_s: must be > 0";
  return {};
}

SlidingMracController::SlidingMracController(const SlidingMracOptions& options, const linearize::LinearModel& design,
                                             const OutputReferenceModel& reference, const PlantInterface& plant)
    : options_(options) {
  m_ = design.num_inputs();
  const std::string law = m_ == 1 ? "vs_mrac" : "uv_mrac";
  const std::string key = law + ".design";
  const std::string invalid = options_.Validate();
  if (!invalid.empty()) throw Refuse(law + "." + invalid.substr(0, invalid.find(':')), invalid);
  const int n = design.num_states();
  if (m_ < 1 || design.num_outputs() != m_) {
    throw Refuse(key, "needs a square design (as many tracked outputs as inputs): has " +
                          std::to_string(design.num_outputs()) + " outputs, " + std::to_string(m_) + " inputs");
  }
  // Relative degree, high-frequency gain, minimum phase.
  const design::OutputStructure structure = design::AnalyseOutputs(design.A, design.B, design.C);
  if (structure.relative_degrees.size() != static_cast<std::size_t>(m_)) throw Refuse(key, "no relative degree");
  relative_degree_ = structure.relative_degrees[0];
  for (int d : structure.relative_degrees) {
    if (d != relative_degree_ || d < 1) {
      throw Refuse(key, "needs a uniform relative degree (every output the same); the rows have different ones");
    }
  }
  K_nom_ = structure.L;
  Eigen::FullPivLU<Eigen::MatrixXd> lu_K(K_nom_);
  if (!lu_K.isInvertible()) throw Refuse(key, "the high-frequency gain C A^(n*-1) B is singular");
  const Eigen::VectorXcd zeros = design::TransmissionZeros(design.A, design.B, design.C, structure);
  for (Eigen::Index i = 0; i < zeros.size(); ++i) {
    if (!(zeros[i].real() < 0.0)) {
      throw Refuse(key, "the design is not minimum phase (transmission zero " + std::to_string(zeros[i].real()) + " + " +
                            std::to_string(zeros[i].imag()) + "i): model following needs stable zeros");
    }
  }
  const std::string ref_problem = reference.Validate(m_, relative_degree_);
  if (!ref_problem.empty()) throw Refuse(law + ".reference_model", ref_problem);

  // Lead filter L(s) and the SPR condition on W_M L.
  N_ = relative_degree_ - 1;
  if (static_cast<int>(options_.lead_poles_rad_s.size()) != N_) {
    throw Refuse(law + ".lead_poles_rad_s", "relative degree " + std::to_string(relative_degree_) + " needs " +
                                               std::to_string(N_) + " lead poles (n* - 1), got " +
                                               std::to_string(options_.lead_poles_rad_s.size()));
  }
  mfd::Polynomial L = mfd::Polynomial::Constant(1.0);
  lead_ = Eigen::VectorXd(N_);
  for (int i = 0; i < N_; ++i) {
    lead_[i] = options_.lead_poles_rad_s[i];
    L = L * mfd::Polynomial(Eigen::Vector2d(lead_[i], 1.0));
  }
  const std::vector<TransferFunction> loop = MultiplyChannels(reference.channels, L.coefficients());
  for (int i = 0; i < m_; ++i) {
    if (!(SprMargin(loop[i]) > 0.0)) {
      throw Refuse(law + ".reference_model", "W_M L of channel " + std::to_string(i) +
                                                 " is not strictly positive real (the ideal sliding loop needs it)");
    }
  }

  // S_p and the sign condition: -K_nom S_p Hurwitz.
  S_p_ = options_.S_p.size() ? options_.S_p : Eigen::MatrixXd(lu_K.inverse());
  if (S_p_.rows() != m_ || S_p_.cols() != m_) throw Refuse(law + ".S_p", "must be m x m");
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(-K_nom_ * S_p_).eigenvalues();
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    if (!(eig[i].real() < 0.0)) {
      throw Refuse(law + ".S_p", "-K_p S_p must be Hurwitz (the high-frequency gain's sign must be known)");
    }
  }
  s_inv_norm_ = Eigen::JacobiSVD<Eigen::MatrixXd>(S_p_).singularValues().minCoeff();
  s_inv_norm_ = s_inv_norm_ > 0.0 ? 1.0 / s_inv_norm_ : 0.0;
  plumbing_ = DesignPlumbing(design, plant, /*need_states=*/false, /*trim_input=*/true, law);

  // Regressor and ideal parameters.
  nu_ = options_.filter_order > 0 ? options_.filter_order : (m_ == 1 ? n : (n == m_ ? 1 : (n + m_ - 1) / m_));
  const Eigen::VectorXd zeros_M =
      m_ == 1 ? Eigen::VectorXd(reference.channels[0].Normalized().num) : Eigen::VectorXd::Ones(1);
  const Eigen::VectorXd r_q = FilterPolynomial(nu_, options_.filter_pole_rad_s, zeros_M);
  bank_ = RegressorFilterBank(m_, r_q);
  q_ = bank_.num_outputs() + m_;
  bool have_ideal = false;
  if (m_ == 1) {
    theta_star_ = SisoIdealParameters(SisoPlantFromDesign(design, law), reference.channels[0], r_q);
    have_ideal = true;
  } else if (nu_ == 1) {
    have_ideal = StaticIdealParameters(design, reference, &theta_star_);
  }
  if (!have_ideal) theta_star_ = Eigen::MatrixXd::Zero(q_, m_);
  if (options_.nominal == NominalControl::kDesign && !have_ideal) {
    throw Refuse(law + ".nominal", "no ideal parameters for this design (MIMO with filters): use nominal: zero");
  }
  theta_nom_ = options_.nominal == NominalControl::kDesign ? theta_star_ : Eigen::MatrixXd::Zero(q_, m_);
  if (!options_.parameter_bounds.empty()) {
    if (static_cast<int>(options_.parameter_bounds.size()) != q_) {
      throw Refuse(law + ".parameter_bounds", "needs " + std::to_string(q_) + " entries (one per regressor entry)");
    }
    bounds_ = Eigen::Map<const Eigen::VectorXd>(options_.parameter_bounds.data(), q_);
  } else {
    bounds_ = options_.bound_scale * theta_star_.rowwise().norm() + Eigen::VectorXd::Constant(q_, options_.bound_offset);
  }

  reference_ = DiagonalTransferFilter(reference.channels);
  predict_v_ = DiagonalTransferFilter(reference.channels);
  predict_u0_ = DiagonalTransferFilter(loop);
  avg_.assign(N_ + 1, Eigen::VectorXd::Zero(m_));
  lead_state_.assign(N_ + 1, Eigen::VectorXd::Zero(m_));
  eps_.assign(N_ + 1, Eigen::VectorXd::Zero(m_));
  U_.assign(N_ + 1, Eigen::VectorXd::Zero(m_));
  phi_.assign(N_ + 1, Eigen::VectorXd::Zero(q_));
  smooth_state_ = Eigen::VectorXd::Zero(m_);
  rho_ = Eigen::VectorXd::Zero(N_ + 1);
  lead_a_ = lead_b_ = Eigen::VectorXd::Zero(N_ + 1);
  y_p_ = r_ = y_m_ = e_ = e_hat_ = v_ = u_p_ = unit_ = kv_ = ku_ = scratch_m_ = Eigen::VectorXd::Zero(m_);
  omega_ = scratch_q_ = Eigen::VectorXd::Zero(q_);
  Discretize(options_.controller_period_s);
  Reset();
}

std::string SlidingMracController::name() const {
  if (options_.smooth) return "smooth_sliding";
  return m_ == 1 ? "vs_mrac" : "uv_mrac";
}

int SlidingMracController::num_parameters() const { return q_ * m_ + q_ + 3; }

int SlidingMracController::num_filter_states() const {
  return bank_.num_states() + reference_.num_states() + predict_v_.num_states() + predict_u0_.num_states() +
         N_ * (2 * m_ + q_) + (options_.smooth ? m_ : 0);
}

void SlidingMracController::Discretize(double dt_s) {
  bank_.Discretize(dt_s);
  reference_.Discretize(dt_s);
  predict_v_.Discretize(dt_s);
  predict_u0_.Discretize(dt_s);
  avg_a_ = std::exp(-dt_s / options_.averaging_time_constant_s);
  avg_b_ = 1.0 - avg_a_;
  for (int i = 0; i < N_; ++i) {
    // ZOH of 1 / (s + alpha).
    lead_a_[i] = std::exp(-lead_[i] * dt_s);
    lead_b_[i] = (1.0 - lead_a_[i]) / lead_[i];
  }
  period_s_ = dt_s;
}

void SlidingMracController::Reset() {
  bank_.Reset();
  reference_.Reset();
  predict_v_.Reset();
  predict_u0_.Reset();
  for (auto* group : {&avg_, &lead_state_, &phi_, &eps_, &U_}) {
    for (auto& vector : *group) vector.setZero();
  }
  smooth_state_.setZero();
  rho_.setZero();
  v_.setZero();
  y_p_.setZero();
  y_m_.setZero();
}

double SlidingMracController::Modulation(const Eigen::VectorXd& phi, const Eigen::VectorXd& e) const {
  double bound = options_.norm_gain * phi.norm();
  for (int j = 0; j < q_; ++j) bound += bounds_[j] * std::abs(phi[j]);
  return options_.delta + s_inv_norm_ * bound + options_.error_gain * e.norm();
}

void SlidingMracController::Update(double /*t_s*/, double dt_s, const Eigen::VectorXd& y,
                                   const Eigen::VectorXd& command, Eigen::VectorXd* u) {
  HELIADAPT_CHECK(y.size() == plumbing_.num_plant_outputs() && command.size() == m_,
                  "SlidingMracController::Update: sizes");
  if (std::abs(dt_s - period_s_) > 1e-12 * period_s_) Discretize(dt_s);
  plumbing_.Outputs(y, &y_p_);
  r_ = command - plumbing_.y0();
  bank_.Output(y_p_, omega_.head(bank_.num_outputs()));
  omega_.tail(m_) = r_;
  reference_.Output(r_, &y_m_);
  e_ = y_p_ - y_m_;
  // e_hat = W_M K_nom v - W_M L K_nom U_0 from the filter states (both strictly proper).
  predict_v_.Output(kv_, &e_hat_);
  predict_u0_.Output(ku_, &scratch_m_);
  e_hat_ -= scratch_m_;
  eps_[0] = e_ - e_hat_;

  phi_[N_] = omega_;
  rho_[0] = Modulation(phi_[0], e_);
  UnitVector(eps_[0], &unit_);
  U_[0] = -rho_[0] * unit_;
  for (int i = 1; i <= N_; ++i) {
    eps_[i] = avg_[i] - lead_state_[i];
    rho_[i] = Modulation(phi_[i], e_);
    UnitVector(eps_[i], &unit_);
    U_[i] = rho_[i] * unit_;
  }
  v_ = options_.smooth ? smooth_state_ : U_[N_];

  u_p_.noalias() = theta_nom_.transpose() * omega_;
  u_p_.noalias() += S_p_ * v_;
  plumbing_.Write(u_p_, u);

  // Advance every filter over the period with this sample's inputs.
  bank_.Advance(u_p_, y_p_);
  reference_.Advance(r_);
  kv_.noalias() = K_nom_ * v_;
  ku_.noalias() = K_nom_ * U_[0];
  predict_v_.Advance(kv_);
  predict_u0_.Advance(ku_);
  for (int i = 1; i <= N_; ++i) {
    avg_[i] = avg_a_ * avg_[i] + avg_b_ * U_[i - 1];
    lead_state_[i] = lead_a_[i - 1] * lead_state_[i] + lead_b_[i - 1] * U_[i];
  }
  // phi_i = phi_(i+1) / (s + alpha_(i+1)).
  for (int i = 0; i < N_; ++i) phi_[i] = lead_a_[i] * phi_[i] + lead_b_[i] * phi_[i + 1];
  if (options_.smooth) smooth_state_ = avg_a_ * smooth_state_ + avg_b_ * U_[N_];
}

nlohmann::json SlidingMracController::ParametersJson() const {
  return {{"kind", name()},
          {"relative_degree", relative_degree_},
          {"filter_order", nu_},
          {"theta_design", MatrixToJson(theta_star_)},
          {"theta_nominal", MatrixToJson(theta_nom_)},
          {"bounds", VectorToJson(bounds_)},
          {"K_nom", MatrixToJson(K_nom_)},
          {"S_p", MatrixToJson(S_p_)},
          {"rho", VectorToJson(rho_)},
          {"delta", options_.delta},
          {"smooth", options_.smooth}};
}

SlidingMracOptions ReadSlidingMracOptions(const ConfigNode& node, double controller_rate_hz) {
  SlidingMracOptions o;
  o.controller_period_s = 1.0 / controller_rate_hz;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  o.filter_order = node.Get<int>("filter_order", o.filter_order);
  o.filter_pole_rad_s = node.GetInRange("filter_pole", o.filter_pole_rad_s, 1e-9, kInf, "a of (s + a), rad/s");
  o.nominal = node.GetEnum<NominalControl>("nominal", {{"design", NominalControl::kDesign}, {"zero", NominalControl::kZero}},
                                           o.nominal);
  o.delta = node.GetInRange("delta", o.delta, 0.0, kInf, "modulation offset, >= 0");
  if (node.Has("parameter_bounds")) o.parameter_bounds = node.Get<std::vector<double>>("parameter_bounds");
  o.bound_scale = node.GetInRange("bound_scale", o.bound_scale, 0.0, kInf, "relative uncertainty of Theta*, >= 0");
  o.bound_offset = node.GetInRange("bound_offset", o.bound_offset, 0.0, kInf, ">= 0");
  o.norm_gain = node.GetInRange("norm_gain", o.norm_gain, 0.0, kInf, "c_omega, >= 0");
  o.error_gain = node.GetInRange("error_gain", o.error_gain, 0.0, kInf, "c_e, >= 0");
  if (node.Has("lead_poles")) o.lead_poles_rad_s = node.Get<std::vector<double>>("lead_poles");
  o.averaging_time_constant_s =
      node.GetInRange("averaging_time_constant", o.averaging_time_constant_s, 1e-9, kInf, "tau of 1/(tau s + 1), s");
  o.smooth = node.Get<bool>("smooth", o.smooth);
  const std::string invalid = o.Validate();
  if (!invalid.empty()) throw node.Error(invalid.substr(0, invalid.find(':')), invalid);
  return o;
}

OutputReferenceModel ReadOutputReferenceModel(const ConfigNode& node, int num_outputs) {
  OutputReferenceModel model;
  for (const ConfigNode& channel : node.Elements()) {
    TransferFunction tf;
    if (channel.Has("first_order")) {
      const double a = channel.GetInRange("first_order", 1e-9, 1e9, "a of a / (s + a), rad/s");
      tf = {Eigen::VectorXd::Constant(1, a), Eigen::Vector2d(a, 1.0)};
    } else {
      tf = {Reversed(channel.Get<std::vector<double>>("num")), Reversed(channel.Get<std::vector<double>>("den"))};
    }
    const std::string problem = tf.Validate();
    if (!problem.empty()) throw channel.Error("", problem);
    model.channels.push_back(tf);
  }
  if (static_cast<int>(model.channels.size()) != num_outputs) {
    throw node.Error("", "needs one channel per tracked output (" + std::to_string(num_outputs) + ")");
  }
  return model;
}

}  // namespace heliadapt::adapt
