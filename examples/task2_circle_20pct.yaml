# Paper task 2 (sec. IV.C, figs. 7-8): "jump over hurdles", a circle in the U_g-W_g plane
# (forward speed 34 +- 6 ft/s, vertical speed +- 6 ft/s, one cycle per 60 s), with a
# 12-point gain schedule around the circle for every controller (adapt/scheduled.h: the two
# neighbouring points' controllers blended by the commanded velocity), longitudinal
# helicopter (lateral-directional states held at trim), mass and Iyy +20 %. Body-axis u and w
# are tracked (at these pitch attitudes they differ from the ground-axis U_g, W_g by < 2 %).
# Metrics per cycle; the paper compares the first and the eighth cycle.
# Run: heliadapt compare --config examples/task2_circle_20pct.yaml --out out/task2_20pct
model: {params: xcell60}
plant:
  params: xcell60
  perturb: {m_e: {scale: 1.2}, Iyy: {scale: 1.2}}
trim:
  schedule:
    circle:
      center_forward: {value: 34, unit: ft/s}
      center_climb: 0
      radius: {value: 6, unit: ft/s}
      count: 12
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
  name: task2_circle_20pct
  description: >-
    Paper task 2: a circle in the U_g-W_g plane (34 +- 6 ft/s forward, +- 6 ft/s vertical,
    60 s per cycle), 12-point gain schedule, +20 % mass and Iyy, adaptation stopped after
    the eighth cycle.
  duration: 600
  adaptation_stop: 480
  commands:
    u: {unit: ft/s, initial: 34, sine: {amplitude: 6, period_s: 60, phase_deg: 90}}
    w: {unit: ft/s, initial: 0, sine: {amplitude: -6, period_s: 60, phase_deg: 0}}
  cycles: {period: 60, start: 0}
  plots:
    - {x: u, y: w, unit: ft/s, window: [0, 60], title: "first cycle: w vs u"}
    - {x: u, y: w, unit: ft/s, window: [420, 480], title: "eighth cycle: w vs u"}
  claims:
    - {text: "smaller tracking error than DI in the first cycle", metric: rms_error, output: u, phase: cycle 1,
       controller: full_state_adaptive, baseline: di, paper: "smaller transients"}
    - {text: "smaller tracking error than DI in the eighth cycle (u)", metric: rms_error, output: u, phase: cycle 8,
       controller: full_state_adaptive, baseline: di, paper: "even smaller tracking error"}
    - {text: "smaller tracking error than DI in the eighth cycle (w)", metric: rms_error, output: w, phase: cycle 8,
       controller: full_state_adaptive, baseline: di, paper: "even smaller tracking error"}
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
