#include "adapt/full_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/report.h"

namespace heliadapt::adapt {

namespace {

std::vector<int> DrivenInputs(const std::vector<int>& given, int m, int num_plant_inputs) {
  std::vector<int> indices = given;
  if (indices.empty()) {
    if (num_plant_inputs != m) throw InputError("", 0, "gains.input_indices", "needed when the plant has more inputs");
    for (int i = 0; i < m; ++i) indices.push_back(i);
  }
  for (int i : indices) {
    if (i >= num_plant_inputs) throw InputError("", 0, "gains.input_indices", "index beyond the plant inputs");
  }
  return indices;
}

void ThrowIf(const std::string& problem, const std::string& prefix) {
  if (!problem.empty()) throw InputError("", 0, prefix + problem.substr(0, problem.find(':')), problem);
}

}  // namespace

std::string FullStateOptions::Validate(int n, int /*m*/) const {
  if (!(controller_period_s > 0.0)) return "controller_period_s: must be > 0";
  if (!(lyapunov_weight > 0.0)) return "lyapunov_weight: must be > 0";
  if (Q_e.size() != 0) {
    if (Q_e.rows() != n || Q_e.cols() != n) return "Q_e: must be n x n";
    if ((Q_e - Q_e.transpose()).norm() > 1e-12 * (1.0 + Q_e.norm())) return "Q_e: must be symmetric";
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Q_e);
    if (!(eig.eigenvalues().minCoeff() > 0.0)) return "Q_e: must be positive definite";
  }
  const std::pair<const char*, double> gains[] = {{"gamma_K", gamma_K}, {"gamma_Q", gamma_Q}, {"gamma_d", gamma_d},
                                                   {"sigma_K", sigma_K}, {"sigma_Q", sigma_Q}, {"sigma_d", sigma_d}};
  for (const auto& [field, g] : gains) {
    if (!(g >= 0.0) || !std::isfinite(g)) return std::string(field) + ": must be finite and >= 0";
  }
  const std::pair<const char*, double> more[] = {
      {"e_modification", e_modification}, {"dead_zone", dead_zone}, {"deficit_gain_rate", deficit_gain_rate}};
  for (const auto& [field, g] : more) {
    if (!(g >= 0.0) || !std::isfinite(g)) return std::string(field) + ": must be finite and >= 0";
  }
  if (!(projection_bound_K > 0.0) || !(projection_bound_Q > 0.0) || !(projection_bound_d > 0.0)) {
    return "projection_bound: must be > 0";
  }
  if (!(projection_tolerance > 0.0) || !std::isfinite(projection_tolerance)) return "projection_tolerance: must be > 0";
  if (composite) {
    if (!(gamma_c >= 0.0) || !std::isfinite(gamma_c)) return "gamma_c: must be finite and >= 0";
    if (!(lambda_f > 0.0) || !std::isfinite(lambda_f)) return "lambda_f: must be finite and > 0";
    if (dead_zone > 0.0 || e_modification > 0.0 || std::isfinite(projection_bound_K) ||
        std::isfinite(projection_bound_Q) || std::isfinite(projection_bound_d) || saturation_aware_error) {
      return "composite: the CMRAC terms are not combined with the robust modifications";
    }
  }
  return {};
}

namespace {

// Lavretsky-Gibson projection of `rate` for the parameter offset `tilde` in the ball of radius
// `bound` (scalar Gamma; the header's formula). No allocation.
template <typename Rate, typename Tilde>
void ProjectInBall(const Tilde& tilde, double bound, double eps, Rate& rate) {
  if (!std::isfinite(bound)) return;
  const double norm2 = tilde.squaredNorm();
  const double f = ((1.0 + eps) * norm2 - bound * bound) / (eps * bound * bound);
  if (!(f > 0.0) || !(norm2 > 0.0)) return;
  const double outward = tilde.cwiseProduct(rate).sum();
  if (!(outward > 0.0)) return;
  rate -= (f * outward / norm2) * tilde;
}

}  // namespace

