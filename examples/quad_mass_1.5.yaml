# Seed 000 (the reference thesis on modified MRAC for the altitude of a quadrocopter), sec. 4-5:
# the Parrot Mambo holds 1.5 m while its mass is 1.5x the design value (the loops are built
# around the nominal hover; the simulated plant is heavier from t = 0, like a payload picked up
# in hover). Compared: the seed's fixed cascade (P on altitude at 40 Hz, PI on vertical speed at
# 200 Hz), MRAC with the MIT rule, with the Lyapunov/SPR rule, and the modified MRAC (MIT plus
# PID on the model error, seed eq. 3.25). Also the paper's augmented adaptive pole placement and
# its fixed version (postcompensator below). Seed's figure at 1.5x: lowest point 1.472 m with
# modified MRAC against 1.34 m without.
# Run: heliadapt compare --config examples/quad_mass_1.5.yaml --out out/quad_mass_1.5
model: {params: mambo}
plant:
  params: mambo
  perturb: {mass: {scale: 1.5}}
trim:
  maneuver:
    kind: hover
    altitude: {value: 1.5, unit: m}
linearize:
  reduce: {minimal: {mode: check, tol: 1.0e-10}}
mfd:
  # Square and minimum phase for the adaptive pole placement: z = [w + z,
  # p + 2 phi + 0.2 v, q + 2 theta - 0.2 u, psi], every row relative degree 2, diagonal
  # interactor, det K_p = 805; transmission zeros -4.04, -1, -1 +- 0.98i (twice), least stable
  # real part -1.0 over the mass range 0.38x-1.62x (heliadapt mfd with this box).
  postcompensator:
    - {name: z_z, terms: {w: 1.0, z: 1.0}}
    - {name: z_phi, terms: {p: 1.0, phi: 2.0, v: 0.2}}
    - {name: z_theta, terms: {q: 1.0, theta: 2.0, u: -0.2}}
    - psi
  uncertainty_box: {mass: 0.62}
simulation:
  plant_step: 0.001
  controller_rate: 1000   # the pole placements need it: at 200 Hz the sampled loop with the 20 ms motors goes unstable
  trace_interval: 0.01
scenario:
  name: quad_mass_1.5
  description: "Mambo holding 1.5 m with 1.5x mass (seed 000 sec. 4-5)."
  duration: 20
  commands:
    z: {unit: m, initial: -1.5}   # hold 1.5 m (z is down)
    z_z: {unit: m, initial: -1.5} # the pole placements' altitude channel (w + z)
  plots:
    - {y: z, title: "z (down) against the command, m"}
  claims:
    - {text: "modified MRAC loses less altitude than the fixed cascade", metric: max_error, output: z,
       controller: modified_mrac, baseline: cascade, paper: "1.5x: 28 mm vs 160 mm drop (1.472 vs 1.34 m)"}
controllers:
  cascade: {}
  mit_mrac: {}
  spr_mrac: {}
  modified_mrac: {}
  adaptive:
    design: &bezout_quad
      kind: bezout
      bezout:
        filter_poles: [-5.0, -6.0, -7.0, -8.0]   # nu = 4 (the observability index)
        reference_model: hermite
        hermite_poles: [-1.5, -2.0]               # H_p = 1/((s + 1.5)(s + 2)) per channel
        # The r_q roots are 8-fold closed-loop poles and the zeros -1 +- 0.98i are double:
        # their eigenvalues split by ~eps^(1/k); the closed loop matches H_p to 4e-9.
        max_pole_error: 1.0e-4
    adaptation: {gain: 1.0, relative_degree: 2, w_a_pole: 1.0, normalization: 1.0, lyapunov_q0: balanced}
  fixed_pp:
    design: *bezout_quad
