#include "adapt/model_reference.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include <Eigen/Dense>

#include "adapt/gains.h"
#include "core/error.h"
#include "design/structure.h"
#include "mfd/polynomial_matrix.h"

namespace heliadapt::adapt {

namespace {

using mfd::Polynomial;

std::string Number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// Coefficients with exact trailing zeros dropped (at least one kept).
Eigen::VectorXd TrimZeros(const Eigen::VectorXd& c) {
  Eigen::Index size = c.size();
  while (size > 1 && c[size - 1] == 0.0) --size;
  return c.head(size);
}

int Degree(const Eigen::VectorXd& c) {
  for (Eigen::Index k = c.size() - 1; k >= 0; --k) {
    if (c[k] != 0.0) return static_cast<int>(k);
  }
  return -1;
}

bool IsHurwitz(const Eigen::VectorXd& den) {
  const Polynomial p(TrimZeros(den));
  if (p.degree() < 1) return true;
  const Eigen::VectorXcd roots = p.Roots();
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    if (!(roots[i].real() < 0.0)) return false;
  }
  return true;
}

// Quotient of a / b; *remainder_norm the relative size of the remainder.
Eigen::VectorXd Divide(const Eigen::VectorXd& a_in, const Eigen::VectorXd& b_in, double* remainder_norm) {
  Eigen::VectorXd a = TrimZeros(a_in);
  const Eigen::VectorXd b = TrimZeros(b_in);
  const int da = Degree(a), db = Degree(b);
  HELIADAPT_CHECK(db >= 0, "Divide: zero divisor");
  if (da < db) {
    *remainder_norm = a.norm() > 0.0 ? 1.0 : 0.0;
    return Eigen::VectorXd::Zero(1);
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(da - db + 1);
  for (int k = da - db; k >= 0; --k) {
    q[k] = a[k + db] / b[db];
    for (int j = 0; j <= db; ++j) a[k + j] -= q[k] * b[j];
  }
  *remainder_norm = a.head(db).norm() / std::max(a_in.norm(), 1e-300);
  return q;
}

Eigen::VectorXd Multiply(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (Polynomial(a) * Polynomial(b)).coefficients();
}

Eigen::VectorXd Padded(const Eigen::VectorXd& c, int size) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size);
  const int n = std::min<int>(size, static_cast<int>(c.size()));
  out.head(n) = c.head(n);
  return out;
}

Eigen::VectorXd CharacteristicPolynomial(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return Eigen::VectorXd::Ones(1);
  return Polynomial::FromRoots(Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues()).coefficients();
}

}  // namespace

PlantInterface PlantInterface::Of(const model::Plant& plant, const Eigen::VectorXd& u0) {
  return {plant.outputs(), plant.inputs(), u0};
}

DesignPlumbing::DesignPlumbing(const linearize::LinearModel& design, const PlantInterface& plant, bool need_states,
                               bool trim_input, const std::string& law)
    : C_(design.C), tracked_(design.outputs), num_plant_outputs_(static_cast<int>(plant.outputs.size())) {
  const int n = design.num_states(), m = design.num_inputs(), p = design.num_outputs();
  const std::string key = law + ".design";
  x0_ = design.x0.size() == n ? design.x0 : Eigen::VectorXd::Zero(n);
  state_indices_ = FindStateOutputs(design.states, plant.outputs);
  bool all_states = true;
  for (int i = 0; i < n; ++i) {
    if (state_indices_[i] >= 0) continue;
    all_states = false;
    if (need_states) {
      throw InputError("", 0, key,
                       "design state '" + design.states[i].name + "' is not a measured plant output: " + law +
                           " feeds back the full state (assumption: state measurement)");
    }
  }
  for (int i = 0; i < p; ++i) {
    const int index = plant.outputs.Find(design.outputs[i].name);
    if (index < 0 && !all_states) {
      throw InputError("", 0, key,
                       "design output '" + design.outputs[i].name + "' is not a measured plant output");
    }
    output_indices_.push_back(index);
  }
  for (int j = 0; j < m; ++j) {
    const int index = plant.inputs.Find(design.inputs[j].name);
    if (index < 0) throw InputError("", 0, key, "design input '" + design.inputs[j].name + "' is not a plant input");
    input_indices_.push_back(index);
  }
  const int plant_m = static_cast<int>(plant.inputs.size());
  u0_ = plant.u0.size() == plant_m ? plant.u0 : Eigen::VectorXd::Zero(plant_m);
  if (plant.u0.size() != 0 && plant.u0.size() != plant_m) {
    throw InputError("", 0, key, "the trim input needs one entry per plant input");
  }
  if (!trim_input) {
    for (int index : input_indices_) u0_[index] = 0.0;
  }
  y0_ = C_ * x0_;
  x_scratch_ = Eigen::VectorXd::Zero(n);
}

