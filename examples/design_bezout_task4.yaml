# Paper task 4 (sec. IV.E): coordinated turn at 5 ft/s and 2.5 deg/s, Bezout pole placement
# (eq. 43), 5 inputs and 5 outputs; the postcompensator blends attitude and velocity into the
# rate outputs as at hover, measured outputs only.
# DEVIATION from the paper: servos: false. With the servo dynamics the exact design does not
# follow W_m at a 1 kHz controller rate (docs/design.md, "Tasks 3 and 4"); this design is on
# the rigid-body + flapping model (14 states).
# Interactor case: interactor of T W_p not diagonal; W_c = diag(1, 1, 1/(s+1),
# 1/(s+1), 1/(s+1)) makes every row relative degree 2 with L nonsingular: diagonal H_p after W_c.
# Run: heliadapt design --config examples/design_bezout_task4.yaml --out out/design_bezout_task4
model: {params: xcell60, servos: false}
trim:
  maneuver:
    kind: turn
    speed: {value: 5, unit: ft/s}
    turn_rate: {value: 2.5, unit: deg/s}
linearize:
  reduce:
    minimal: {mode: check, tol: 1.0e-10}
mfd:
  postcompensator:                      # z = T y (eq. 32), measured outputs only
    - {name: z_roll, terms: {p: 1.0, phi: 1.0, v: 0.1}}
    - {name: z_pitch, terms: {q: 1.0, theta: 1.0, u: -0.1}}
    - {name: z_yaw, terms: {r: 1.0, psi: 1.0}}
    - w
    - Omega
  uncertainty_box: {m_e: 0.2}           # the simulated plant has mass x 1.2
design:
  kind: bezout
  gain_file: gains_bezout_task4.json
  bezout:
    nu: 5
    # r_q roots 3 apart: each is a 10-fold closed-loop pole, and closer clusters mix
    filter_poles: [-5.0, -8.0, -11.0, -14.0]
    reference_model: hermite
    hermite_poles: [-1.5, -2.0]          # roots of pi_i (rho_i = 2)
