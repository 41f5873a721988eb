#include "adapt/binary_mrac.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/report.h"
#include "design/structure.h"

namespace heliadapt::adapt {

namespace {

InputError Refuse(const std::string& key, const std::string& problem) { return InputError("", 0, key, problem); }

}  // namespace

std::string BinaryMracOptions::Validate() const {
  if (!(controller_period_s > 0.0) || !std::isfinite(controller_period_s)) return "controller_period_s: must be > 0";
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) return "gamma: must be finite and >= 0";
  if (!(M_theta > 0.0) || !std::isfinite(M_theta)) return "M_theta: must be > 0";
  for (double d : D0) {
    if (!(d > 0.0) || !std::isfinite(d)) return "D0: every entry must be > 0";
  }
  if (filter_order < 0) return "filter_order: must be >= 0";
  if (!(filter_pole_rad_s > 0.0)) return "filter_pole_rad_s: must be > 0";
  return {};
}

bool PassifyingMultiplier(const Eigen::MatrixXd& K, const Eigen::VectorXd& D0, Eigen::MatrixXd* L) {
  const int m = static_cast<int>(K.rows());
  Eigen::MatrixXd lower = Eigen::MatrixXd::Identity(m, m), upper = Eigen::MatrixXd::Zero(m, m);
  const double scale = std::max(K.norm(), 1e-300);
  for (int i = 0; i < m; ++i) {
    for (int j = i; j < m; ++j) upper(i, j) = K(i, j) - lower.row(i).head(i).dot(upper.col(j).head(i));
    if (!(std::abs(upper(i, i)) > 1e-12 * scale)) return false;
    for (int k = i + 1; k < m; ++k) {
      lower(k, i) = (K(k, i) - lower.row(k).head(i).dot(upper.col(i).head(i))) / upper(i, i);
    }
  }
  // K = L_p D_p U_p with L_p = lower, D_p = diag(upper): L_p D_p = lower * diag(upper).
  const Eigen::MatrixXd LD = lower * upper.diagonal().asDiagonal();
  *L = D0.asDiagonal() * LD.inverse();
  return true;
}

