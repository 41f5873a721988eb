# The paper's "natural" output choice z = [p, q, r, w, Omega] at hover. Expected: a numerical
# failure (exit 3, "non_minimum_phase"): the rates do not see the attitude and velocity
# integrators, so T Z_p has transmission zeros at the origin.
# Run: heliadapt mfd --config examples/mfd_hover_rates.yaml --out out/mfd_hover_rates
model: {params: xcell60}
trim:
  maneuver:
    kind: hover
    psi: {value: 0, unit: deg}
linearize:
  reduce: {attitude: euler, position: auto, fuel: freeze}
mfd:
  postcompensator: [p, q, r, w, Omega]
