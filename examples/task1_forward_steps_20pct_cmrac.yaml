# Paper task 1 (sec. IV.B, figs. 3-4) with the composite MRAC option of seed 004 (Lavretsky's
# CMRAC: the prediction-error terms from the filtered regressor, gamma_c 4, lambda_f 10 as seed
# 004 uses them) next to the plain full-state adaptive law, LQ and dynamic inversion: steps in
# forward speed between 28 and 40 ft/s on the longitudinal helicopter, simulated with mass and Iyy
# 20 % above the design model; adaptation stops at 320 s.
# Run: heliadapt compare --config examples/task1_forward_steps_20pct_cmrac.yaml --out out/task1_cmrac
model: {params: xcell60}
plant:
  params: xcell60
  perturb: {m_e: {scale: 1.2}, Iyy: {scale: 1.2}}
trim:
  maneuver:
    kind: straight
    forward: {value: 28, unit: ft/s}
    altitude: {value: 1000, unit: m}   # out of ground effect
linearize:
  reduce:
    subset: longitudinal
    minimal: {mode: check, tol: 1.0e-10}
  outputs: [u, w, q, theta, Omega]
simulation:
  plant_step: 0.001
  controller_rate: 100
  trace_interval: 0.05
  measure: all_states
  hold_states: [v, p, r, b1, b1_fb]   # longitudinal dynamics only (paper tasks 1-2)
scenario:
  name: task1_forward_steps_20pct_cmrac
  description: >-
    Paper task 1: forward-speed steps 28 <-> 40 ft/s every 60 s, +20 % mass and Iyy,
    adaptation stopped at 320 s.
  duration: 500
  adaptation_stop: 320
  commands:
    u: {unit: ft/s, initial: 28, steps: [[20, 40], [80, 28], [140, 40], [200, 28], [260, 40], [320, 28], [380, 40], [440, 28]]}
  phases:
    - {name: first_steps, start: 0, end: 140}
    - {name: adapting, start: 0, end: 320}
    - {name: after_stop, start: 320, end: 500}
  plots:
    - {y: u, unit: ft/s}
    - {y: a1, unit: deg, window: [0, 180]}
  claims:
    - {text: "steady-state bias reduced against LQ (paper: by up to 95 %)", metric: steady_state_error, output: u,
       phase: after_stop, controller: full_state_adaptive, baseline: lq, paper: "up to 95 %"}
    - {text: "steady-state bias reduced against LQ while adapting", metric: steady_state_error, output: u,
       phase: adapting, controller: full_state_adaptive, baseline: lq, paper: "up to 95 %"}
    - {text: "smaller overshoot than DI with integrators after the first steps (paper: DI up to 10 %)", metric: overshoot,
       output: u, phase: after_stop, controller: full_state_adaptive, baseline: di, paper: "DI 10 %, adaptive none"}
    - {text: "shorter settling than DI with integrators (paper: DI > 40 s)", metric: settling_time, output: u,
       phase: after_stop, controller: full_state_adaptive, baseline: di, paper: "DI > 40 s"}
    - {text: "the composite terms lower the forward-speed error while adapting", metric: rms_error, output: u,
       phase: adapting, controller: full_state_cmrac, baseline: full_state_adaptive, paper: "seed 004: CMRAC's errors smaller than MRAC's"}
controllers:
  lq:
    design:
      kind: lq
      lq:
        # Bryson's rule: 1 / (acceptable excursion)^2 per state and input (SI units)
        state_weights: {u: 1.0, w: 1.0, q: 4.0, theta: 25.0, Omega: 0.01, a1: 1.0, a1_fb: 1.0}
        input_weights: {U_pcyc: 400.0, U_col: 400.0, U_thr: 25.0}
        tracked_outputs: [u, w, Omega]
  full_state_adaptive:
    design:
      kind: lq
      lq:
        # Bryson's rule: 1 / (acceptable excursion)^2 per state and input (SI units)
        state_weights: {u: 1.0, w: 1.0, q: 4.0, theta: 25.0, Omega: 0.01, a1: 1.0, a1_fb: 1.0}
        input_weights: {U_pcyc: 400.0, U_col: 400.0, U_thr: 25.0}
        tracked_outputs: [u, w, Omega]
    adaptation: {gamma_K: 0.001, gamma_d: 0.01}
  full_state_cmrac:
    type: full_state_adaptive
    design:
      kind: lq
      lq:
        # Bryson's rule: 1 / (acceptable excursion)^2 per state and input (SI units)
        state_weights: {u: 1.0, w: 1.0, q: 4.0, theta: 25.0, Omega: 0.01, a1: 1.0, a1_fb: 1.0}
        input_weights: {U_pcyc: 400.0, U_col: 400.0, U_thr: 25.0}
        tracked_outputs: [u, w, Omega]
    adaptation: {gamma_K: 0.001, gamma_d: 0.01, composite: true, gamma_c: 4, lambda_f: 10}
  di:
    design:
      kind: dynamic_inversion
      dynamic_inversion:
        tracked_outputs: [u, w, Omega]
        # u through the pitch attitude (the classical helicopter speed loop, in two time
        # scales): theta is inverted at degree 3 (pitch cyclic -> flapping -> q -> theta; the
        # collective's direct pitching moment, degree 2, is neglected) with poles a decade
        # faster than the outer PI on u, whose poles are at the LQ design's slowest closed-loop
        # poles (-0.73, |-1.13 +- 0.84i| = 1.4). Inverting u itself (degree 4 through theta)
        # has unstable internal dynamics at circle point 7; see docs/design.md.
        outer_loops:
          u: {through: theta, poles: [-0.7, -1.0]}
        relative_degrees: {u: 3}
        poles:
          u: [-10, -12, -14]
          w: [-1.0, -1.5]
          Omega: [-2.0, -2.5]
