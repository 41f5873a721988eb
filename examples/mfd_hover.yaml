# Right coprime MFD, compensators and minimum phase over an uncertainty box for the X-Cell 60 at
# hover (paper eqs. 24-33). The postcompensator blends attitude and velocity into the rate
# outputs (k = 1), which moves every transmission zero of T Z_p into the left half plane; every
# corner of the mass/pitch-inertia box is re-trimmed and re-linearized and its zeros checked.
# Run: heliadapt mfd --config examples/mfd_hover.yaml --out out/mfd_hover
model: {params: xcell60}
trim:
  maneuver:
    kind: hover
    psi: {value: 0, unit: deg}
linearize:
  reduce:
    attitude: euler
    position: auto
    fuel: freeze
    minimal: {mode: check, tol: 1.0e-10, balance: true}
mfd:
  postcompensator:
    - {name: z_roll, terms: {p: 1.0, phi: 1.0, v: 0.1}}
    - {name: z_pitch, terms: {q: 1.0, theta: 1.0, u: -0.1}}
    - {name: z_yaw, terms: {r: 1.0, psi: 1.0}}
    - w
    - Omega
  uncertainty_box: {m_e: 0.2, Iyy: 0.2}   # relative half-widths (+-20 %)
  precompensator_pole: 1.0                 # pi(s) = s + 1 (eq. 29), rad/s
  minimum_phase_margin: 0.0
  tolerances: {rank: 1.0e-9, rank_margin_factor: 100}
