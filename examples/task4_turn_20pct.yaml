# Paper task 4 (sec. IV.E, figs. 11-12): coordinated turn at 5 ft/s, the turn rate switching
# between 2.5 and 5 deg/s (15 s each, one 30 s cycle), mass +20 %, 5 inputs and 5 outputs,
# measured outputs only; adaptation stopped after the second cycle. The horizontal position
# error of each controller is measured against the nominal path: the fixed pole placement flown
# on the design model (no mass error), per 30 s cycle (paper: fixed 6.5 ft, adaptive < 3 ft in
# the first cycle and about 2 ft in the second).
# The yaw channel z_yaw = r + psi is commanded as the turn's heading ramp plus its rate:
# z_yaw(t) = psi_dot_c + psi_c(t), in deg (+ deg/s); the other outputs are held at the
# 2.5 deg/s trim (the bank for 5 deg/s at 5 ft/s differs by 0.4 deg).
# The simulated plant is the full model with the servos (and their rate limits); the design
# model leaves them out and the controllers compensate them with a servo lead.
# DEVIATIONS from the paper: the design is made without the servo dynamics (docs/design.md
# "Tasks 3 and 4"), hence the servo lead; nu = 5 (250 parameters; the paper has 200 with nu = 4).
# Run: heliadapt compare --config examples/task4_turn_20pct.yaml --out out/task4
model: {params: xcell60, servos: false}
plant:
  params: xcell60
  servos: true                          # the full model: second-order servos (38.2 rad/s) on every input
  rate_limits: true
  perturb: {m_e: {scale: 1.2}}
trim:
  maneuver:
    kind: turn
    speed: {value: 5, unit: ft/s}
    turn_rate: {value: 2.5, unit: deg/s}
    altitude: {value: 1000, unit: m}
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
simulation:
  plant_step: 0.001
  controller_rate: 1000                 # the turn's 1 kHz check (design test) shows the sampling error at 100 Hz
  trace_interval: 0.05
scenario:
  name: task4_turn_20pct
  description: >-
    Paper task 4: coordinated turn at 5 ft/s, 2.5 <-> 5 deg/s every 15 s, +20 % mass,
    adaptation stopped at 60 s, position error against the nominal path per 30 s cycle.
  duration: 120
  adaptation_stop: 60
  commands:
    z_yaw:
      unit: deg
      initial: 2.5
      steps: [[15.0, 42.5], [30.0, 115.0], [45.0, 155.0], [60.0, 227.5], [75.0, 267.5], [90.0, 340.0], [105.0, 380.0]]
      ramps: [[0.0, 15.0, 40.0], [15.0, 30.0, 117.5], [30.0, 45.0, 152.5], [45.0, 60.0, 230.0], [60.0, 75.0, 265.0], [75.0, 90.0, 342.5], [90.0, 105.0, 377.5], [105.0, 120.0, 455.0]]
  cycles: {period: 30, start: 0}
  position_reference: fixed_pp
  # The paper's "displacement from the nominal designed model" read a second way: each
  # controller against itself flown on the design model (what the mass error alone displaces).
  position_self_reference: true
  plots:
    - {x: y, y: x, unit: ft, window: [0, 30], title: "first cycle: X_g vs Y_g (ft)"}
    - {x: y, y: x, unit: ft, window: [60, 90], title: "after the stop: X_g vs Y_g (ft)"}
  claims:
    - {text: "position error against the nominal path, first cycle", metric: position_error, phase: cycle 1,
       controller: adaptive, baseline: fixed_pp, paper: "fixed 6.5 ft, adaptive < 3 ft"}
    - {text: "position error against the nominal path, second cycle", metric: position_error, phase: cycle 2,
       controller: adaptive, baseline: fixed_pp, paper: "adaptive about 2 ft"}
    - {text: "position error after adaptation stopped (third cycle)", metric: position_error, phase: cycle 3,
       controller: adaptive, baseline: fixed_pp, paper: "learned values keep performing"}
    - {text: "displacement by the mass error (each against itself on the design model), first cycle",
       metric: position_error_self, phase: cycle 1, controller: adaptive, baseline: fixed_pp,
       paper: "fixed 6.5 ft, adaptive < 3 ft"}
    - {text: "displacement by the mass error, second cycle", metric: position_error_self, phase: cycle 2,
       controller: adaptive, baseline: fixed_pp, paper: "adaptive about 2 ft"}
    - {text: "displacement by the mass error after adaptation stopped (third cycle)", metric: position_error_self,
       phase: cycle 3, controller: adaptive, baseline: fixed_pp, paper: "learned values keep performing"}
margins:
  # The linear margins of every design are computed by default; these fly the nonlinear plant
  # again with an extra input delay and an input gain until it diverges (scenario/time_margins.h).
  time_domain: {max_delay: 0.1}
controllers:
  adaptive:
    design: &bezout_task4
      kind: bezout
      bezout:
        nu: 5
        # r_q roots 3 apart: each is a 10-fold closed-loop pole, and closer clusters mix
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
    # 400^2 / (s + 400)^2 (sim/servo_compensation.h), as in task 3. This design also runs
    # without it (position errors within 2 %); kept so both tasks fly the same structure.
    servo_compensation: &servo_lead {pole: 400}
  fixed_pp:
    design: *bezout_task4
    servo_compensation: *servo_lead
