#pragma once
// Internal to the trim module: where the trim quantities sit in a plant's vectors, found by
// name so that any Plant works (the helicopter and quadrotor name their signals differently).

#include <array>
#include <string>
#include <vector>

#include "heli_model/attitude.h"
#include "heli_model/plant.h"
#include "trim/trim.h"

namespace heliadapt::trim::internal {

/// Indices (or -1) of the named quantities the maneuver kinds need.
struct PlantRoles {
  std::array<int, 4> quaternion{-1, -1, -1, -1};  ///< e0 (scalar), e1, e2, e3
  std::array<int, 3> body_velocity{-1, -1, -1};   ///< u, v, w (m/s)
  std::array<int, 3> body_rates{-1, -1, -1};      ///< p, q, r (rad/s)
  std::array<int, 3> position{-1, -1, -1};        ///< x, y, z NED (m)
  int rotor_speed = -1;                           ///< Omega (helicopter)
  int fuel = -1;                                  ///< lambda_f (slow parameter)
  int throttle_input = -1;                        ///< U_thr
  /// A rigid body (quaternion and body rates). Without one (a linear plant) only the general
  /// maneuver applies: the Euler variables are held at zero and their rows are not residuals.
  bool rigid_body() const { return quaternion[0] >= 0; }
};

/// Finds the roles by name; throws InputError for a quaternion without body rates.
PlantRoles FindRoles(const model::Plant& plant);
/// Throws InputError unless the plant is a rigid body (the hover, straight and turn kinds).
void RequireRigidBody(const PlantRoles& roles, const model::Plant& plant);

/// Where each maneuver variable / row lives in the plant vectors.
struct VariableSlot {
  enum Kind { kEuler, kState, kInput } kind;
  int index;  ///< Euler component 0..2, state index or input index
};
struct Layout {
  PlantRoles roles;
  std::vector<VariableSlot> variables;  ///< parallel to Maneuver::variables
  std::vector<VariableSlot> rows;       ///< parallel to Maneuver::rows (kEuler or kState)
};
/// Resolves a maneuver's names against `plant`; aborts (invariant) on a mismatch.
Layout ResolveLayout(const model::Plant& plant, const Maneuver& maneuver);

/// Euler-angle rates from body rates (exact ZYX kinematics).
template <typename T>
void EulerRates(const T& phi, const T& theta, const T& p, const T& q, const T& r, T* rates) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T s = q * sin(phi) + r * cos(phi);
  rates[0] = p + s * tan(theta);
  rates[1] = q * cos(phi) - r * sin(phi);
  rates[2] = s / cos(theta);
}

/// Fills the plant state and input from all maneuver variables `values` (size
/// variables.size()), evaluates f and writes the constrained residual rows (value minus
/// command, times sqrt(weight) when `weighted`). x, u, xdot: plant-sized scratch.
template <typename T>
void EvaluateResidual(const model::Plant& plant, const Maneuver& maneuver, const Layout& layout,
                      const T* values, T* x, T* u, T* xdot, T* residual, bool weighted,
                      const std::vector<double>& sqrt_weights) {
  const T* euler = values;  // variables 0..2 are phi, theta, psi
  for (std::size_t i = 0; i < layout.variables.size(); ++i) {
    const VariableSlot& slot = layout.variables[i];
    if (slot.kind == VariableSlot::kState) x[slot.index] = values[i];
    if (slot.kind == VariableSlot::kInput) u[slot.index] = values[i];
  }
  T rates[3] = {T(0.0), T(0.0), T(0.0)};
  if (layout.roles.rigid_body()) {
    T e[4];
    model::EulerToQuaternion(euler[0], euler[1], euler[2], e);
    for (int k = 0; k < 4; ++k) x[layout.roles.quaternion[k]] = e[k];
  }
  plant.Derivatives(x, u, xdot);
  if (layout.roles.rigid_body()) {
    EulerRates(euler[0], euler[1], x[layout.roles.body_rates[0]], x[layout.roles.body_rates[1]],
               x[layout.roles.body_rates[2]], rates);
  }
  int out = 0;
  for (std::size_t i = 0; i < layout.rows.size(); ++i) {
    const ResidualRow& row = maneuver.rows[i];
    if (!row.constrained) continue;
    const VariableSlot& slot = layout.rows[i];
    const T value = slot.kind == VariableSlot::kEuler ? rates[slot.index] : xdot[slot.index];
    residual[out] = value - T(row.commanded);
    if (weighted) residual[out] *= T(sqrt_weights[out]);
    ++out;
  }
}

}  // namespace heliadapt::trim::internal
