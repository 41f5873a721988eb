#pragma once
// Attitude conversions of the whole pipeline (the plants, trim, linearization coordinates,
// controllers and the simulated measurements), so that every stage means the same angles.
//
// Conventions:
//   - e = [e0, e1, e2, e3]: the body-to-NED attitude quaternion, scalar first (e0 = cos of half
//     the rotation angle), Hamilton product; it rotates body-axis vectors into NED axes,
//     v_N = e (x) v_B (x) conj(e). e and -e are the same attitude.
//   - ZYX Euler angles (rad): psi (yaw) about NED z, then theta (pitch) about the new y, then phi
//     (roll) about the body x; e = q_z(psi) (x) q_y(theta) (x) q_x(phi).
//   - R_NB (row-major 3x3): the body-to-NED rotation matrix, v_N = R_NB v_B.
// Equations (standard aerospace relations, Stevens & Lewis, "Aircraft Control and Simulation",
// 1.3 and 1.8; c = cos, s = sin):
//  (a) e0 = c(phi/2) c(theta/2) c(psi/2) + s(phi/2) s(theta/2) s(psi/2)
//      e1 = s(phi/2) c(theta/2) c(psi/2) - c(phi/2) s(theta/2) s(psi/2)
//      e2 = c(phi/2) s(theta/2) c(psi/2) + s(phi/2) c(theta/2) s(psi/2)
//      e3 = c(phi/2) c(theta/2) s(psi/2) - s(phi/2) s(theta/2) c(psi/2)
//  (b) the inverse of (a) on a unit quaternion, theta in [-pi/2, pi/2], phi and psi in [-pi, pi]:
//      phi = atan2(2 (e0 e1 + e2 e3), 1 - 2 (e1^2 + e2^2)),  theta = asin(2 (e0 e2 - e1 e3)),
//      psi = atan2(2 (e0 e3 + e1 e2), 1 - 2 (e2^2 + e3^2))
//      (the asin argument is clamped to [-1, 1]; near theta = +-90 deg phi and psi lose accuracy,
//      about 1e-16 / cos(theta), and at it, where only phi -+ psi is defined, they are arbitrary)
//  (c) R_NB = [e0^2+e1^2-e2^2-e3^2   2 (e1 e2 - e0 e3)      2 (e1 e3 + e0 e2)
//              2 (e1 e2 + e0 e3)      e0^2-e1^2+e2^2-e3^2   2 (e2 e3 - e0 e1)
//              2 (e1 e3 - e0 e2)      2 (e2 e3 + e0 e1)      e0^2-e1^2-e2^2+e3^2]
//      (for a quaternion of any norm this is |e|^2 times the rotation of e / |e|)
// Every function is templated on the scalar, so that a ceres::Jet through it gives exact
// derivatives (trim residuals, linearization Jacobians).

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"

namespace heliadapt::model {

/// Eq. (a): e[0..3], the unit quaternion of the ZYX Euler angles phi, theta, psi (rad).
template <typename T>
void EulerToQuaternion(const T& phi, const T& theta, const T& psi, T* e) {
  using std::cos;
  using std::sin;
  const T cf = cos(phi * T(0.5)), sf = sin(phi * T(0.5));
  const T ct = cos(theta * T(0.5)), st = sin(theta * T(0.5));
  const T cp = cos(psi * T(0.5)), sp = sin(psi * T(0.5));
  e[0] = cf * ct * cp + sf * st * sp;
  e[1] = sf * ct * cp - cf * st * sp;
  e[2] = cf * st * cp + sf * ct * sp;
  e[3] = cf * ct * sp - sf * st * cp;
}

/// Eq. (b): euler[0..2] = phi, theta, psi (rad) of a quaternion e[0..3] taken as unit (not
/// normalised here: for |e| != 1 the angles are those of eq. (b) on e as given).
template <typename T>
void UnitQuaternionToEuler(const T* e, T* euler) {
  using std::asin;
  using std::atan2;
  euler[0] = atan2(T(2.0) * (e[0] * e[1] + e[2] * e[3]), T(1.0) - T(2.0) * (e[1] * e[1] + e[2] * e[2]));
  euler[1] = asin(std::clamp(T(2.0) * (e[0] * e[2] - e[1] * e[3]), T(-1.0), T(1.0)));
  euler[2] = atan2(T(2.0) * (e[0] * e[3] + e[1] * e[2]), T(1.0) - T(2.0) * (e[2] * e[2] + e[3] * e[3]));
}

/// Eq. (b) on e / |e|: euler[0..2] = phi, theta, psi (rad) of the attitude of any nonzero
/// quaternion e[0..3]. A zero (or non-finite) quaternion is no attitude: the plant states it is
/// taken from never hold one, so it aborts as a broken invariant.
template <typename T>
void QuaternionToEuler(const T* e, T* euler) {
  using std::sqrt;
  const T norm = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
  HELIADAPT_CHECK(norm > 0.0, "zero attitude quaternion");
  const T unit[4] = {e[0] / norm, e[1] / norm, e[2] / norm, e[3] / norm};
  UnitQuaternionToEuler(unit, euler);
}

/// Eq. (c): R_NB of e = [e0, e1, e2, e3] (row-major; |e|^2 times the rotation for a non-unit e).
template <typename T>
std::array<T, 9> QuaternionToRotation(const T& e0, const T& e1, const T& e2, const T& e3) {
  return {e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3, T(2.0) * (e1 * e2 - e0 * e3), T(2.0) * (e1 * e3 + e0 * e2),
          T(2.0) * (e1 * e2 + e0 * e3),          e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3, T(2.0) * (e2 * e3 - e0 * e1),
          T(2.0) * (e1 * e3 - e0 * e2),          T(2.0) * (e2 * e3 + e0 * e1), e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3};
}

}  // namespace heliadapt::model