void DesignPlumbing::States(const Eigen::VectorXd& y, Eigen::VectorXd* x_p) const {
  for (int i = 0; i < num_states(); ++i) (*x_p)[i] = y[state_indices_[i]] - x0_[i];
}

void DesignPlumbing::Outputs(const Eigen::VectorXd& y, Eigen::VectorXd* y_p) const {
  bool computed = false;
  for (int i = 0; i < num_outputs(); ++i) {
    if (output_indices_[i] >= 0) {
      (*y_p)[i] = y[output_indices_[i]] - y0_[i];
      continue;
    }
    if (!computed) {
      States(y, &x_scratch_);
      computed = true;
    }
    (*y_p)[i] = C_.row(i).dot(x_scratch_);
  }
}

void DesignPlumbing::Write(const Eigen::VectorXd& u_p, Eigen::VectorXd* u) const {
  if (u->size() != u0_.size()) u->resize(u0_.size());
  *u = u0_;
  for (int j = 0; j < num_inputs(); ++j) (*u)[input_indices_[j]] += u_p[j];
}

std::string StateReferenceModel::Validate(int n, int m) const {
  if (A_r.rows() != n || A_r.cols() != n) return "A_r must be " + std::to_string(n) + " x " + std::to_string(n);
  if (B_r.rows() != n || B_r.cols() != m) return "B_r must be " + std::to_string(n) + " x " + std::to_string(m);
  if (!A_r.allFinite() || !B_r.allFinite()) return "A_r and B_r must be finite";
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(A_r).eigenvalues();
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    if (!(eig[i].real() < 0.0)) return "A_r must be Hurwitz (eigenvalue " + Number(eig[i].real()) + " + " + Number(eig[i].imag()) + "i)";
  }
  return {};
}

StateReferenceModel SecondOrderChainReference(const linearize::LinearModel& design, double omega_n_rad_s,
                                              double zeta) {
  const int n = design.num_states(), p = design.num_outputs();
  if (!(omega_n_rad_s > 0.0) || !(zeta > 0.0)) {
    throw InputError("", 0, "reference_model", "omega_n and zeta must be > 0");
  }
  StateReferenceModel ref{design.A, Eigen::MatrixXd::Zero(n, p)};
  for (int i = 0; i < p; ++i) {
    int j = -1;
    for (int c = 0; c < n; ++c) {
      if (design.C(i, c) == 0.0) continue;
      if (j >= 0 || design.C(i, c) != 1.0) j = -2;
      if (j == -1) j = c;
    }
    int k = -1;
    if (j >= 0 && design.B.row(j).isZero(0.0)) {
      for (int c = 0; c < n; ++c) {
        if (design.A(j, c) == 0.0) continue;
        if (k >= 0 || design.A(j, c) != 1.0 || c == j) k = -2;
        if (k == -1) k = c;
      }
    }
    if (j < 0 || k < 0) {
      throw InputError("", 0, "reference_model",
                       "output '" + design.outputs[i].name +
                           "' is not a state whose derivative is another state (a position and its rate): "
                           "give A_r and B_r instead");
    }
    ref.A_r.row(k).setZero();
    ref.A_r(k, j) = -omega_n_rad_s * omega_n_rad_s;
    ref.A_r(k, k) = -2.0 * zeta * omega_n_rad_s;
    ref.B_r(k, i) = omega_n_rad_s * omega_n_rad_s;
  }
  return ref;
}

MatchingGains SolveMatching(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const StateReferenceModel& ref) {
  MatchingGains gains;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(B);
  const Eigen::MatrixXd dA = ref.A_r - A;
  gains.K_x = cod.solve(dA).transpose();
  gains.K_r = cod.solve(ref.B_r).transpose();
  const double scale_A = std::max({dA.norm(), ref.A_r.norm(), 1e-300});
  gains.residual_A = (A + B * gains.K_x.transpose() - ref.A_r).norm() / scale_A;
  gains.residual_B = (B * gains.K_r.transpose() - ref.B_r).norm() / std::max(ref.B_r.norm(), 1e-300);
  return gains;
}

int TransferFunction::RelativeDegree() const { return Degree(den) - Degree(num); }