FullStateController::FullStateController(FullStateGains gains, FullStateOptions options, SignalLayout tracked,
                                         int num_plant_outputs, int num_plant_inputs)
    : gains_(std::move(gains)), options_(std::move(options)), tracked_(std::move(tracked)) {
  ThrowIf(gains_.Validate(), "gains.");
  n_ = gains_.num_states();
  m_ = gains_.num_channels();
  p_ = num_plant_outputs;
  num_plant_inputs_ = num_plant_inputs;
  ThrowIf(options_.Validate(n_, m_), "full_state.");
  if (static_cast<int>(tracked_.size()) != m_) throw InputError("", 0, "tracked", "needs one name per tracked output");
  for (int i : gains_.state_output_indices) {
    if (i >= p_) throw InputError("", 0, "gains.state_output_indices", "index beyond the plant outputs");
  }
  input_indices_ = DrivenInputs(gains_.input_indices, m_, num_plant_inputs_);
  x0_ = gains_.x0.size() ? gains_.x0 : Eigen::VectorXd::Zero(n_);
  u0_ = gains_.u0.size() ? gains_.u0 : Eigen::VectorXd::Zero(num_plant_inputs_);
  if (u0_.size() != num_plant_inputs_) throw InputError("", 0, "gains.u0", "needs one entry per plant input");
  yt0_ = gains_.C_t * x0_;
  const Eigen::MatrixXd Q_e =
      options_.Q_e.size() ? options_.Q_e : Eigen::MatrixXd(options_.lyapunov_weight * Eigen::MatrixXd::Identity(n_, n_));
  lyapunov_ = SolveLyapunov(gains_.A_m, -Q_e);
  if (options_.adaptive && !lyapunov_.ok) {
    throw InputError("", 0, "gains.A_m",
                     "A_m^T P + P A_m = -Q_e has no positive definite solution (" + lyapunov_.message +
                         "): the reference model must be stable");
  }
  PB_ = lyapunov_.ok ? Eigen::MatrixXd(lyapunov_.X * gains_.B_m) : Eigen::MatrixXd::Zero(n_, m_);
  x_p_ = x_m_ = e_ = scratch_n_ = Eigen::VectorXd::Zero(n_);
  r_m_ = u_n_ = u_p_ = s_ = qs_ = scratch_m_ = d_hat_ = Eigen::VectorXd::Zero(m_);
  dK_ = Eigen::MatrixXd::Zero(m_, n_);
  dQ_ = Eigen::MatrixXd::Zero(m_, m_);
  dd_ = e_D_ = Eigen::VectorXd::Zero(m_);
  e_D_ = Eigen::VectorXd::Zero(n_);
  deficit_ = Eigen::VectorXd::Zero(m_);
  lower_ = Eigen::VectorXd::Constant(num_plant_inputs_, -std::numeric_limits<double>::infinity());
  upper_ = Eigen::VectorXd::Constant(num_plant_inputs_, std::numeric_limits<double>::infinity());
  Lambda_0_ = options_.deficit_gain_from_design ? Eigen::MatrixXd(gains_.Q.inverse()) : Eigen::MatrixXd::Zero(m_, m_);
  Lambda_ = Lambda_0_;
  x_f_ = Eigen::VectorXd::Zero(n_);
  u_f_ = e_Y_ = psi_u_ = Eigen::VectorXd::Zero(m_);
  if (options_.composite) {
    const Eigen::MatrixXd BtB = gains_.B_m.transpose() * gains_.B_m;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(BtB);
    if (!lu.isInvertible()) throw InputError("", 0, "full_state.composite", "needs B_m of full column rank");
    B_m_pinv_ = lu.solve(gains_.B_m.transpose());
    Q_lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(m_);
  }
  Discretize(options_.controller_period_s);
  Reset();
}

