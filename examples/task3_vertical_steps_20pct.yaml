# Paper task 3 (sec. IV.D, figs. 9-10): steps in vertical speed between 5 and 10 ft/s climb,
# mass +20 %, 4 inputs and 4 outputs with the throttle held, a1, b1, a1_fb, b1_fb, lambda_f not
# measured (the controllers see only the plant's measured outputs), adaptation stopped at 80 s;
# the augmented adaptive pole placement against the fixed pole placement of the same structure.
# The simulated plant is the full model with the servos (and their rate limits); the design
# model leaves them out and the controllers compensate them with a servo lead.
# DEVIATIONS from the paper: the Bezout design is made without the servo dynamics (with them the
# exact design needs a 100 kHz controller, docs/design.md "Tasks 3 and 4"), hence the servo lead;
# nu = 5 (160 parameters) instead of the paper's nu = 3 (96): our linear model has 16 states,
# and m nu >= n.
# Run: heliadapt compare --config examples/task3_vertical_steps_20pct.yaml --out out/task3
model: {params: xcell60, servos: false}
plant:
  params: xcell60
  servos: true                          # the full model: second-order servos (38.2 rad/s) on every input
  rate_limits: true
  perturb: {m_e: {scale: 1.2}}
trim:
  maneuver:
    kind: straight
    climb: {value: 7.5, unit: ft/s}
    rotor: throttle_held
    throttle: 0.7
    altitude: {value: 1000, unit: m}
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
simulation:
  plant_step: 0.001
  controller_rate: 1000                 # the servo lead needs it (at 100 Hz its 400 rad/s pole is past Nyquist)
  trace_interval: 0.05
scenario:
  name: task3_vertical_steps_20pct
  description: >-
    Paper task 3: vertical-speed steps 5 <-> 10 ft/s climb every 20 s from the 7.5 ft/s climb
    trim, +20 % mass, throttle held, partial state, adaptation stopped at 80 s.
  duration: 120
  adaptation_stop: 80
  commands:
    w: {unit: ft/s, initial: -7.5, steps: [[10, -10], [30, -5], [50, -10], [70, -5], [90, -10], [110, -5]]}
  phases:
    - {name: adapting, start: 0, end: 80}
    - {name: after_stop, start: 80, end: 120}
  plots:
    - {y: u, title: "u: forward speed held (paper fig. 10)"}
  claims:
    - {text: "adaptive outperforms the fixed pole placement in w (rms error, after the stop)", metric: rms_error,
       output: w, phase: after_stop, controller: adaptive, baseline: fixed_pp, paper: "fig. 9: adaptive better, learned"}
    - {text: "steady-state bias in w removed (after the stop)", metric: steady_state_error, output: w,
       phase: after_stop, controller: adaptive, baseline: fixed_pp, paper: "fig. 9"}
margins:
  # The linear margins of every design are computed by default; these fly the nonlinear plant
  # again with an extra input delay and an input gain until it diverges (scenario/time_margins.h).
  time_domain: {max_delay: 0.1}
controllers:
  adaptive:
    design: &bezout_task3
      kind: bezout
      bezout:
        nu: 5
        # r_q roots 3 apart: each is an 8-fold closed-loop pole, and closer clusters mix
        filter_poles: [-5.0, -8.0, -11.0, -14.0]
        reference_model: hermite
        hermite_poles: [-1.5, -2.0]          # roots of pi_i (rho_i = 2)
    adaptation:
      gain: 1.0
      relative_degree: 2                # H_p has degree 2 after W_c: the W_a extension (eq. 37)
      w_a_pole: 1.0
      normalization: 1.0
      lyapunov_q0: balanced
    # The design model has no servos; a lead per input makes the plant's servos look like
    # 400^2 / (s + 400)^2 (sim/servo_compensation.h). Without it both controllers diverge
    # at 0.97 s; with the lead at 250 rad/s at 26 s; 300 rad/s and above run (docs/scenarios.md).
    servo_compensation: &servo_lead {pole: 400}
  fixed_pp:
    design: *bezout_task3
    servo_compensation: *servo_lead