double TransferFunction::HighFrequencyGain() const {
  const int dn = Degree(num), dd = Degree(den);
  return dn < 0 || dd < 0 ? 0.0 : num[dn] / den[dd];
}

double TransferFunction::DcGain() const { return num.size() && den.size() ? num[0] / den[0] : 0.0; }

std::string TransferFunction::Validate() const {
  if (num.size() == 0 || den.size() == 0 || !num.allFinite() || !den.allFinite()) {
    return "numerator and denominator need finite coefficients";
  }
  if (Degree(num) < 0) return "the numerator is zero";
  if (Degree(den) < 0) return "the denominator is zero";
  if (RelativeDegree() < 0) return "improper (numerator degree above the denominator's)";
  if (!IsHurwitz(den)) return "the denominator is not Hurwitz";
  return {};
}

TransferFunction TransferFunction::Normalized() const {
  const Eigen::VectorXd d = TrimZeros(den);
  const double lead = d[d.size() - 1];
  return {TrimZeros(num) / lead, d / lead};
}

TransferFunction TransferFunctionFromRoots(double gain, const std::vector<double>& zeros,
                                           const std::vector<double>& poles) {
  Polynomial num = Polynomial::Constant(gain), den = Polynomial::Constant(1.0);
  for (double z : zeros) num = num * Polynomial(Eigen::Vector2d(-z, 1.0));
  for (double p : poles) den = den * Polynomial(Eigen::Vector2d(-p, 1.0));
  return {num.coefficients(), den.coefficients()};
}

std::string OutputReferenceModel::Validate(int m, int relative_degree) const {
  if (static_cast<int>(channels.size()) != m) {
    return "needs one channel per tracked output (" + std::to_string(m) + "), has " + std::to_string(channels.size());
  }
  for (int i = 0; i < m; ++i) {
    const std::string problem = channels[i].Validate();
    if (!problem.empty()) return "channel " + std::to_string(i) + ": " + problem;
    if (channels[i].RelativeDegree() != relative_degree) {
      return "channel " + std::to_string(i) + " has relative degree " + std::to_string(channels[i].RelativeDegree()) +
             ", the plant " + std::to_string(relative_degree) + " (the reference model must match it)";
    }
  }
  return {};
}

ZohStateSpace DiagonalTransferFilter(const std::vector<TransferFunction>& channels) {
  const int m = static_cast<int>(channels.size());
  int n = 0;
  std::vector<TransferFunction> tfs;
  for (const auto& channel : channels) {
    tfs.push_back(channel.Normalized());
    HELIADAPT_CHECK(tfs.back().RelativeDegree() >= 0, "DiagonalTransferFilter: proper channels");
    n += Degree(tfs.back().den);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, m);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(m, n), D = Eigen::MatrixXd::Zero(m, m);
  int offset = 0;
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd& den = tfs[i].den;
    const int d = Degree(den);
    const Eigen::VectorXd num = Padded(tfs[i].num, d + 1);
    // Controllable canonical form: x_k = [s^k / den] u, y = sum (num_k - num_d den_k) x_k + num_d u.
    for (int k = 0; k + 1 < d; ++k) A(offset + k, offset + k + 1) = 1.0;
    for (int k = 0; k < d; ++k) {
      A(offset + d - 1, offset + k) = -den[k];
      C(i, offset + k) = num[k] - num[d] * den[k];
    }
    if (d > 0) B(offset + d - 1, i) = 1.0;
    D(i, i) = num[d];
    offset += d;
  }
  return ZohStateSpace(A, B, C, D);
}

std::vector<TransferFunction> MultiplyChannels(const std::vector<TransferFunction>& channels,
                                               const Eigen::VectorXd& factor) {
  std::vector<TransferFunction> out;
  for (const auto& channel : channels) out.push_back({Multiply(channel.num, factor), channel.den});
  return out;
}

double SprMargin(const TransferFunction& tf_in) {
  const TransferFunction tf = tf_in.Normalized();
  if (!tf.Validate().empty() || tf.RelativeDegree() > 1) return -1.0;
  const Polynomial num(tf.num), den(tf.den);
  double scale = 1.0;
  for (const Polynomial* p : {&num, &den}) {
    const Eigen::VectorXcd roots = p->Roots();
    for (Eigen::Index i = 0; i < roots.size(); ++i) scale = std::max(scale, std::abs(roots[i]));
  }
  const bool degree_one = tf.RelativeDegree() == 1;
  double margin = tf.DcGain();
  for (int k = 0; k <= 400; ++k) {
    const double w = scale * std::pow(10.0, -4.0 + 10.0 * k / 400.0);
    const std::complex<double> s(0.0, w);
    const double re = (num.Evaluate(s) / den.Evaluate(s)).real();
    margin = std::min(margin, degree_one ? re * (1.0 + (w / scale) * (w / scale)) : re);
  }
  return margin;
}

