# Seed 003 (Hsu's tutorial on variable-structure MRAC), section 4.4.2, Hsu and Costa's case 3,
# in its linear part: x1_dot = x2, x2_dot = x1 - 2 x2 + u (sin x linearized), y = 6 x1 + x2,
# i.e. G(s) = (s + 6) / (s^2 + 2 s - 1), open-loop unstable, relative degree 1; reference model
# y_m_dot = -2 y_m + r; r a +-6 square wave of period 2 s. VS-MRAC (delta 10, Hsu's u_nom = 0,
# bounds theta_bar = 2 |theta*| + 1 of the design) against the conventional MRAC on the same
# regressor (the integral law, gamma 10, without projection). Flown on the plant with the parasitic pole epsilon = 0.02 s (relative degree 2: no ideal sliding).
# Not modelled here, unlike the seed: the time-varying a(t), the disturbance d(t) and x1(0) = 1
# (tests/adapt/sliding_mrac_test.cc flies the nonlinear plant with them).
# Seed 003's figures: VS-MRAC reaches e = 0 in finite time and tracks exactly; with the parasitic
# pole it chatters with a small residual; the integral MRAC's transient is slower.
# Run: heliadapt compare --config examples/vs_mrac_hsu_parasitic.yaml --out out/vs_mrac_hsu_parasitic
# The plant with the parasitic pole, epsilon z_dot = 6 x1 + x2 - z, y = z (epsilon = 0.02 s),
# and the design model the law is built on, that pole residualized (z = 6 x1 + x2: the plant of
# examples/vs_mrac_hsu_ideal.yaml).
model:
  linear:
    A: [[0, 1, 0], [1, -2, 0], [300, 50, -50]]
    B: [[0], [1], [0]]
    C: [[0, 0, 1]]
    states: [{name: x1, unit: "1"}, {name: x2, unit: "1"}, {name: y, unit: "1"}]
    inputs: [{name: u, unit: "1"}]
operating_point:
  input: {u: 0.0}
linearize:
  reduce: {position: keep, residualize: [y], minimal: {mode: off}}
  outputs: [{name: y, terms: {x1: 6, x2: 1}}]   # z at its quasi-steady value
simulation:
  plant_step: 0.0001
  controller_rate: 10000
  trace_interval: 0.001
scenario:
  name: vs_mrac_hsu_parasitic
  description: "Hsu and Costa's case 3 (linear part), VS-MRAC against integral MRAC, parasitic."
  duration: 4
  commands:
    y: {initial: 6, steps: [[1, -6], [2, 6], [3, -6]]}
  plots:
    - {y: y, title: "y against the command"}
  claims:
    - {text: "VS-MRAC follows its reference model closer than the integral MRAC", metric: rms_model_error,
       output: y, controller: vs_mrac, baseline: integral_mrac, paper: "seed 003 4.4.2: finite-time sliding"}
controllers:
  vs_mrac:
    reference: [{num: [1], den: [1, 2]}]
    adaptation: {nominal: zero, delta: 10, bound_scale: 2, bound_offset: 1, filter_pole: 1}
  integral_mrac:
    type: b_mrac
    reference: [{num: [1], den: [1, 2]}]
    adaptation: {gamma: 10, M_theta: 1.0e9}