void FullStateController::Discretize(double dt_s) {
  ZohDiscretize(gains_.A_m, gains_.B_m, dt_s, &Phi_m_, &Gamma_m_);
  filter_a_ = std::exp(-options_.lambda_f * dt_s);
  period_s_ = dt_s;
}

int FullStateController::num_parameters() const {
  return m_ * n_ + m_ * m_ + (options_.adaptive && options_.adapt_trim_estimate ? m_ : 0);
}

void FullStateController::Reset() {
  K_ = gains_.K;
  Q_ = gains_.Q;
  d_hat_.setZero();
  x_m_.setZero();
  adaptation_enabled_ = true;
  auto_stopped_ = false;
  e_D_.setZero();
  deficit_.setZero();
  Lambda_ = Lambda_0_;
  deficit_pending_ = deficit_adapt_ = false;
  filters_started_ = false;
  e_Y_.setZero();
  if (options_.composite && options_.gamma_Q == 0.0) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(Q_);
    if (!lu.isInvertible()) throw InputError("", 0, "gains.Q", "Q must be invertible for the composite terms");
    Q_inverse_ = lu.inverse();
  }
}

void FullStateController::PredictionError() {
  if (!filters_started_) {
    x_f_ = x_p_;
    u_f_ = u_p_;
    filters_started_ = true;
  }
  // e_Y = Q^-1 u_f - K x_f - d_hat - B_m^+ (lambda_f (x_p - x_f) - A_m x_f) (header).
  if (options_.gamma_Q > 0.0) {
    Q_lu_.compute(Q_);
    psi_u_ = Q_lu_.solve(u_f_);
  } else {
    psi_u_.noalias() = Q_inverse_ * u_f_;
  }
  e_Y_ = psi_u_ - d_hat_;
  e_Y_.noalias() -= K_ * x_f_;
  scratch_n_ = options_.lambda_f * (x_p_ - x_f_);
  scratch_n_.noalias() -= gains_.A_m * x_f_;
  e_Y_.noalias() -= B_m_pinv_ * scratch_n_;
}

void FullStateController::CompositeSteps(double g) {
  // The composite terms (header), after the tracking terms, in substeps of their own rate
  // gamma_c (gamma_1 |x_f|^2 + gamma_3 + gamma_2 |Q|^2 |u_f|^2) so that the sampled gradient
  // flow on |e_Y|^2 stays stable (as adapt/cmrac.h); e_Y is recomputed each substep.
  const double q2 = options_.gamma_Q > 0.0 ? Q_.squaredNorm() : 0.0;
  const double rate = options_.gamma_c * (options_.gamma_K * x_f_.squaredNorm() + options_.gamma_d +
                                          options_.gamma_Q * q2 * u_f_.squaredNorm());
  const int substeps = static_cast<int>(std::clamp(std::ceil(rate * g / 0.5), 1.0, 1000.0));
  const double h = g / substeps;
  for (int k = 0; k < substeps; ++k) {
    if (k > 0) PredictionError();
    K_.noalias() += (h * options_.gamma_K * options_.gamma_c) * e_Y_ * x_f_.transpose();
    if (options_.adapt_trim_estimate) d_hat_ += (h * options_.gamma_d * options_.gamma_c) * e_Y_;
    if (options_.gamma_Q > 0.0) {
      // Q_dot += gamma_2 gamma_c Q e_Y u_f^T Q.
      qs_.noalias() = Q_ * e_Y_;
      scratch_m_.noalias() = Q_.transpose() * u_f_;
      dQ_.noalias() = qs_ * scratch_m_.transpose();
      Q_ += (h * options_.gamma_Q * options_.gamma_c) * dQ_;
    }
  }
}

void FullStateController::AdvanceFilters() {
  x_f_ = filter_a_ * x_f_ + (1.0 - filter_a_) * x_p_;
  u_f_ = filter_a_ * u_f_ + (1.0 - filter_a_) * u_p_;
}

