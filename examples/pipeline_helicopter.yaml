# The README main job (scripts/main_job.sh): the whole pipeline on the default helicopter
# (X-Cell 60 class) at hover, the paper's method end to end. Trim at hover (1000 m, out of
# ground effect), exact linearization (14 states), coprime MFD of the outputs that blend
# attitude and velocity into the rates, with the precompensator W_c, Bezout pole placement
# (eq. 43) for the adaptive controller's initial parameters, then the augmented adaptive pole
# placement (eqs. 34-42, relative degree 2 with W_a) against the fixed pole placement and the
# full-state LQ, flown on the nonlinear helicopter with 20 % more mass than designed:
# vertical-speed steps of 5 ft/s (climb), the other tracked outputs held, adaptation stopped
# at 80 s.
# Run: heliadapt pipeline --config examples/pipeline_helicopter.yaml --out out
model: {params: xcell60}
plant:
  params: xcell60
  perturb: {m_e: {scale: 1.2}}
trim:
  maneuver:
    kind: hover
    psi: {value: 0, unit: deg}
    altitude: {value: 1000, unit: m}
linearize:
  reduce: {minimal: {mode: check, tol: 1.0e-10}}
mfd:
  postcompensator:                      # z = T y (eq. 32), minimum phase over +-20 % mass
    - {name: z_p, terms: {p: 1.0, phi: 1.0, v: 0.1}}
    - {name: z_q, terms: {q: 1.0, theta: 1.0, u: -0.1}}
    - {name: z_r, terms: {r: 1.0, psi: 1.0}}
    - w
    - Omega
simulation:
  plant_step: 0.001
  controller_rate: 100
  trace_interval: 0.05
  measure: all_states                   # LQ needs the full state; the pole placements use T y only
scenario:
  name: hover_vertical_steps_20pct
  description: >-
    Hover, vertical-speed steps 0 <-> 5 ft/s climb every 20 s, +20 % mass, adaptation
    stopped at 80 s; adaptive pole placement against fixed pole placement and LQ.
  duration: 120
  adaptation_stop: 80
  commands:
    w: {unit: ft/s, initial: 0, steps: [[10, -5], [30, 0], [50, -5], [70, 0], [90, -5], [110, 0]]}
  phases:
    - {name: adapting, start: 0, end: 80}
    - {name: after_stop, start: 80, end: 120}
  plots:
    - {y: z_q}
    - {y: Omega}
  claims:
    - {text: "steady-state bias in w reduced against the fixed pole placement (after the stop)",
       metric: steady_state_error, output: w, phase: after_stop, controller: adaptive, baseline: fixed_pp,
       paper: "task 3: adaptive better than fixed, learned after the stop"}
    - {text: "steady-state bias in w reduced against LQ (after the stop)", metric: steady_state_error, output: w,
       phase: after_stop, controller: adaptive, baseline: lq, paper: "up to 95 % (task 1)"}
margins:
  # The linear margins of every design are computed by default; these fly the nonlinear plant
  # again with an extra input delay and an input gain until it diverges (scenario/time_margins.h).
  time_domain: {max_delay: 0.1}
controllers:
  adaptive:
    design: &bezout_hover
      kind: bezout
      bezout:
        nu: 5                           # one above the observability index (docs/design.md)
        filter_poles: [-5.0, -6.0, -7.0, -8.0, -9.0, -10.0]
        reference_model: hermite        # W_m = H_p = diag(1/pi_i), pi_i = (s + 1.5)(s + 2)
        hermite_poles: [-1.5, -2.0, -2.5]
    adaptation:
      gain: 1.0
      relative_degree: 2                # H_p has degree 2 after W_c: the W_a extension (eq. 37)
      w_a_pole: 1.0
      normalization: 1.0
      lyapunov_q0: balanced
  fixed_pp:
    design: *bezout_hover
  lq:
    design:
      kind: lq
      lq:
        # Bryson's rule: 1 / (acceptable excursion)^2 per state and input (SI units)
        state_weights: {default: 1.0, phi: 25.0, theta: 25.0, psi: 4.0, p: 4.0, q: 4.0, r: 4.0, Omega: 0.01}
        input_weights: {U_rcyc: 400.0, U_pcyc: 400.0, U_ped: 100.0, U_col: 400.0, U_thr: 25.0}
        tracked_outputs: [u, v, w, psi, Omega]
