# Linear model of the X-Cell 60 at hover (paper eq. 11): trim first, then the
# exact Jacobian in Euler-angle coordinates, position and fuel dropped where they do not feed
# back, controllability/observability checked with balancing (SLICOT TB01PD).
# Run: heliadapt linearize --config examples/linearize_hover.yaml --out out/linearize_hover
model: {params: xcell60}
trim:
  maneuver:
    kind: hover
    psi: {value: 0, unit: deg}
linearize:
  reduce:
    attitude: euler      # quaternion -> phi, theta, psi (no spurious uncontrollable mode)
    position: auto       # drop x, y, z when their columns of A are zero in the kept rows
    fuel: freeze         # lambda_f is a slow parameter: frozen, neglected coupling reported
    minimal: {mode: check, tol: 1.0e-10, balance: true}
  # default outputs: the plant's measured outputs (paper eq. 5) that remain, attitude as Euler angles
