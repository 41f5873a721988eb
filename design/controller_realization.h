#pragma once
// Continuous-time realizations of the designed controllers, for loop analysis (margins.h).
//
// Every law of adapt/ is, with the command set to zero and the parameters frozen, a linear
// time-invariant map from the signals it reads to the plant inputs, in deviations from the trim
// and with the project's sign (positive feedback as written):
//   u = K(s) y_m.
// Per gain-file kind (design.h, gain_file.h; the laws of adapt/pole_placement.h and
// adapt/full_state.h):
//   lq                 u = Q K x                              (eq. 44, r_m = 0, d_hat = 0)
//   dynamic_inversion  u = K_x x + K_i eta,  eta' = -C_t x    (r = 0)
//   bezout, fixed_pp   z = T y (eq. 32), the controller of eq. 22 from z to v with r = 0
//                      (RealizeBezoutController, the realization the Bezout verification
//                      closes), then u = W_c(s) v (eq. 29; W_c = diag(1/(s + a)^k_i))
// so K(s) = W_c(s) K_22(s) T for the pole placement. The full-state laws read the design
// states x, the pole placement reads the model's outputs y.
//
// The plant of the loop is the linear model at the design point, from u to the signals the
// controller reads (y = C x + D u, or x itself). Signals the controller does not read (a zero
// column of K(s)'s input matrices, e.g. an output with a zero column of T) are dropped from
// both: their loop is identically zero and adds nothing to any margin.

#include <string>

#include <nlohmann/json.hpp>

#include "design/gain_file.h"
#include "linearize/linear_model.h"

namespace heliadapt::design {

/// A plant and its controller, closed as u = K(s) y_m (no sign change at the summing point).
struct DesignedLoop {
  /// From the plant inputs to the measured signals y_m: the model with C, D restricted to the
  /// outputs the controller reads (or C = I over the states it reads, D = 0).
  linearize::LinearModel plant;
  /// K(s) from y_m (inputs, named as plant.outputs) to the plant inputs (outputs, named as
  /// plant.inputs); states named by their role (filter, integrator, precompensator).
  linearize::LinearModel controller;
  bool reads_states = false;  ///< lq, dynamic_inversion: y_m are design states
};

/// The loop of a gain-file point on `model` (the linear model the point was designed for:
/// same state and input names, in the same order). `kind` is GainFile::kind, `controller` the
/// file's kind-specific scalars (GainFile::controller: nu, r_q, precompensator for bezout and
/// fixed_pp; unused otherwise). Throws InputError(file_label, 0, key, problem) for a missing or
/// mis-sized matrix or scalar, or names that do not match the model.
DesignedLoop RealizeDesignedLoop(const linearize::LinearModel& model, const std::string& kind,
                                 const nlohmann::json& controller, const GainPoint& point,
                                 const std::string& file_label = "gain point");

}  // namespace heliadapt::design
