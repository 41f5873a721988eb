#include "design/controller_realization.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "design/bezout.h"
#include "mfd/mfd.h"

namespace heliadapt::design {
namespace {

const Eigen::MatrixXd& PointMatrix(const GainPoint& point, const std::string& label, const std::string& name, int rows,
                                   int cols) {
  const GainMatrix* found = point.Find(name);
  if (found == nullptr) throw InputError(label, 0, "matrices." + name, "missing");
  if (found->values.rows() != rows || found->values.cols() != cols)
    throw InputError(label, 0, "matrices." + name,
                     "must be " + std::to_string(rows) + " x " + std::to_string(cols) + ", is " +
                         std::to_string(found->values.rows()) + " x " + std::to_string(found->values.cols()));
  return found->values;
}

Eigen::VectorXd JsonVector(const nlohmann::json& j, const std::string& label, const std::string& key) {
  if (!j.is_array()) throw InputError(label, 0, key, "must be a list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) throw InputError(label, 0, key, "must be a list of numbers");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

void CheckNames(const SignalLayout& got, const SignalLayout& expected, const std::string& label,
                const std::string& key) {
  if (got.Names() != expected.Names())
    throw InputError(label, 0, key, "the point's signals differ from the linear model's (another design model?)");
}

SignalLayout Named(const std::string& prefix, int count, const std::string& description) {
  std::vector<SignalInfo> signals;
  for (int i = 0; i < count; ++i) signals.push_back({prefix + std::to_string(i + 1), "1", description});
  return SignalLayout(signals);
}

/// The model from u to its own states (C = I, D = 0): what a full-state law reads.
linearize::LinearModel StatesMeasured(const linearize::LinearModel& model) {
  linearize::LinearModel plant = model;
  const int n = model.num_states();
  plant.C = Eigen::MatrixXd::Identity(n, n);
  plant.D = Eigen::MatrixXd::Zero(n, model.num_inputs());
  plant.outputs = model.states;
  return plant;
}

/// Removes the measured signals K(s) does not read: columns of [B_k; D_k] that are exactly zero.
void DropUnreadSignals(DesignedLoop* loop) {
  linearize::LinearModel& k = loop->controller;
  std::vector<int> kept;
  for (int j = 0; j < k.num_inputs(); ++j) {
    const bool read = (k.B.rows() > 0 && k.B.col(j).cwiseAbs().maxCoeff() > 0.0) ||
                      (k.D.rows() > 0 && k.D.col(j).cwiseAbs().maxCoeff() > 0.0);
    if (read) kept.push_back(j);
  }
  if (static_cast<int>(kept.size()) == k.num_inputs()) return;
  const auto n = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd Bk(k.B.rows(), n), Dk(k.D.rows(), n), Cp(n, loop->plant.C.cols()), Dp(n, loop->plant.D.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    Bk.col(i) = k.B.col(kept[i]);
    Dk.col(i) = k.D.col(kept[i]);
    Cp.row(i) = loop->plant.C.row(kept[i]);
    Dp.row(i) = loop->plant.D.row(kept[i]);
  }
  k.B = Bk;
  k.D = Dk;
  k.inputs = k.inputs.Subset(kept);
  loop->plant.C = Cp;
  loop->plant.D = Dp;
  loop->plant.outputs = loop->plant.outputs.Subset(kept);
}

/// W_c = diag(1/(s + a)^k_i) (eq. 29) as a state space from v to u, the filter chain of
/// mfd::CompensatedModel applied to a static identity (no second realization of the chain).
linearize::LinearModel PrecompensatorStateSpace(const std::vector<int>& k, double pole_rad_s,
                                                const SignalLayout& inputs) {
  const int m = static_cast<int>(k.size());
  linearize::LinearModel identity;
  identity.A = Eigen::MatrixXd::Zero(0, 0);
  identity.B = Eigen::MatrixXd::Zero(0, m);
  identity.C = Eigen::MatrixXd::Zero(m, 0);
  identity.D = Eigen::MatrixXd::Identity(m, m);
  identity.inputs = inputs;
  identity.outputs = inputs;
  mfd::Precompensator pre;
  pre.k = k;
  pre.pole_rad_s = pole_rad_s;
  return mfd::CompensatedModel(identity, Eigen::MatrixXd(), pre);
}

DesignedLoop RealizePolePlacement(const linearize::LinearModel& model, const nlohmann::json& scalars,
                                  const GainPoint& point, const std::string& label) {
  const int m = model.num_inputs(), p = model.num_outputs();
  if (!scalars.contains("nu") || !scalars["nu"].is_number_integer() || scalars["nu"].get<int>() < 1)
    throw InputError(label, 0, "controller.nu", "missing (an integer >= 1)");
  BezoutController c;
  c.nu = scalars["nu"].get<int>();
  if (!scalars.contains("r_q")) throw InputError(label, 0, "controller.r_q", "missing");
  c.r_q = JsonVector(scalars["r_q"], label, "controller.r_q");
  if (c.r_q.size() != c.nu || std::abs(c.r_q[c.nu - 1] - 1.0) > 1e-12)
    throw InputError(label, 0, "controller.r_q", "needs nu coefficients, monic, lowest power first");
  c.K_0 = PointMatrix(point, label, "K_0", m, m);
  for (int i = 1; i < c.nu; ++i) c.C.push_back(PointMatrix(point, label, "C_" + std::to_string(i), m, m));
  for (int j = 0; j < c.nu; ++j) c.D.push_back(PointMatrix(point, label, "D_" + std::to_string(j), m, m));
  const Eigen::MatrixXd& T = PointMatrix(point, label, "T", m, p);
  CheckNames(point.Find("T")->cols, model.outputs, label, "matrices.T.cols");
  std::vector<int> k(static_cast<std::size_t>(m), 0);
  double pole_rad_s = 1.0;
  if (scalars.contains("precompensator") && scalars["precompensator"].contains("k")) {
    const Eigen::VectorXd orders = JsonVector(scalars["precompensator"]["k"], label, "controller.precompensator.k");
    if (orders.size() != m) throw InputError(label, 0, "controller.precompensator.k", "needs one order per input");
    for (int i = 0; i < m; ++i) k[static_cast<std::size_t>(i)] = static_cast<int>(std::lround(orders[i]));
    pole_rad_s = scalars["precompensator"].value("pole_rad_s", 1.0);
    if (!(pole_rad_s > 0.0)) throw InputError(label, 0, "controller.precompensator.pole_rad_s", "must be > 0");
  }

  // K_22 from z to v, then y -> z = T y at its input and v -> u = W_c v at its output:
  // state [xi (K_22); w (W_c)].
  const BezoutControllerStateSpace k22 = RealizeBezoutController(c);
  const linearize::LinearModel wc = PrecompensatorStateSpace(k, pole_rad_s, model.inputs);
  const auto nk = k22.A.rows(), nw = wc.A.rows();
  DesignedLoop loop;
  loop.plant = model;
  if (loop.plant.D.size() == 0) loop.plant.D = Eigen::MatrixXd::Zero(p, m);
  linearize::LinearModel& K = loop.controller;
  K.A = Eigen::MatrixXd::Zero(nk + nw, nk + nw);
  K.A.topLeftCorner(nk, nk) = k22.A;
  K.A.bottomLeftCorner(nw, nk) = wc.B * k22.C;
  K.A.bottomRightCorner(nw, nw) = wc.A;
  K.B = Eigen::MatrixXd(nk + nw, p);
  K.B.topRows(nk) = k22.B_z * T;
  K.B.bottomRows(nw) = wc.B * k22.D_z * T;
  K.C = Eigen::MatrixXd(m, nk + nw);
  K.C.leftCols(nk) = wc.D * k22.C;
  K.C.rightCols(nw) = wc.C;
  K.D = wc.D * k22.D_z * T;
  std::vector<SignalInfo> states;
  const int q = c.nu - 1;
  for (int half = 0; half < 2; ++half)  // xi_u (filtered v), then xi_y (filtered z)
    for (int ch = 0; ch < m; ++ch)
      for (int power = 0; power < q; ++power) {
        std::string name = half == 0 ? "xi_v" : "xi_z";
        name.append(std::to_string(ch + 1)).append("_").append(std::to_string(power));
        states.push_back({name, "1", "[s^" + std::to_string(power) + "/r_q] " + (half == 0 ? "v" : "z") + " (eq. 22)"});
      }
  for (std::size_t i = 0; i < wc.states.size(); ++i) states.push_back(wc.states[i]);
  K.states = SignalLayout(states);
  K.inputs = model.outputs;
  K.outputs = model.inputs;
  return loop;
}

DesignedLoop RealizeFullState(const linearize::LinearModel& model, const std::string& kind, const GainPoint& point,
                              const std::string& label) {
  const int n = model.num_states(), m = model.num_inputs();
  CheckNames(point.states, model.states, label, "states");
  DesignedLoop loop;
  loop.reads_states = true;
  loop.plant = StatesMeasured(model);
  linearize::LinearModel& K = loop.controller;
  K.inputs = model.states;
  K.outputs = model.inputs;
  if (kind == "lq") {
    const Eigen::MatrixXd& gain = PointMatrix(point, label, "K", m, n);
    const Eigen::MatrixXd& Q = PointMatrix(point, label, "Q", m, m);
    K.A = Eigen::MatrixXd::Zero(0, 0);
    K.B = Eigen::MatrixXd::Zero(0, n);
    K.C = Eigen::MatrixXd::Zero(m, 0);
    K.D = Q * gain;
    return loop;
  }
  const GainMatrix* ct = point.Find("C_t");
  if (ct == nullptr) throw InputError(label, 0, "matrices.C_t", "missing");
  const int pt = static_cast<int>(ct->values.rows());
  const Eigen::MatrixXd& C_t = PointMatrix(point, label, "C_t", pt, n);
  K.A = Eigen::MatrixXd::Zero(pt, pt);
  K.B = -C_t;
  K.C = PointMatrix(point, label, "K_i", m, pt);
  K.D = PointMatrix(point, label, "K_x", m, n);
  K.states = Named("eta", pt, "integral of the tracking error (r = 0)");
  return loop;
}

}  // namespace

DesignedLoop RealizeDesignedLoop(const linearize::LinearModel& model, const std::string& kind,
                                 const nlohmann::json& controller, const GainPoint& point,
                                 const std::string& file_label) {
  CheckNames(point.inputs, model.inputs, file_label, "inputs");
  DesignedLoop loop;
  if (kind == "bezout" || kind == "fixed_pp") {
    loop = RealizePolePlacement(model, controller, point, file_label);
  } else if (kind == "lq" || kind == "dynamic_inversion") {
    loop = RealizeFullState(model, kind, point, file_label);
  } else {
    throw InputError(file_label, 0, "kind", "no realization for controller kind '" + kind + "'");
  }
  DropUnreadSignals(&loop);
  return loop;
}

}  // namespace heliadapt::design