BinaryMracController::BinaryMracController(const BinaryMracOptions& options, const linearize::LinearModel& design,
                                           const OutputReferenceModel& reference, const PlantInterface& plant)
    : options_(options) {
  const std::string law = name();
  const std::string key = law + ".design";
  const std::string invalid = options_.Validate();
  if (!invalid.empty()) throw Refuse(law + "." + invalid.substr(0, invalid.find(':')), invalid);
  m_ = design.num_inputs();
  const int n = design.num_states();
  if (m_ < 1 || design.num_outputs() != m_) throw Refuse(key, "needs a square design (as many outputs as inputs)");
  const design::OutputStructure structure = design::AnalyseOutputs(design.A, design.B, design.C);
  for (int d : structure.relative_degrees) {
    if (d != 1) throw Refuse(key, "B-MRAC needs relative degree one for every output (C B nonsingular)");
  }
  const Eigen::MatrixXd K_nom = structure.L;
  if (!Eigen::FullPivLU<Eigen::MatrixXd>(K_nom).isInvertible()) throw Refuse(key, "C B is singular");
  const Eigen::VectorXcd zeros = design::TransmissionZeros(design.A, design.B, design.C, structure);
  for (Eigen::Index i = 0; i < zeros.size(); ++i) {
    if (!(zeros[i].real() < 0.0)) throw Refuse(key, "the design is not minimum phase");
  }
  const std::string ref_problem = reference.Validate(m_, 1);
  if (!ref_problem.empty()) throw Refuse(law + ".reference_model", ref_problem);
  for (int i = 0; i < m_; ++i) {
    if (!(SprMargin(reference.channels[i]) > 0.0)) {
      throw Refuse(law + ".reference_model", "channel " + std::to_string(i) + " is not strictly positive real");
    }
  }

  // Passifying multiplier and the PDJ condition.
  Eigen::VectorXd D0 = Eigen::VectorXd::Ones(m_);
  if (!options_.D0.empty()) {
    if (static_cast<int>(options_.D0.size()) != m_) throw Refuse(law + ".D0", "needs one entry per output");
    D0 = Eigen::Map<const Eigen::VectorXd>(options_.D0.data(), m_);
  }
  if (options_.passivation == Passivation::kLdu) {
    if (!PassifyingMultiplier(K_nom, D0, &L_)) {
      throw Refuse(law + ".passivation", "K_p = C B has a vanishing leading principal minor: no LDU multiplier");
    }
  } else {
    L_ = Eigen::MatrixXd::Identity(m_, m_);
  }
  if (options_.require_pdj) {
    const std::string pdj = PdjProblem(L_ * K_nom);
    if (!pdj.empty()) {
      throw Refuse(law + ".passivation", "L K_p is not PDJ (" + pdj + "): e_L is not WSPR (seed 003 eq. 32)");
    }
  }
  plumbing_ = DesignPlumbing(design, plant, /*need_states=*/false, /*trim_input=*/true, law);

  // Regressor and ideal parameters.
  if (options_.regressor == BinaryRegressor::kCommandMinusOutput) {
    Eigen::MatrixXd full;
    if (!StaticIdealParameters(design, reference, &full) ||
        !(full.topRows(m_) + full.bottomRows(m_)).isZero(1e-9 * std::max(1.0, full.norm()))) {
      throw Refuse(law + ".regressor",
                   "omega = r - y needs u* = Theta*^T (r - y): a design with outputs = states and A_M - C A C^-1 = -B_M");
    }
    theta_star_ = full.bottomRows(m_);
    have_ideal_ = true;
    q_ = m_;
  } else {
    const int nu = options_.filter_order > 0 ? options_.filter_order : (m_ == 1 ? n : (n == m_ ? 1 : (n + m_ - 1) / m_));
    const Eigen::VectorXd zeros_M =
        m_ == 1 ? Eigen::VectorXd(reference.channels[0].Normalized().num) : Eigen::VectorXd::Ones(1);
    const Eigen::VectorXd r_q = FilterPolynomial(nu, options_.filter_pole_rad_s, zeros_M);
    bank_ = RegressorFilterBank(m_, r_q);
    q_ = bank_.num_outputs() + m_;
    if (m_ == 1) {
      theta_star_ = SisoIdealParameters(SisoPlantFromDesign(design, law), reference.channels[0], r_q);
      have_ideal_ = true;
    } else if (nu == 1) {
      have_ideal_ = StaticIdealParameters(design, reference, &theta_star_);
    }
  }
  if (!have_ideal_) theta_star_ = Eigen::MatrixXd::Zero(q_, m_);
  if (have_ideal_ && !(theta_star_.norm() < options_.M_theta)) {
    throw Refuse(law + ".M_theta", "M_theta must exceed ||theta*|| = " + std::to_string(theta_star_.norm()) +
                                       " of the design (the projection sphere must contain the ideal parameters)");
  }
  if (options_.initial == InitialParameters::kDesign && !have_ideal_) {
    throw Refuse(law + ".initial", "no ideal parameters for this design: use initial: zero");
  }
  reference_ = DiagonalTransferFilter(reference.channels);
  y_p_ = r_ = y_m_ = e_ = e_L_ = u_p_ = u_relay_ = Eigen::VectorXd::Zero(m_);
  omega_ = Eigen::VectorXd::Zero(q_);
  bank_.Discretize(options_.controller_period_s);
  reference_.Discretize(options_.controller_period_s);
  period_s_ = options_.controller_period_s;
  Reset();
}

int BinaryMracController::num_filter_states() const { return bank_.num_states() + reference_.num_states(); }

void BinaryMracController::Reset() {
  Theta_ = options_.initial == InitialParameters::kDesign ? theta_star_ : Eigen::MatrixXd::Zero(q_, m_);
  bank_.Reset();
  reference_.Reset();
  adapting_ = true;
}