void FullStateController::SetInputLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  HELIADAPT_CHECK(lower.size() == num_plant_inputs_ && upper.size() == num_plant_inputs_,
                  "FullStateController::SetInputLimits: one limit per plant input");
  lower_ = lower;
  upper_ = upper;
}

void FullStateController::ObserveAppliedInput(const Eigen::VectorXd& commanded, const Eigen::VectorXd& applied) {
  if (!options_.saturation_aware_error || !deficit_pending_) return;
  HELIADAPT_CHECK(commanded.size() == num_plant_inputs_ && applied.size() == num_plant_inputs_,
                  "FullStateController::ObserveAppliedInput: sizes");
  for (int i = 0; i < m_; ++i) deficit_[i] = applied[input_indices_[i]] - commanded[input_indices_[i]];
}

void FullStateController::ApplyDeficit(double dt_s) {
  if (!deficit_pending_) return;
  deficit_pending_ = false;
  // e_D over the last period (ZOH of (A_m, B_m) on Lambda Delta), then Lambda's Euler step with
  // that sample's s = B_m^T P e_u (still in s_).
  scratch_m_.noalias() = Lambda_ * deficit_;
  scratch_n_.noalias() = Phi_m_ * e_D_;
  scratch_n_.noalias() += Gamma_m_ * scratch_m_;
  e_D_.swap(scratch_n_);
  if (deficit_adapt_ && options_.deficit_gain_rate > 0.0) {
    Lambda_.noalias() += (dt_s * options_.deficit_gain_rate * adaptation_weight_) * s_ * deficit_.transpose();
  }
}