std::string PdjProblem(const Eigen::MatrixXd& K) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(K);
  const double scale = std::max(K.norm(), 1e-300);
  for (Eigen::Index i = 0; i < K.rows(); ++i) {
    const std::complex<double> lambda = eig.eigenvalues()[i];
    if (std::abs(lambda.imag()) > 1e-9 * scale || !(lambda.real() > 0.0)) {
      return "eigenvalue " + Number(lambda.real()) + " + " + Number(lambda.imag()) + "i is not real and positive";
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(eig.eigenvectors());
  const double condition = svd.singularValues()(0) / std::max(svd.singularValues().tail(1)(0), 1e-300);
  if (!(condition < 1e8)) return "the Jordan form is not diagonal (eigenvector condition " + Number(condition) + ")";
  return {};
}

SisoPlant SisoPlantFromDesign(const linearize::LinearModel& design, const std::string& law) {
  const std::string key = law + ".design";
  if (design.num_inputs() != 1 || design.num_outputs() != 1) {
    throw InputError("", 0, key,
                     law + " is single-input single-output; the design has " + std::to_string(design.num_inputs()) +
                         " inputs and " + std::to_string(design.num_outputs()) + " outputs");
  }
  const design::OutputStructure structure = design::AnalyseOutputs(design.A, design.B, design.C);
  if (!structure.ok || structure.relative_degrees.empty() || structure.relative_degrees[0] < 1) {
    throw InputError("", 0, key, "the design has no relative degree (the input does not reach the output)");
  }
  SisoPlant plant;
  plant.relative_degree = structure.relative_degrees[0];
  plant.k_p = structure.L(0, 0);
  plant.zeros = design::TransmissionZeros(design.A, design.B, design.C, structure);
  const Eigen::VectorXd N = Polynomial::FromRoots(plant.zeros).coefficients();
  plant.tf = {plant.k_p * N, CharacteristicPolynomial(design.A)};
  return plant;
}

Eigen::VectorXd SisoIdealParameters(const SisoPlant& plant, const TransferFunction& reference_in,
                                    const Eigen::VectorXd& r_q) {
  const TransferFunction reference = reference_in.Normalized();
  const Eigen::VectorXd D_p = plant.tf.den, N_p = plant.tf.num / plant.k_p;
  const int n = Degree(D_p), nu = static_cast<int>(r_q.size());
  if (reference.RelativeDegree() != plant.relative_degree) {
    throw InputError("", 0, "reference_model",
                     "relative degree " + std::to_string(reference.RelativeDegree()) + " differs from the plant's " +
                         std::to_string(plant.relative_degree));
  }
  if (nu < n) {
    throw InputError("", 0, "filter_order",
                     "the regressor filters need nu >= n = " + std::to_string(n) + " for the SISO matching");
  }
  const double k_m = reference.HighFrequencyGain();
  const Eigen::VectorXd Z_m = reference.num / k_m, R_m = reference.den;
  double remainder = 0.0;
  const Eigen::VectorXd Lambda_0 = Divide(r_q, Z_m, &remainder);
  if (remainder > 1e-9) {
    throw InputError("", 0, "reference_model", "the regressor filter polynomial must contain the reference model's zeros");
  }
  // D_p C + k_p N_p D = D_p r_q - N_p Lambda_0 R_m =: E, coefficients s^0 .. s^(n + nu - 2).
  const int rows = n + nu - 1;
  const Eigen::VectorXd E =
      Padded(Multiply(D_p, r_q), n + nu) - Padded(Multiply(Multiply(N_p, Lambda_0), R_m), n + nu);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, 2 * nu - 1);
  for (int k = 0; k < nu - 1; ++k) M.col(k).segment(k, n + 1) = D_p;
  for (int k = 0; k < nu; ++k) M.col(nu - 1 + k).segment(k, N_p.size()) = plant.k_p * N_p;
  const Eigen::VectorXd rhs = E.head(rows);
  const Eigen::VectorXd solution = M.completeOrthogonalDecomposition().solve(rhs);
  const double residual = (M * solution - rhs).norm() / std::max(rhs.norm(), 1.0);
  if (!(residual < 1e-8)) {
    throw InputError("", 0, "design",
                     "the MRC matching equation has no solution (residual " + Number(residual) +
                         "): the design's numerator and denominator are not coprime (give a minimal design)");
  }
  Eigen::VectorXd theta(2 * nu);
  theta << solution, k_m / plant.k_p;
  return theta;
}

