# Dynamic inversion with integral action (paper IV.A, task 1 baseline) on the longitudinal
# model at 28 ft/s: u, w and Omega tracked with zero steady-state error.
# Each output needs relative degree + 1 poles (the extra one is the integrator's); u is
# controlled through theta (an outer loop), whose inner loop takes relative degree poles.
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
    # u through the pitch attitude in two time scales (docs/design.md): theta inverted at
    # degree 3 (pitch cyclic -> flapping -> q -> theta) with 3 poles and no integrator, and a
    # PI on u (the integrator of u) placing 2 outer poles on the slow model of that loop.
    # Inverting u itself at degree 4 instead leaves the poles far from the requested ones
    # (pole error 3.7, slowest pole -0.048 1/s).
    outer_loops:
      u: {through: theta, poles: [-0.7, -1.0]}
    relative_degrees: {u: 3}   # of theta, the inverted row
    poles:
      u: [-10, -12, -14]       # theta's inner loop
      w: [-1.0, -1.5]
      Omega: [-2.0, -2.5]
