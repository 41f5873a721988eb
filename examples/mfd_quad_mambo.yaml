# The Parrot Mambo quadrotor made square and minimum phase for the adaptive pole placement.
# z = [w + z, p + 2 phi + 0.2 v, q + 2 theta - 0.2 u, psi]: every row relative degree 2, diagonal
# interactor, det K_p = 805; transmission zeros -4.04, -1, -1 +- 0.98i (twice); the box below
# (mass x 0.38 .. x 1.62, corners re-trimmed and re-linearized) reports the least stable zero (-1.0).
# Run: heliadapt mfd --config examples/mfd_quad_mambo.yaml --out out/mfd_quad_mambo
model: {params: mambo}
trim:
  maneuver:
    kind: hover
    altitude: {value: 1.5, unit: m}
linearize:
  reduce: {position: auto, minimal: {mode: check, tol: 1.0e-10}}
mfd:
  postcompensator:
    - {name: z_z, terms: {w: 1.0, z: 1.0}}
    - {name: z_phi, terms: {p: 1.0, phi: 2.0, v: 0.2}}
    - {name: z_theta, terms: {q: 1.0, theta: 2.0, u: -0.2}}
    - psi
  uncertainty_box: {mass: 0.62}        # 1x to 1.62x (and down to 0.38x)
