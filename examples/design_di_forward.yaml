# Dynamic inversion with integral action (paper IV.A, task 1 baseline) on the longitudinal
# model at 28 ft/s: u, w and Omega tracked with zero steady-state error.
# Each output needs relative degree + 1 poles (the extra one is the integrator's).
# Run: heliadapt design --config examples/design_di_forward.yaml --out out/design_di_forward
model: {params: xcell60}
trim:
  maneuver:
    kind: straight
    forward: {value: 28, unit: ft/s}
linearize:
  reduce:
    subset: longitudinal
    minimal: {mode: check, tol: 1.0e-10}
  outputs: [u, w, q, theta, Omega]
design:
  kind: dynamic_inversion
  gain_file: gains_di_forward.json
  dynamic_inversion:
    tracked_outputs: [u, w, Omega]
    # u through the pitch attitude (relative degree 4): at its structural degree 1 only the
    # collective's thrust tilt reaches u_dot and L is singular (docs/design.md).
    # The neglected direct path moves the closed-loop poles (measured: pole error 3.7, slowest
    # pole -0.048 1/s); the design reports them rather than the requested ones.
    relative_degrees: {u: 4}
    poles:
      u: [-0.8, -1.0, -1.2, -1.4, -1.6]
      w: [-1.0, -1.5]
      Omega: [-2.0, -2.5]
