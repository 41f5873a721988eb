# Issue 8 / seed 000 (sec. 5): the Parrot Mambo climbs from 1.5 m to 1.9 m with 1x the design
# mass, for the seed's fixed cascade, MIT MRAC, SPR MRAC and the modified MRAC.
# Run: heliadapt compare --config examples/quad_climb_1x.yaml --out out/quad_climb_1x
model: {params: mambo}
plant:
  params: mambo
  perturb: {mass: {scale: 1}}
trim:
  maneuver:
    kind: hover
    altitude: {value: 1.5, unit: m}
simulation:
  plant_step: 0.001
  controller_rate: 200
  trace_interval: 0.01
scenario:
  name: quad_climb_1x
  description: "Mambo climbing from 1.5 m to 1.9 m at 5 s with 1x mass (seed 000 sec. 5)."
  duration: 20
  commands:
    z: {unit: m, initial: -1.5, steps: [[5, -1.9]]}   # climb 1.5 m -> 1.9 m at 5 s (z is down)
  plots:
    - {y: z, title: "z (down) against the command, m"}
  claims:
    - {text: "modified MRAC tracks the climb closer than the fixed cascade", metric: rms_error, output: z,
       controller: modified_mrac, baseline: cascade, paper: "seed: adaptive recovers the climb at 2x"}
controllers:
  cascade: {}
  mit_mrac: {}
  spr_mrac: {}
  modified_mrac: {}