bool StaticIdealParameters(const linearize::LinearModel& design, const OutputReferenceModel& reference,
                           Eigen::MatrixXd* theta) {
  const int n = design.num_states(), m = design.num_outputs();
  if (n != m || design.num_inputs() != m || static_cast<int>(reference.channels.size()) != m) return false;
  Eigen::FullPivLU<Eigen::MatrixXd> lu_C(design.C);
  if (!lu_C.isInvertible()) return false;
  Eigen::MatrixXd A_M = Eigen::MatrixXd::Zero(m, m), B_M = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i) {
    const TransferFunction tf = reference.channels[i].Normalized();
    if (Degree(tf.den) != 1 || Degree(tf.num) != 0) return false;
    A_M(i, i) = -tf.den[0];
    B_M(i, i) = tf.num[0];
  }
  const Eigen::MatrixXd CB = design.C * design.B;
  Eigen::FullPivLU<Eigen::MatrixXd> lu_CB(CB);
  if (!lu_CB.isInvertible()) return false;
  const Eigen::MatrixXd A_y = design.C * design.A * lu_C.inverse();
  Eigen::MatrixXd theta_t(m, 2 * m);
  theta_t << lu_CB.solve(A_M - A_y), lu_CB.solve(B_M);
  *theta = theta_t.transpose();
  return true;
}

Eigen::VectorXd FilterPolynomial(int nu, double pole_rad_s, const Eigen::VectorXd& reference_zeros) {
  const Eigen::VectorXd Z = TrimZeros(reference_zeros) / TrimZeros(reference_zeros).tail(1)(0);
  const int dz = Degree(Z);
  if (dz > nu - 1) {
    throw InputError("", 0, "filter_order",
                     "the reference model has " + std::to_string(dz) + " zeros: the filter order nu must be >= " +
                         std::to_string(dz + 1));
  }
  Polynomial r = Polynomial(Z);
  for (int k = 0; k < nu - 1 - dz; ++k) r = r * Polynomial(Eigen::Vector2d(pole_rad_s, 1.0));
  return r.coefficients();
}

linearize::LinearModel DesignFromTransferFunction(const TransferFunction& tf_in, const std::string& input,
                                                  const std::string& output) {
  if (tf_in.den.size() == 0 || Degree(tf_in.den) < 1 || tf_in.num.size() == 0 || Degree(tf_in.num) < 0 ||
      tf_in.RelativeDegree() < 1) {
    throw InputError("", 0, "transfer_function", "needs a strictly proper transfer function with a nonzero numerator");
  }
  const TransferFunction tf = tf_in.Normalized();
  const int n = Degree(tf.den);
  const Eigen::VectorXd b = Padded(tf.num, n);
  // Observable canonical form: x1 = y, x_k_dot = -a_(n-k) x1 + x_(k+1) + b_(n-k) u.
  linearize::LinearModel model;
  model.A = Eigen::MatrixXd::Zero(n, n);
  model.B = Eigen::MatrixXd::Zero(n, 1);
  model.C = Eigen::MatrixXd::Zero(1, n);
  model.D = Eigen::MatrixXd::Zero(1, 1);
  for (int k = 0; k < n; ++k) {
    model.A(k, 0) = -tf.den[n - 1 - k];
    if (k + 1 < n) model.A(k, k + 1) = 1.0;
    model.B(k, 0) = b[n - 1 - k];
  }
  model.C(0, 0) = 1.0;
  std::vector<SignalInfo> states;
  states.push_back({output, "1", "output (observable canonical state 1)"});
  for (int k = 1; k < n; ++k) states.push_back({output + "_x" + std::to_string(k + 1), "1", "observable canonical state"});
  model.states = SignalLayout(states);
  model.inputs = SignalLayout({{input, "1", "input"}});
  model.outputs = SignalLayout({{output, "1", "output"}});
  model.x0 = Eigen::VectorXd::Zero(n);
  model.u0 = Eigen::VectorXd::Zero(1);
  return model;
}

void UnitVector(const Eigen::VectorXd& x, Eigen::VectorXd* unit) {
  const double norm = x.norm();
  if (norm > 0.0) {
    *unit = x / norm;
  } else {
    unit->setZero();
  }
}

}  // namespace heliadapt::adapt