void BinaryMracController::Update(double /*t_s*/, double dt_s, const Eigen::VectorXd& y, const Eigen::VectorXd& command,
                                  Eigen::VectorXd* u) {
  HELIADAPT_CHECK(y.size() == plumbing_.num_plant_outputs() && command.size() == m_,
                  "BinaryMracController::Update: sizes");
  if (std::abs(dt_s - period_s_) > 1e-12 * period_s_) {
    bank_.Discretize(dt_s);
    reference_.Discretize(dt_s);
    period_s_ = dt_s;
  }
  plumbing_.Outputs(y, &y_p_);
  r_ = command - plumbing_.y0();
  if (options_.regressor == BinaryRegressor::kCommandMinusOutput) {
    omega_ = r_ - y_p_;
  } else {
    bank_.Output(y_p_, omega_.head(bank_.num_outputs()));
    omega_.tail(m_) = r_;
  }
  reference_.Output(r_, &y_m_);
  e_ = y_p_ - y_m_;
  e_L_.noalias() = L_ * e_;
  UnitVector(e_L_, &u_relay_);
  u_relay_ *= -options_.M_theta * omega_.norm();
  if (options_.relay_limit) {
    u_p_ = u_relay_;
  } else {
    u_p_.noalias() = Theta_.transpose() * omega_;
  }
  plumbing_.Write(u_p_, u);

  if (adapting_ && !options_.relay_limit) {
    // Theta_dot = -gamma omega e_L^T, then the projection onto the ball ||theta|| <= M_theta.
    Theta_.noalias() -= (dt_s * options_.gamma * weight_) * omega_ * e_L_.transpose();
    const double norm = Theta_.norm();
    if (norm > options_.M_theta) Theta_ *= options_.M_theta / norm;
  }
  if (options_.regressor == BinaryRegressor::kFilterBank) bank_.Advance(u_p_, y_p_);
  reference_.Advance(r_);
}

nlohmann::json BinaryMracController::ParametersJson() const {
  return {{"kind", name()},
          {"Theta", MatrixToJson(Theta_)},
          {"theta_norm", Theta_.norm()},
          {"M_theta", options_.M_theta},
          {"gamma", options_.gamma},
          {"L", MatrixToJson(L_)},
          {"theta_design", MatrixToJson(theta_star_)},
          {"theta_design_known", have_ideal_}};
}

BinaryMracOptions ReadBinaryMracOptions(const ConfigNode& node, double controller_rate_hz) {
  BinaryMracOptions o;
  o.controller_period_s = 1.0 / controller_rate_hz;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  o.relay_limit = node.Get<bool>("relay_limit", o.relay_limit);
  if (!o.relay_limit) o.gamma = node.GetInRange("gamma", o.gamma, 0.0, kInf, "adaptation gain, >= 0");
  o.M_theta = node.GetInRange("M_theta", o.M_theta, 1e-12, kInf, "projection radius, > ||theta*||");
  o.passivation =
      node.GetEnum<Passivation>("passivation", {{"ldu", Passivation::kLdu}, {"none", Passivation::kNone}}, o.passivation);
  if (node.Has("D0")) o.D0 = node.Get<std::vector<double>>("D0");
  o.require_pdj = node.Get<bool>("require_pdj", o.require_pdj);
  o.regressor = node.GetEnum<BinaryRegressor>(
      "regressor",
      {{"filter_bank", BinaryRegressor::kFilterBank}, {"command_minus_output", BinaryRegressor::kCommandMinusOutput}},
      o.regressor);
  if (o.regressor == BinaryRegressor::kFilterBank) {
    o.filter_order = node.Get<int>("filter_order", o.filter_order);
    o.filter_pole_rad_s = node.GetInRange("filter_pole", o.filter_pole_rad_s, 1e-9, kInf, "rad/s");
  }
  o.initial = node.GetEnum<InitialParameters>(
      "initial", {{"zero", InitialParameters::kZero}, {"design", InitialParameters::kDesign}}, o.initial);
  const std::string invalid = o.Validate();
  if (!invalid.empty()) throw node.Error(invalid.substr(0, invalid.find(':')), invalid);
  return o;
}

}  // namespace heliadapt::adapt
