# Issue 8 / seed 000 (sec. 4-5): the Parrot Mambo holds 1.5 m while its mass is 2.3x the
# design value (the loops are built around the nominal hover; the simulated plant is heavier
# from t = 0, like a payload picked up in hover). Compared: the seed's fixed cascade (P on
# altitude at 40 Hz, PI on vertical speed at 200 Hz), MRAC with the MIT rule, with the
# Lyapunov/SPR rule, and the modified MRAC (MIT plus PID on the model error, seed eq. 3.25).
# Seed's figure at 1.5x: lowest point 1.472 m with modified MRAC against 1.34 m without.
# Run: heliadapt compare --config examples/quad_mass_2.3.yaml --out out/quad_mass_2.3
model: {params: mambo}
plant:
  params: mambo
  perturb: {mass: {scale: 2.3}}
trim:
  maneuver:
    kind: hover
    altitude: {value: 1.5, unit: m}
simulation:
  plant_step: 0.001
  controller_rate: 200
  trace_interval: 0.01
scenario:
  name: quad_mass_2.3
  description: "Mambo holding 1.5 m with 2.3x mass (seed 000 sec. 4-5)."
  duration: 20
  commands:
    z: {unit: m, initial: -1.5}   # hold 1.5 m (z is down)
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
