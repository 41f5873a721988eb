# Seed 002 (Hsu's tutorial, section 9.4.1): the first-order plant K_p / (s + 1) behind a lightly
# damped actuator w_n^2 / (s^2 + 2 zeta w_n s + w_n^2), w_n = 240 rad/s, zeta = 0.025, which the
# design does not know (the design model is the plant with the actuator residualized: y' = -y + u).
# VS-MRAC's relay excites the resonance; smooth sliding control (SSC: the averaging filter
# 1/(tau s + 1), tau = 0.02 s, between the relay and the plant) alleviates the chattering.
# Chosen, as the seed does not give them: K_p = 1, reference model 2 / (s + 2),
# r = sin t + 0.5 sin 3t, bounds 0.5 |theta*| + 0.1, delta 0.2, 10 kHz.
# Run: heliadapt compare --config examples/smooth_sliding_resonant_actuator.yaml --out out/ssc
model:
  linear:
    A: [[-1, 1, 0], [0, 0, 1], [0, -57600, -12]]
    B: [[0], [0], [57600]]
    C: [[1, 0, 0]]
    states: [{name: y, unit: "1"}, {name: a, unit: "1"}, {name: a_dot, unit: 1/s}]
    inputs: [{name: c, unit: "1"}]
operating_point:
  input: {c: 0.0}
linearize:
  reduce: {position: keep, residualize: [a, a_dot], minimal: {mode: off}}
  outputs: [y]
simulation:
  plant_step: 0.0001
  controller_rate: 10000
  trace_interval: 0.001
scenario:
  name: smooth_sliding_resonant_actuator
  description: "First-order plant behind a resonant actuator: VS-MRAC against SSC (seed 002 9.4.1)."
  duration: 10
  commands:
    y:
      sine: [{amplitude: 1.0, period_s: 6.283185307179586}, {amplitude: 0.5, period_s: 2.0943951023931953}]
  phases:
    - {name: settled, start: 5, end: 10}
  plots:
    - {y: y, title: "y against the command"}
  claims:
    - {text: "SSC follows its reference model closer than the relay VS-MRAC", metric: rms_model_error,
       output: y, phase: settled, controller: ssc, baseline: vs_mrac, paper: "seed 002 9.2-9.4: chattering alleviated"}
controllers:
  vs_mrac:
    reference: [{first_order: 2}]
    adaptation: {delta: 0.2, bound_scale: 0.5, bound_offset: 0.1}
  ssc:
    type: smooth_sliding
    reference: [{first_order: 2}]
    adaptation: {delta: 0.2, bound_scale: 0.5, bound_offset: 0.1, averaging_time_constant: 0.02}
