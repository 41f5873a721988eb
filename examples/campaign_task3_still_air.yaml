# A Monte Carlo campaign on paper task 3 (examples/task3_vertical_steps_20pct.yaml, with the
# simulated plant at the nominal mass): the paper rests its claims on two mass cases (+2 %,
# +20 %); this flies the adaptive and the fixed pole placement over draws of mass (+-20 %),
# the three inertias (+-20 %, one shared draw), the servo bandwidth (log-uniform 0.8-1.25 x),
# an input delay (0-5 ms), gyro-grade sensor noise scaled 0-2 x, and the climb-rate start
# (normal, 0.3 m/s); at the paper's dispersion (scale 1) and twice it (scale 2); in still air
# (examples/campaign_task3.yaml adds Dryden turbulence).
# Run: heliadapt campaign --config examples/campaign_task3_still_air.yaml --samples 200 --out out/campaign_task3_still_air
#      heliadapt compare --config examples/campaign_task3_still_air.yaml --sample 7 --seed 1   (replays draw 7)
model: {params: xcell60, servos: false}
plant:
  params: xcell60
  servos: true                          # the full model: second-order servos (38.2 rad/s) on every input
  rate_limits: true                     # nominal mass: the campaign disperses it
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
simulation:
  plant_step: 0.001
  controller_rate: 1000                 # the servo lead needs it (at 100 Hz its 400 rad/s pole is past Nyquist)
  trace_interval: 0.05
  # gyro-grade noise (examples/task3_vertical_steps_20pct_noise.yaml), scaled by each draw
  noise: {seed: 1, std: {p: 0.003, q: 0.003, r: 0.003, e1: 0.0005, e2: 0.0005, e3: 0.0005, u: 0.01, v: 0.01, w: 0.01}}
scenario:
  name: campaign_task3_still_air
  description: >-
    Paper task 3 over the uncertainty the paper's +-20 % implies: mass and inertias, servo
    bandwidth, input delay and sensor noise dispersed; each draw flies the adaptive and the
    fixed pole placement (designed once, at the nominal model).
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
campaign:
  parameters:
    - {name: m_e, distribution: uniform, low: 0.8, high: 1.2}
    - {names: [Ixx, Iyy, Izz], distribution: uniform, low: 0.8, high: 1.2}
    - {name: servo_omega_n, distribution: log_uniform, low: 0.8, high: 1.25}
  input_delay: {distribution: uniform, low: 0.0, high: 0.005}
  noise_scale: {distribution: uniform, low: 0.0, high: 2.0}
  initial_state: {w: {distribution: normal, mean: 0.0, std: 0.3}}
  scales: [1.0, 2.0]
  worst: 5
