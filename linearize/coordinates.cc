#include "linearize/coordinates.h"

#include <algorithm>
#include <limits>

#include <ceres/jet.h>

#include "core/error.h"

namespace heliadapt::linearize {

Coordinates::Coordinates(const SignalLayout& plant_states, bool euler)
    : plant_size_(static_cast<int>(plant_states.size())) {
  e0_ = plant_states.Find("e0");
  p_ = plant_states.Find("p");
  q_ = plant_states.Find("q");
  r_ = plant_states.Find("r");
  const bool has_quaternion = e0_ >= 0 && e0_ + 3 < plant_size_ && plant_states[e0_ + 1].name == "e1" &&
                              plant_states[e0_ + 2].name == "e2" && plant_states[e0_ + 3].name == "e3" &&
                              p_ >= 0 && q_ >= 0 && r_ >= 0;
  euler_ = euler && has_quaternion;
  std::vector<SignalInfo> signals;
  for (int i = 0; i < plant_size_; ++i) {
    if (euler_ && i == e0_) {
      phi_ = static_cast<int>(signals.size());
      signals.push_back({"phi", "rad", "roll angle (ZYX Euler, body to NED)"});
      signals.push_back({"theta", "rad", "pitch angle (ZYX Euler, body to NED)"});
      signals.push_back({"psi", "rad", "yaw angle (ZYX Euler, body to NED)"});
      source_.insert(source_.end(), {-1, -1, -1});
      i += 3;
      continue;
    }
    signals.push_back(plant_states[i]);
    source_.push_back(i);
  }
  layout_ = SignalLayout(std::move(signals));
}

Eigen::VectorXd Coordinates::FromPlantState(const Eigen::VectorXd& x) const {
  HELIADAPT_CHECK(x.size() == plant_size_, "plant state has the wrong size");
  Eigen::VectorXd xi(size());
  for (int k = 0; k < size(); ++k) {
    if (source_[k] >= 0) xi[k] = x[source_[k]];
  }
  if (euler_) {
    Eigen::Vector4d e = x.segment<4>(e0_);
    HELIADAPT_CHECK(e.norm() > 0.0, "zero attitude quaternion");
    e.normalize();
    model::UnitQuaternionToEuler(e.data(), xi.data() + phi_);
  }
  return xi;
}

Eigen::VectorXd Coordinates::ToPlantState(const Eigen::VectorXd& xi) const {
  HELIADAPT_CHECK(xi.size() == size(), "coordinate vector has the wrong size");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(plant_size_);
  ToPlantState(xi.data(), x.data());
  return x;
}

Eigen::VectorXd Coordinates::RatesFromPlant(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const {
  HELIADAPT_CHECK(x.size() == plant_size_ && xdot.size() == plant_size_, "plant vectors have the wrong size");
  const Eigen::VectorXd xi = FromPlantState(x);
  Eigen::VectorXd xi_dot(size());
  Rates(xi.data(), x.data(), xdot.data(), xi_dot.data());
  return xi_dot;
}

double Coordinates::AttitudeKinematicsMismatch(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const {
  if (!euler_) return std::numeric_limits<double>::quiet_NaN();
  // d/dt q(Euler(t)) by a Jet in one direction: the Euler rates.
  using Dual = ceres::Jet<double, 1>;
  const Eigen::VectorXd xi = FromPlantState(x);
  const Eigen::VectorXd xi_dot = RatesFromPlant(x, xdot);
  Dual angles[3];
  for (int k = 0; k < 3; ++k) angles[k] = Dual(xi[phi_ + k], 0);
  for (int k = 0; k < 3; ++k) angles[k].v[0] = xi_dot[phi_ + k];
  Dual e[4];
  model::EulerToQuaternion(angles[0], angles[1], angles[2], e);
  // The plant's quaternion may be -q(Euler) (same attitude).
  Eigen::Vector4d q_euler(e[0].a, e[1].a, e[2].a, e[3].a);
  const double sign = q_euler.dot(x.segment<4>(e0_)) < 0.0 ? -1.0 : 1.0;
  double mismatch = 0.0;
  for (int k = 0; k < 4; ++k) mismatch = std::max(mismatch, std::abs(xdot[e0_ + k] - sign * e[k].v[0]));
  return mismatch;
}

}  // namespace heliadapt::linearize
