#include "adapt/gains.h"

#include <cmath>

#include "core/error.h"

namespace heliadapt::adapt {

namespace {

bool Square(const Eigen::MatrixXd& M, int m) { return M.rows() == m && M.cols() == m; }

std::string CheckIndices(const std::vector<int>& indices, int m, const char* field) {
  if (indices.empty()) return {};
  if (static_cast<int>(indices.size()) != m) return std::string(field) + ": needs one index per channel";
  for (int i : indices) {
    if (i < 0) return std::string(field) + ": negative index";
  }
  return {};
}


// Plant input index of each of the gain point's inputs (by name).
std::vector<int> PlantInputIndices(const design::GainPoint& point, const std::string& file_label,
                                   const SignalLayout& plant_inputs) {
  std::vector<int> indices;
  for (std::size_t i = 0; i < point.inputs.size(); ++i) {
    const int index = plant_inputs.Find(point.inputs[i].name);
    if (index < 0) throw InputError(file_label, 0, "inputs", "'" + point.inputs[i].name + "' is not a plant input");
    indices.push_back(index);
  }
  return indices;
}

Eigen::MatrixXd PointMatrix(const design::GainPoint& point, const std::string& file_label, const std::string& name) {
  const design::GainMatrix* found = point.Find(name);
  if (found == nullptr) throw InputError(file_label, 0, "matrices." + name, "missing");
  return found->values;
}

std::vector<int> Identity(Eigen::Index n) {
  std::vector<int> indices(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) indices[static_cast<std::size_t>(i)] = static_cast<int>(i);
  return indices;
}

}  // namespace

Eigen::MatrixXd PolePlacementGains::Theta() const {
  const int m = num_channels();
  Eigen::MatrixXd theta(m, 2 * m * nu);
  theta.leftCols(m) = K_0;
  int column = m;
  for (const auto& Ci : C) {
    theta.middleCols(column, m) = Ci;
    column += m;
  }
  for (const auto& Dj : D) {
    theta.middleCols(column, m) = Dj;
    column += m;
  }
  return theta;
}

std::string PolePlacementGains::Validate() const {
  const int m = num_channels();
  if (m < 1 || !Square(K_0, m)) return "K_0: must be square and non-empty";
  if (nu < 1) return "nu: must be >= 1";
  if (r_q.size() != nu) return "r_q: needs nu coefficients (degree nu - 1, lowest power first)";
  if (std::abs(r_q[nu - 1] - 1.0) > 1e-12) return "r_q: must be monic";
  if (static_cast<int>(C.size()) != nu - 1) return "C: needs nu - 1 matrices";
  if (static_cast<int>(D.size()) != nu) return "D: needs nu matrices";
  for (const auto& M : C) {
    if (!Square(M, m)) return "C: each C_i must be m x m";
  }
  for (const auto& M : D) {
    if (!Square(M, m)) return "D: each D_j must be m x m";
  }
  if (static_cast<int>(reference_denominators.size()) != m) return "reference_denominators: needs m polynomials";
  for (const auto& den : reference_denominators) {
    if (den.size() < 2 || std::abs(den[den.size() - 1] - 1.0) > 1e-12) {
      return "reference_denominators: each must be monic of degree >= 1";
    }
  }
  if (K_p.size() != 0 && !Square(K_p, m)) return "K_p: must be m x m";
  if (postcompensator.size() != 0 && postcompensator.rows() != m) return "postcompensator: must have m rows";
  if (!precompensator_orders.empty() && static_cast<int>(precompensator_orders.size()) != m) {
    return "precompensator_orders: needs m entries";
  }
  for (int k : precompensator_orders) {
    if (k < 0) return "precompensator_orders: must be >= 0";
  }
  if (!(precompensator_pole_rad_s > 0.0)) return "precompensator_pole_rad_s: must be > 0";
  if (std::string e = CheckIndices(input_indices, m, "input_indices"); !e.empty()) return e;
  if (!Theta().allFinite()) return "Theta: not finite";
  return {};
}

PolePlacementGains PolePlacementGainsFromBezout(const design::BezoutSolution& solution,
                                                const std::vector<Eigen::VectorXd>& reference_denominators,
                                                const Eigen::MatrixXd& postcompensator,
                                                const mfd::Precompensator* precompensator) {
  const design::BezoutController& c = solution.controller;
  PolePlacementGains gains;
  gains.nu = c.nu;
  gains.r_q = c.r_q;
  gains.K_0 = c.K_0;
  gains.C = c.C;
  gains.D = c.D;
  gains.K_p = solution.K_p;
  gains.reference_denominators = reference_denominators;
  gains.postcompensator = postcompensator;
  if (precompensator != nullptr) {
    bool any = false;
    for (int k : precompensator->k) any = any || k > 0;
    if (any) {
      gains.precompensator_orders = precompensator->k;
      gains.precompensator_pole_rad_s = precompensator->pole_rad_s;
    }
  }
  return gains;
}

PolePlacementGains PolePlacementGainsFromGainPoint(const design::GainFile& file, const design::GainPoint& point,
                                                   const std::string& file_label) {
  auto matrix = [&](const std::string& name) { return PointMatrix(point, file_label, name); };
  auto vector = [&](const nlohmann::json& j, const std::string& key) {
    if (!j.is_array()) throw InputError(file_label, 0, key, "must be a list of numbers");
    Eigen::VectorXd v(static_cast<int>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_number()) throw InputError(file_label, 0, key, "must be a list of numbers");
      v[static_cast<int>(i)] = j[i].get<double>();
    }
    return v;
  };
  const nlohmann::json& c = file.controller;
  if (!c.contains("nu") || !c["nu"].is_number_integer()) throw InputError(file_label, 0, "controller.nu", "missing");
  PolePlacementGains gains;
  gains.nu = c["nu"].get<int>();
  if (!c.contains("r_q")) throw InputError(file_label, 0, "controller.r_q", "missing");
  gains.r_q = vector(c["r_q"], "controller.r_q");
  if (!c.contains("r_m") || !c["r_m"].is_array()) throw InputError(file_label, 0, "controller.r_m", "missing");
  for (std::size_t i = 0; i < c["r_m"].size(); ++i) {
    gains.reference_denominators.push_back(vector(c["r_m"][i], "controller.r_m[" + std::to_string(i) + "]"));
  }
  gains.K_0 = matrix("K_0");
  for (int i = 1; i < gains.nu; ++i) gains.C.push_back(matrix("C_" + std::to_string(i)));
  for (int j = 0; j < gains.nu; ++j) gains.D.push_back(matrix("D_" + std::to_string(j)));
  gains.K_p = matrix("K_p");
  gains.postcompensator = matrix("T");
  if (c.contains("precompensator") && c["precompensator"].contains("k")) {
    const Eigen::VectorXd k = vector(c["precompensator"]["k"], "controller.precompensator.k");
    bool any = false;
    for (int i = 0; i < k.size(); ++i) any = any || k[i] > 0.5;
    if (any) {
      for (int i = 0; i < k.size(); ++i) gains.precompensator_orders.push_back(static_cast<int>(std::lround(k[i])));
      gains.precompensator_pole_rad_s = c["precompensator"].value("pole_rad_s", 1.0);
    }
  }
  gains.u0 = point.u0;
  if (const std::string problem = gains.Validate(); !problem.empty()) {
    throw InputError(file_label, 0, "matrices", problem);
  }
  return gains;
}