void FullStateController::Update(double t_s, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
                                 Eigen::VectorXd* u) {
  HELIADAPT_CHECK(y.size() == p_ && command.size() == m_, "FullStateController::Update: sizes");
  if (std::abs(dt_s - period_s_) > 1e-12 * period_s_) Discretize(dt_s);
  if (u->size() != num_plant_inputs_) u->resize(num_plant_inputs_);
  if (options_.saturation_aware_error) ApplyDeficit(dt_s);
  for (int i = 0; i < n_; ++i) x_p_[i] = y[gains_.state_output_indices[i]] - x0_[i];
  scratch_m_ = command - yt0_;
  r_m_.noalias() = gains_.N_r * scratch_m_;
  e_ = x_p_ - x_m_;
  if (options_.saturation_aware_error) e_ -= e_D_;  // e_u

  u_n_ = r_m_ + d_hat_;
  u_n_.noalias() += K_ * x_p_;
  u_p_.noalias() = Q_ * u_n_;
  *u = u0_;
  for (int i = 0; i < m_; ++i) (*u)[input_indices_[i]] += u_p_[i];
  const bool composite = options_.adaptive && options_.composite;
  if (composite) PredictionError();

  if (options_.adaptive && t_s >= options_.stop_time_s) auto_stopped_ = true;
  const bool adapt_now = adapting();
  if (adapt_now) {
    s_.noalias() = PB_.transpose() * e_;  // B_m^T P e
    const bool robust = options_.dead_zone > 0.0 || options_.e_modification > 0.0 ||
                        std::isfinite(options_.projection_bound_K) || std::isfinite(options_.projection_bound_Q) ||
                        std::isfinite(options_.projection_bound_d);
    if (!robust) {
      // Eq. 45.
      dK_.noalias() = s_ * x_p_.transpose();
      if (options_.sigma_K > 0.0) dK_ += options_.sigma_K * (K_ - gains_.K);
      // Eq. 46 with u_p (see the header).
      if (options_.gamma_Q > 0.0) {
        qs_.noalias() = Q_ * s_;
        scratch_m_.noalias() = Q_.transpose() * u_p_;
        dQ_.noalias() = qs_ * scratch_m_.transpose();
        if (options_.sigma_Q > 0.0) dQ_ += options_.sigma_Q * (Q_ - gains_.Q);
        Q_ -= (dt_s * options_.gamma_Q * adaptation_weight_) * dQ_;
      }
      K_ -= (dt_s * options_.gamma_K * adaptation_weight_) * dK_;
      // Eq. 47.
      if (options_.adapt_trim_estimate) {
        d_hat_ -= (dt_s * options_.gamma_d * adaptation_weight_) * (s_ + options_.sigma_d * d_hat_);
      }
    } else {
      // The same laws written as rates (X_dot = -gamma [...]) so that the projection can act on them.
      const double gradient = options_.dead_zone > 0.0 && e_.norm() <= options_.dead_zone ? 0.0 : 1.0;
      const double e_mod = options_.e_modification * s_.norm();
      const double eps = options_.projection_tolerance;
      dK_.noalias() = (-options_.gamma_K * gradient) * s_ * x_p_.transpose();
      dK_ -= (options_.gamma_K * (options_.sigma_K + e_mod)) * (K_ - gains_.K);
      ProjectInBall(K_ - gains_.K, options_.projection_bound_K, eps, dK_);
      if (options_.gamma_Q > 0.0) {
        qs_.noalias() = Q_ * s_;
        scratch_m_.noalias() = Q_.transpose() * u_p_;
        dQ_.noalias() = (-options_.gamma_Q * gradient) * qs_ * scratch_m_.transpose();
        dQ_ -= (options_.gamma_Q * (options_.sigma_Q + e_mod)) * (Q_ - gains_.Q);
        ProjectInBall(Q_ - gains_.Q, options_.projection_bound_Q, eps, dQ_);
        Q_ += (dt_s * adaptation_weight_) * dQ_;
      }
      K_ += (dt_s * adaptation_weight_) * dK_;
      if (options_.adapt_trim_estimate) {
        dd_ = (-options_.gamma_d * gradient) * s_;
        dd_ -= (options_.gamma_d * (options_.sigma_d + e_mod)) * d_hat_;
        ProjectInBall(d_hat_, options_.projection_bound_d, eps, dd_);
        d_hat_ += (dt_s * adaptation_weight_) * dd_;
      }
    }
    if (composite) CompositeSteps(dt_s * adaptation_weight_);
  }
  if (options_.saturation_aware_error) {
    for (int i = 0; i < m_; ++i) {
      const int j = input_indices_[i];
      deficit_[i] = std::clamp((*u)[j], lower_[j], upper_[j]) - (*u)[j];
    }
    deficit_pending_ = true;
    deficit_adapt_ = adapt_now;
  }
  // Reference model over the period (ZOH on r_m).
  scratch_n_.noalias() = Phi_m_ * x_m_;
  scratch_n_.noalias() += Gamma_m_ * r_m_;
  x_m_.swap(scratch_n_);
  if (composite) AdvanceFilters();
}

Eigen::VectorXd FullStateController::ReferenceOutputs() const {
  if (!options_.adaptive) return {};
  return gains_.C_t * x_m_ + yt0_;
}

double FullStateController::ParameterNorm() const {
  return std::sqrt(K_.squaredNorm() + Q_.squaredNorm() + d_hat_.squaredNorm());
}

nlohmann::json FullStateController::ParametersJson() const {
  nlohmann::json j;
  j["kind"] = name();
  j["num_parameters"] = num_parameters();
  j["num_filter_states"] = num_filter_states();
  j["K"] = MatrixToJson(K_);
  j["Q"] = MatrixToJson(Q_);
  j["d_hat"] = VectorToJson(d_hat_);
  j["K_change_norm"] = (K_ - gains_.K).norm();
  j["Q_change_norm"] = (Q_ - gains_.Q).norm();
  j["lyapunov_residual"] = lyapunov_.residual;
  if (options_.saturation_aware_error) j["Lambda"] = MatrixToJson(Lambda_);
  j["adapting"] = adapting();
  if (options_.composite) j["prediction_error_norm"] = e_Y_.norm();
  return j;
}

