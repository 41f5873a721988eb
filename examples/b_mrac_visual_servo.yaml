# Seed 003 (Hsu's tutorial), section 7.3: binary MRAC on the visual servo x_c_dot = K_p u, K_p the
# rotation by phi = 30 deg, designed with phi_n = 45 deg (the model below), reference model
# x_m_dot = -x_m + r (lambda = 1), r = [10 sin 3t, 10 sin 0.5t], x_c(0) = [5, 5], the passifying
# multiplier L from phi_n with D_0 = diag(5, 1), projection radius M_theta = 3 (> |theta*| =
# sqrt 2), regressor omega = r - x_c. B-MRAC at gamma 5, 20 and 100, its relay limit (UVC,
# gamma = infinity) and the conventional MRAC (gamma 5 without projection).
# Seed 003's figures: B-MRAC's parameters stay bounded by M_theta at every gamma (the
# conventional MRAC's need not), and the tracking approaches the relay limit's as gamma grows.
# Run: heliadapt compare --config examples/b_mrac_visual_servo.yaml --out out/b_mrac_visual_servo
model:
  linear:
    A: [[0, 0], [0, 0]]
    B: [[0.70710678118654752, -0.70710678118654752], [0.70710678118654752, 0.70710678118654752]]
    states: [{name: x1, unit: "1"}, {name: x2, unit: "1"}]
    inputs: [{name: u1, unit: "1"}, {name: u2, unit: "1"}]
plant:
  linear:
    A: [[0, 0], [0, 0]]
    B: [[0.86602540378443865, -0.5], [0.5, 0.86602540378443865]]
    states: [{name: x1, unit: "1"}, {name: x2, unit: "1"}]
    inputs: [{name: u1, unit: "1"}, {name: u2, unit: "1"}]
operating_point:
  state: {x1: 5.0, x2: 5.0}
  input: {u1: 0.0, u2: 0.0}
linearize:
  outputs: [x1, x2]
simulation:
  plant_step: 0.0001
  controller_rate: 10000
  trace_interval: 0.01
scenario:
  name: b_mrac_visual_servo
  description: "Visual servo (phi 30 deg, designed at 45 deg): B-MRAC, UVC and MRAC (seed 003 7.3)."
  duration: 10
  commands:
    x1: {sine: {amplitude: 10, period_s: 2.0943951023931955}}
    x2: {sine: {amplitude: 10, period_s: 12.566370614359172}}
  plots:
    - {y: x1, title: "x1 against the command"}
    - {y: x2, title: "x2 against the command"}
  claims:
    - {text: "B-MRAC at gamma 100 tracks its reference model closer than at gamma 5", metric: rms_model_error,
       output: x1, controller: b_mrac_100, baseline: b_mrac_5, paper: "seed 003 7.3: toward the relay limit as gamma grows"}
controllers:
  b_mrac_5:
    type: b_mrac
    reference: &servo_reference [{first_order: 1}, {first_order: 1}]
    adaptation: {gamma: 5, M_theta: 3, D0: [5, 1], regressor: command_minus_output}
  b_mrac_20:
    type: b_mrac
    reference: *servo_reference
    adaptation: {gamma: 20, M_theta: 3, D0: [5, 1], regressor: command_minus_output}
  b_mrac_100:
    type: b_mrac
    reference: *servo_reference
    adaptation: {gamma: 100, M_theta: 3, D0: [5, 1], regressor: command_minus_output}
  uvc:
    reference: *servo_reference
    adaptation: {M_theta: 3, D0: [5, 1], regressor: command_minus_output}
  mrac_gamma_5:
    type: b_mrac
    reference: *servo_reference
    adaptation: {gamma: 5, M_theta: 1.0e9, D0: [5, 1], regressor: command_minus_output}