PolePlacementGains PolePlacementGainsFromGainPoint(const design::GainFile& file, const design::GainPoint& point,
                                                   const std::string& file_label, const SignalLayout& plant_inputs,
                                                   const Eigen::VectorXd& plant_u0) {
  PolePlacementGains gains = PolePlacementGainsFromGainPoint(file, point, file_label);
  if (plant_u0.size() != static_cast<Eigen::Index>(plant_inputs.size())) {
    throw InputError(file_label, 0, "plant_u0", "needs one trim value per plant input");
  }
  if (static_cast<int>(point.inputs.size()) != gains.num_channels()) {
    throw InputError(file_label, 0, "inputs", "the gain point names " + std::to_string(point.inputs.size()) +
                                                  " inputs for " + std::to_string(gains.num_channels()) + " channels");
  }
  gains.input_indices = PlantInputIndices(point, file_label, plant_inputs);
  gains.u0 = plant_u0;
  return gains;
}

// The part the full-state and DI loaders share: every design state measured by name, the plant
// input channels and trims, the operating point, then the gains' own Validate().
namespace {
template <typename Gains>
void FinishFullStateGains(const design::GainPoint& point, const std::string& file_label,
                          const SignalLayout& plant_inputs, const Eigen::VectorXd& plant_u0, Eigen::Index num_states,
                          Gains* gains) {
  gains->state_output_indices = Identity(num_states);
  gains->input_indices = PlantInputIndices(point, file_label, plant_inputs);
  gains->x0 = point.x0;
  gains->u0 = plant_u0;
  if (const std::string problem = gains->Validate(); !problem.empty()) throw InputError(file_label, 0, "matrices", problem);
}
}  // namespace