void ReadFullStateCompositeOptions(const ConfigNode& node, FullStateOptions* options) {
  options->composite = node.Get<bool>("composite", options->composite);
  if (!options->composite) return;
  options->gamma_c = node.GetInRange("gamma_c", options->gamma_c, 0.0, 1e9, "prediction-error weight, >= 0");
  options->lambda_f = node.GetInRange("lambda_f", options->lambda_f, 1e-9, 1e9, "composite filter, 1/s, > 0");
}

DynamicInversionController::DynamicInversionController(DynamicInversionGains gains, double controller_period_s,
                                                       SignalLayout tracked, int num_plant_outputs,
                                                       int num_plant_inputs)
    : gains_(std::move(gains)), tracked_(std::move(tracked)), num_plant_inputs_(num_plant_inputs) {
  ThrowIf(gains_.Validate(), "gains.");
  if (!(controller_period_s > 0.0)) throw InputError("", 0, "controller_period_s", "must be > 0");
  const int n = static_cast<int>(gains_.K_x.cols()), m = static_cast<int>(gains_.K_x.rows());
  const int pt = static_cast<int>(gains_.C_t.rows());
  if (static_cast<int>(tracked_.size()) != pt) throw InputError("", 0, "tracked", "needs one name per tracked output");
  for (int i : gains_.state_output_indices) {
    if (i >= num_plant_outputs) throw InputError("", 0, "gains.state_output_indices", "index beyond the plant outputs");
  }
  input_indices_ = DrivenInputs(gains_.input_indices, m, num_plant_inputs_);
  x0_ = gains_.x0.size() ? gains_.x0 : Eigen::VectorXd::Zero(n);
  u0_ = gains_.u0.size() ? gains_.u0 : Eigen::VectorXd::Zero(num_plant_inputs_);
  if (u0_.size() != num_plant_inputs_) throw InputError("", 0, "gains.u0", "needs one entry per plant input");
  yt0_ = gains_.C_t * x0_;
  eta_ = r_ = error_ = Eigen::VectorXd::Zero(pt);
  x_p_ = Eigen::VectorXd::Zero(n);
  u_p_ = Eigen::VectorXd::Zero(m);
}

int DynamicInversionController::num_parameters() const {
  return static_cast<int>(gains_.K_x.size() + gains_.K_i.size() + gains_.K_r.size());
}

void DynamicInversionController::Update(double /*t_s*/, double dt_s, const Eigen::VectorXd& y,
                                        const Eigen::VectorXd& command, Eigen::VectorXd* u) {
  const int n = static_cast<int>(x_p_.size()), m = static_cast<int>(u_p_.size());
  HELIADAPT_CHECK(command.size() == r_.size(), "DynamicInversionController::Update: sizes");
  if (u->size() != num_plant_inputs_) u->resize(num_plant_inputs_);
  for (int i = 0; i < n; ++i) x_p_[i] = y[gains_.state_output_indices[i]] - x0_[i];
  r_ = command - yt0_;
  u_p_.noalias() = gains_.K_x * x_p_;
  u_p_.noalias() += gains_.K_i * eta_;
  u_p_.noalias() += gains_.K_r * r_;
  *u = u0_;
  for (int i = 0; i < m; ++i) (*u)[input_indices_[i]] += u_p_[i];
  // eta_dot = r - C_t x_p, integrated over the period (forward Euler, x held).
  error_ = r_;
  error_.noalias() -= gains_.C_t * x_p_;
  eta_ += dt_s * error_;
}

nlohmann::json DynamicInversionController::ParametersJson() const {
  return {{"kind", name()},
          {"num_parameters", num_parameters()},
          {"K_x", MatrixToJson(gains_.K_x)},
          {"K_i", MatrixToJson(gains_.K_i)},
          {"K_r", MatrixToJson(gains_.K_r)},
          {"eta", VectorToJson(eta_)}};
}

}  // namespace heliadapt::adapt
