#pragma once
// Linearization coordinates: the plant's state with the attitude quaternion (e0 e1 e2 e3) replaced
// by the Euler angles (phi theta psi, ZYX, body to NED), everything else unchanged.
//
// Why: the quaternion has four entries for three degrees of freedom. Its Jacobian has a
// direction (the norm) that is neither driven by the inputs nor seen physically, so (A, B) in
// quaternion coordinates always carries a spurious uncontrollable mode (method.md step 2).
// Euler angles are three independent coordinates; the map is exact away from theta = +-90 deg.
//
// The reduced right-hand side is the exact composition
//   xi = [.., phi, theta, psi, ..]  ->  X = X(xi)   (quaternion from Euler angles, eq. (a))
//   Xdot = f(X, U)                                  (the plant, paper eq. 1)
//   xi_dot = [.., E(phi, theta) [p q r]^T, ..]      (Euler-rate kinematics, eq. (b))
// so that a Jet through it gives the exact Jacobian in xi. The quaternion rows of f are not used
// (on the unit sphere they equal dX/dxi * xi_dot when the plant's quaternion kinematics are the
// standard qdot = 0.5 q (x) [0 p q r]; AttitudeKinematicsMismatch() checks this).
//  (a) e = q_z(psi) (x) q_y(theta) (x) q_x(phi), model::EulerToQuaternion (heli_model/attitude.h,
//      which states the conventions)
//  (b) phi_dot = p + tan(theta) (q sin(phi) + r cos(phi)),  theta_dot = q cos(phi) - r sin(phi),
//      psi_dot = (q sin(phi) + r cos(phi)) / cos(theta)
// (standard aerospace relations, e.g. Stevens & Lewis, "Aircraft Control and Simulation", 1.3.)

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/signals.h"
#include "heli_model/attitude.h"

namespace heliadapt::linearize {

class Coordinates {
 public:
  /// Coordinates for a plant with state layout `plant_states`. With `euler` true and the plant
  /// having states e0..e3 and p, q, r, the quaternion is replaced by phi, theta, psi (placed
  /// where e0 was); otherwise the coordinates are the plant's own states.
  Coordinates(const SignalLayout& plant_states, bool euler);

  /// True when the quaternion was replaced by Euler angles.
  bool euler() const { return euler_; }
  /// Names/units of the coordinates (size n_xi = n - 1 with Euler angles).
  const SignalLayout& layout() const { return layout_; }
  int size() const { return static_cast<int>(layout_.size()); }
  int plant_size() const { return plant_size_; }

  /// X (plant_size) from xi (size()): eq. (a) for the attitude, copies for the rest.
  template <typename T>
  void ToPlantState(const T* xi, T* x) const;
  /// xi_dot (size()) from xi, X = X(xi) and Xdot = f(X, U): eq. (b) for the attitude, copies
  /// for the rest.
  template <typename T>
  void Rates(const T* xi, const T* x, const T* xdot, T* xi_dot) const;

  /// xi from a plant state (double): Euler angles from the normalised quaternion.
  Eigen::VectorXd FromPlantState(const Eigen::VectorXd& x) const;
  Eigen::VectorXd ToPlantState(const Eigen::VectorXd& xi) const;
  /// xi_dot from a plant state and its derivative (double).
  Eigen::VectorXd RatesFromPlant(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const;

  /// max |qdot_plant - dq/dEuler * Euler_dot| at (x, xdot): zero when the plant's quaternion
  /// kinematics match the convention of eq. (a)-(b) (and x has a unit quaternion). NaN without
  /// Euler coordinates.
  double AttitudeKinematicsMismatch(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const;

 private:
  bool euler_ = false;
  int plant_size_ = 0;
  SignalLayout layout_;
  /// For each coordinate: the plant state it copies, or -1 for phi/theta/psi.
  std::vector<int> source_;
  int e0_ = -1, p_ = -1, q_ = -1, r_ = -1;  ///< plant indices (e1..e3 follow e0)
  int phi_ = -1;                            ///< coordinate index of phi (theta, psi follow)
};

template <typename T>
void Coordinates::ToPlantState(const T* xi, T* x) const {
  for (int k = 0; k < size(); ++k) {
    if (source_[k] >= 0) x[source_[k]] = xi[k];
  }
  if (euler_) model::EulerToQuaternion(xi[phi_], xi[phi_ + 1], xi[phi_ + 2], x + e0_);
}

template <typename T>
void Coordinates::Rates(const T* xi, const T* x, const T* xdot, T* xi_dot) const {
  for (int k = 0; k < size(); ++k) {
    if (source_[k] >= 0) xi_dot[k] = xdot[source_[k]];
  }
  if (!euler_) return;
  using std::cos;
  using std::sin;
  const T& phi = xi[phi_];
  const T& theta = xi[phi_ + 1];
  const T& p = x[p_];
  const T& q = x[q_];
  const T& r = x[r_];
  const T q_sin_r_cos = q * sin(phi) + r * cos(phi);
  xi_dot[phi_] = p + q_sin_r_cos * sin(theta) / cos(theta);
  xi_dot[phi_ + 1] = q * cos(phi) - r * sin(phi);
  xi_dot[phi_ + 2] = q_sin_r_cos / cos(theta);
}

}  // namespace heliadapt::linearize
