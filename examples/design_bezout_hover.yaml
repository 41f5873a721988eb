# Bezout pole placement at hover (paper eqs. 22-23, 43): the adaptive controller's initial
# parameters with W_m = H_p, on outputs that blend attitude and velocity into the rates (k = 1),
# which make every transmission zero stable. Solved with SPQR, verified on the closed-loop
# state space.
# Interactor case: the interactor of T W_p is not diagonal (degrees 1 1 1 2 2);
# W_c = diag(1, 1, 1/(s+1), 1/(s+1), 1/(s+1)) makes every row of T W_p W_c relative degree 2
# with L nonsingular (condition 109), so H_p = diag(1/pi_i) after W_c (docs/design.md).
# Run: heliadapt design --config examples/design_bezout_hover.yaml --out out/design_bezout_hover
model: {params: xcell60}
trim:
  maneuver:
    kind: hover
    psi: {value: 0, unit: deg}
linearize:
  reduce: {minimal: {mode: check, tol: 1.0e-10}}
mfd:
  postcompensator:                      # z = T y (eq. 32)
    - {name: z_p, terms: {p: 1.0, phi: 1.0, v: 0.1}}
    - {name: z_q, terms: {q: 1.0, theta: 1.0, u: -0.1}}
    - {name: z_r, terms: {r: 1.0, psi: 1.0}}
    - w
    - Omega
design:
  kind: bezout
  gain_file: gains_bezout_hover.json
  bezout:
    # nu = 5, one above the observability index (4) of T W_p W_c: with nu = 4 the equilibrated
    # Sylvester matrix is square in its rows (32 x 35) but its condition estimate is 3.6e10 and
    # the closed loop misses W_m by 8e-6; nu = 5 gives 7e-9 (measured, docs/design.md).
    nu: 5
    # Roots of r_q (first nu - 1 used), away from the transmission zeros (-0.999,
    # -0.50 +- 0.85i twice, -2.99 twice) so that no closed-loop pole cluster overlaps a zero.
    filter_poles: [-5.0, -6.0, -7.0, -8.0, -9.0, -10.0]
    reference_model: hermite                           # W_m = H_p = diag(1/pi_i(s))
    hermite_poles: [-1.5, -2.0, -2.5]                  # roots of pi_i (first rho_i = 2 used)
