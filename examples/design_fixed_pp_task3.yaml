# Paper task 3 (sec. IV.D): fixed pole-placement baseline (eq. 22, parameters frozen) at a 7.5 ft/s climb
# (the middle of the 5-10 ft/s steps) with the throttle held: 4 inputs (U_rcyc, U_pcyc, U_ped,
# U_col) and 4 outputs; the postcompensator uses measured outputs only (a1, b1, a1_fb, b1_fb and
# lambda_f are not measured).
# DEVIATION from the paper: servos: false. With the servo dynamics (24 states, relative degree 4)
# the exact design has |Theta| ~ 1e8 and follows W_m only at a 100 kHz controller rate
# (examples/design_bezout_task3_servos.yaml, docs/design.md "Tasks 3 and 4"); this design is
# on the rigid-body + flapping model.
# Throttle 0.7, not 0.6: at 0.6 the +20 % mass plant has no 7.5 ft/s climb trim (w_dot residual
# 6.7e-3 m/s^2, engine power short), so the uncertainty box could not be checked.
# Interactor case: interactor of T W_p not diagonal (column relative degrees
# 2 2 1 1), W_c = diag(1, 1, 1/(s+1), 1/(s+1)) makes every row relative degree 2 with L
# nonsingular: diagonal H_p after W_c. nu = 5 (observability index 4; m nu = 20 > n = 16).
# Run: heliadapt design --config examples/design_fixed_pp_task3.yaml --out out/design_fixed_pp_task3
model: {params: xcell60, servos: false}
trim:
  maneuver:
    kind: straight
    climb: {value: 7.5, unit: ft/s}
    rotor: throttle_held
    throttle: 0.7
linearize:
  reduce:
    subset:
      states: [phi, theta, psi, u, v, w, p, q, r, Omega, a1, b1, a1_fb, b1_fb]
      inputs: [U_rcyc, U_pcyc, U_ped, U_col]
    minimal: {mode: check, tol: 1.0e-10}
mfd:
  postcompensator:                      # z = T y (eq. 32), measured outputs only
    - {name: z_roll, terms: {p: 1.0, phi: 1.0, v: 0.1}}
    - {name: z_pitch, terms: {q: 1.0, theta: 1.0, u: -0.1}}
    - {name: z_yaw, terms: {r: 1.0, psi: 1.0}}
    - w
  uncertainty_box: {m_e: 0.2}           # the simulated plant has mass x 1.2
design:
  kind: fixed_pp
  gain_file: gains_fixed_pp_task3.json
  bezout:
    nu: 5
    # r_q roots 3 apart: each is an 8-fold closed-loop pole, and closer clusters mix
    filter_poles: [-5.0, -8.0, -11.0, -14.0]
    reference_model: hermite
    hermite_poles: [-1.5, -2.0]          # roots of pi_i (rho_i = 2)
