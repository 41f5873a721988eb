# LQ baseline of paper task 1 (IV.A): full-state LQ on the longitudinal model at 28 ft/s,
# exported for the full-state adaptive controller of eqs. 44-47 (K, Q, A_m, B_m, N_r).
# Run: heliadapt design --config examples/design_lq_forward.yaml --out out/design_lq_forward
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
  kind: lq
  gain_file: gains_lq_forward.json
  mat_file: gains_lq_forward.mat     # optional MATLAB copy (design/mat_export.h)
  lq:
    state_weights: {default: 1.0, u: 10.0, w: 10.0}   # Q_lq diagonal, by state name
    input_weights: {default: 10.0}                     # R_lq diagonal, by input name
    tracked_outputs: [u, w, Omega]                     # prefilter N_r for these commands