std::string FullStateGains::Validate() const {
  const int m = num_channels(), n = num_states();
  if (m < 1 || n < 1) return "K: must be m x n, non-empty";
  if (!Square(Q, m)) return "Q: must be m x m";
  if (!Square(A_m, n)) return "A_m: must be n x n";
  if (B_m.rows() != n || B_m.cols() != m) return "B_m: must be n x m";
  if (C_t.rows() != m || C_t.cols() != n) return "C_t: must be m x n (as many tracked outputs as inputs)";
  if (!Square(N_r, m)) return "N_r: must be m x m";
  if (static_cast<int>(state_output_indices.size()) != n) return "state_output_indices: needs n entries";
  for (int i : state_output_indices) {
    if (i < 0) return "state_output_indices: every design state must be a measured plant output";
  }
  if (std::string e = CheckIndices(input_indices, m, "input_indices"); !e.empty()) return e;
  if (x0.size() != 0 && x0.size() != n) return "x0: needs n entries";
  return {};
}

std::vector<int> FindStateOutputs(const SignalLayout& states, const SignalLayout& plant_outputs) {
  std::vector<int> indices;
  for (std::size_t i = 0; i < states.size(); ++i) indices.push_back(plant_outputs.Find(states[i].name));
  return indices;
}

FullStateGains FullStateGainsFromLq(const design::LqDesign& lq, const linearize::LinearModel& model,
                                    const SignalLayout& plant_outputs) {
  FullStateGains gains;
  gains.K = lq.K;
  gains.Q = lq.Q;
  gains.A_m = lq.A_m;
  gains.B_m = lq.B_m;
  gains.C_t = lq.C_t;
  gains.N_r = lq.N_r;
  gains.state_output_indices = FindStateOutputs(model.states, plant_outputs);
  gains.x0 = model.x0;
  gains.u0 = model.u0;
  return gains;
}

FullStateGains FullStateGainsFromGainPoint(const design::GainPoint& point, const std::string& file_label,
                                           const SignalLayout& plant_inputs, const Eigen::VectorXd& plant_u0) {
  FullStateGains gains;
  gains.K = PointMatrix(point, file_label, "K");
  gains.Q = PointMatrix(point, file_label, "Q");
  gains.A_m = PointMatrix(point, file_label, "A_m");
  gains.B_m = PointMatrix(point, file_label, "B_m");
  gains.N_r = PointMatrix(point, file_label, "N_r");
  gains.C_t = PointMatrix(point, file_label, "C_t");
  FinishFullStateGains(point, file_label, plant_inputs, plant_u0, gains.K.cols(), &gains);
  return gains;
}

std::string DynamicInversionGains::Validate() const {
  const auto n = K_x.cols(), m = K_x.rows(), p = C_t.rows();
  if (m < 1 || n < 1) return "K_x: must be m x n, non-empty";
  if (C_t.cols() != n) return "C_t: must be p_t x n";
  if (K_i.rows() != m || K_i.cols() != p) return "K_i: must be m x p_t";
  if (K_r.rows() != m || K_r.cols() != p) return "K_r: must be m x p_t";
  if (static_cast<long>(state_output_indices.size()) != n) return "state_output_indices: needs n entries";
  for (int i : state_output_indices) {
    if (i < 0) return "state_output_indices: every design state must be a measured plant output";
  }
  if (std::string e = CheckIndices(input_indices, static_cast<int>(m), "input_indices"); !e.empty()) return e;
  if (x0.size() != 0 && x0.size() != n) return "x0: needs n entries";
  return {};
}

DynamicInversionGains DynamicInversionGainsFromGainPoint(const design::GainPoint& point, const std::string& file_label,
                                                         const SignalLayout& plant_inputs,
                                                         const Eigen::VectorXd& plant_u0) {
  DynamicInversionGains gains;
  gains.K_x = PointMatrix(point, file_label, "K_x");
  gains.K_i = PointMatrix(point, file_label, "K_i");
  gains.K_r = PointMatrix(point, file_label, "K_r");
  gains.C_t = PointMatrix(point, file_label, "C_t");
  FinishFullStateGains(point, file_label, plant_inputs, plant_u0, gains.K_x.cols(), &gains);
  return gains;
}

DynamicInversionGains DynamicInversionGainsFromDesign(const design::DynamicInversionDesign& di,
                                                      const linearize::LinearModel& model,
                                                      const SignalLayout& plant_outputs) {
  DynamicInversionGains gains;
  gains.K_x = di.K_x;
  gains.K_i = di.K_i;
  gains.K_r = di.K_r;
  gains.C_t = di.C_t;
  gains.state_output_indices = FindStateOutputs(model.states, plant_outputs);
  gains.x0 = model.x0;
  gains.u0 = model.u0;
  return gains;
}

}  // namespace heliadapt::adapt
