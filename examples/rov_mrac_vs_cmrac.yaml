# Seed 004 (Makavita et al., composite MRAC on the AMC underwater vehicle), section 5.1.1 and
# Table 4: the 6-DOF vehicle of Table 1 at rest, heading and depth each driven by its own law
# (heading on tau_r with the drag regressor r|r|, depth on tau_w with w|w| and a constant that
# learns the net buoyancy, Table 2's theta_5), MRAC against composite MRAC at learning rate 10.
# The paper's reference model (omega_n 0.3 rad/s, zeta 1) and CMRAC constants (gamma_c 4,
# lambda_f 10). Chosen, as the paper does not give them: zero initial gains, Q = I, a 30 deg
# heading step and a 1 m depth step held 200 s, then 0 deg and 0.5 m; the vehicle starts at the
# surface. "rms vs reference model" is the paper's error x - x_r; its Table 4 figures at rate 10
# are psi_e rms 0.1141 deg (MRAC) and 0.0067 deg (CMRAC), depth error rms 0.0100 m and 0.000087 m.
# Run: heliadapt compare --config examples/rov_mrac_vs_cmrac.yaml --out out/rov_mrac_vs_cmrac
model: {params: amc_rov}
operating_point:
  state: {depth: 0.0}        # at rest at the surface; not an equilibrium (the vehicle is buoyant)
  input: {tau_u: 0.0, tau_w: 0.0, tau_r: 0.0}
linearize:
  reduce: {position: keep, minimal: {mode: off}}
  # The quadratic drags x|x| have a second derivative that jumps at rest: central differences
  # are off by X_xx h / m there (1e-3 relative in sway); the exact Jacobian is the Jets'.
  jacobian_check: {tolerance: 1.0e-2}
simulation:
  plant_step: 0.001
  controller_rate: 1000
  trace_interval: 0.1
scenario:
  name: rov_mrac_vs_cmrac
  description: "AMC ROV heading and depth, MRAC against CMRAC at learning rate 10 (seed 004 Table 4)."
  duration: 400
  commands:
    psi: {unit: deg, initial: 30, steps: [[200, 0]]}
    depth: {unit: m, initial: 1.0, steps: [[200, 0.5]]}
  plots:
    - {y: psi, title: "heading psi against the command, deg"}
    - {y: depth, title: "depth against the command, m"}
  claims:
    - {text: "CMRAC tracks its reference model in depth better than MRAC", metric: rms_model_error,
       output: depth, controller: cmrac, baseline: mrac, paper: "Table 4, rate 10: 0.000087 m against 0.0100 m"}
    - {text: "CMRAC tracks its reference model in heading better than MRAC", metric: rms_model_error,
       output: psi, controller: cmrac, baseline: mrac, paper: "Table 4, rate 10: 0.0067 deg against 0.1141 deg"}
controllers:
  mrac:
    channels:
      heading:
        states: [psi, r]
        inputs: [tau_r]
        outputs: [psi]
        reference: &reference {omega_n: 0.3, zeta: 1.0}
        adaptation:
          learning_rate: 10
          initial_gains: zero
          use_trim_input: false
          regressor: [{kind: signed_square, state: r}]
      depth:
        states: [depth, w]
        inputs: [tau_w]
        outputs: [depth]
        reference: *reference
        adaptation:
          learning_rate: 10
          initial_gains: zero
          use_trim_input: false
          regressor: [{kind: signed_square, state: w}, {kind: constant}]
  cmrac:
    channels:
      heading:
        states: [psi, r]
        inputs: [tau_r]
        outputs: [psi]
        reference: *reference
        adaptation:
          learning_rate: 10
          initial_gains: zero
          use_trim_input: false
          regressor: [{kind: signed_square, state: r}]
          gamma_c: 4
          lambda_f: 10
      depth:
        states: [depth, w]
        inputs: [tau_w]
        outputs: [depth]
        reference: *reference
        adaptation:
          learning_rate: 10
          initial_gains: zero
          use_trim_input: false
          regressor: [{kind: signed_square, state: w}, {kind: constant}]
          gamma_c: 4
          lambda_f: 10
