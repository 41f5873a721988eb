# Paper task 3's design model as the paper states it: the 7.5 ft/s climb with the throttle held
# and the servo dynamics in the design (22 states + 2 of W_c, relative degree 4 in every row of
# T W_p W_c). nu = 6 (observability index 6, m nu = 24 = n: a unique solution).
# Solved by the state-space formulation of eq. 23 (design.bezout.formulation); the polynomial
# one gives the same controller to 1.9e-8 (tests/design/cli_test.cc). The solution is exact but
# not flyable: |C_2| ~ 1.2e8, K_0 ~ 4.5e-6, and the loop follows W_m only when sampled at
# 100 kHz (tests/design/closed_loop_gain_file_cli_test.cc; docs/design.md "With the servo
# dynamics"). The task-3 scenario therefore flies the servo-free design with a servo lead.
# The closed-loop eigenvalues of this very non-normal loop are themselves ill-conditioned
# (8-fold clusters at the roots of r_q): the pole check is relaxed to 1.0 (measured 0.28 relative)
# and the W_m check to 1e-3 (measured 9.0e-6).
# Run: heliadapt design --config examples/design_bezout_task3_servos.yaml --out out/design_bezout_task3_servos
model: {params: xcell60, servos: true}
trim:
  maneuver:
    kind: straight
    climb: {value: 7.5, unit: ft/s}
    rotor: throttle_held
    throttle: 0.7
linearize:
  reduce:
    subset:
      states: [phi, theta, psi, u, v, w, p, q, r, Omega, a1, b1, a1_fb, b1_fb,
               U_rcyc_servo, U_rcyc_servo_rate, U_pcyc_servo, U_pcyc_servo_rate,
               U_ped_servo, U_ped_servo_rate, U_col_servo, U_col_servo_rate]
      inputs: [U_rcyc, U_pcyc, U_ped, U_col]
    minimal: {mode: check, tol: 1.0e-10}
mfd:
  postcompensator:                      # z = T y (eq. 32), measured outputs only
    - {name: z_roll, terms: {p: 1.0, phi: 1.0, v: 0.1}}
    - {name: z_pitch, terms: {q: 1.0, theta: 1.0, u: -0.1}}
    - {name: z_yaw, terms: {r: 1.0, psi: 1.0}}
    - w
  uncertainty_box: {m_e: 0.2}
design:
  kind: bezout
  gain_file: gains_bezout_task3_servos.json
  bezout:
    nu: 6
    formulation: state_space
    filter_poles: [-5.0, -8.0, -11.0, -14.0, -17.0]
    reference_model: hermite
    hermite_poles: [-1.5, -2.0, -2.5, -3.0]   # roots of pi_i (rho_i = 4)
    max_pole_error: 1.0
    max_model_match_error: 1.0e-3
