# AMC ROV: the small three-thruster ROV of the Australian Maritime College, as simulated in
# seed 004 (Makavita, Nguyen, Ranmuthugala, Jayasinghe, "Composite model reference adaptive
# control for an unmanned underwater vehicle", ../shared/seeds/004_9e753cf454cbaeb0.txt).
# Our copy of the seed has no page numbers: sources name the table and the section it sits in.
# Units: Table 1 prints kg m s^-1 for the rotational linear dampings K_p, M_q, N_r and kg m for
# the rotational quadratic ones; a moment per angular rate is kg m^2/s and per rate squared
# kg m^2 (rad is dimensionless), so the file uses those.
# Table 1 does not give d1, d4 or z_b (the thruster offsets and the centre of buoyancy of eqs.
# 12 and 14): they are marked CHOSEN. With d1 = d4 = 0 the heading and depth motions at rest
# are exactly the paper's control models, eqs. 24-29 (amc_rov.h).
schema: heliadapt.params/1
model: amc_rov
name: "AMC ROV (seed 004 Table 1)"
parameters:
  m: {value: 19.9, unit: kg, source: "seed 004 Table 1 (section 4.1): m = 19.9 kg"}
  Ix: {value: 0.297, unit: "kg m^2", source: "seed 004 Table 1: I_x = 0.297 kg m^2"}
  Iy: {value: 1.304, unit: "kg m^2", source: "seed 004 Table 1: I_y = 1.304 kg m^2"}
  Iz: {value: 1.410, unit: "kg m^2", source: "seed 004 Table 1: I_z = 1.410 kg m^2"}
  X_udot: {value: -8.65, unit: kg, source: "seed 004 Table 1: X_udot = -8.65 kg"}
  Y_vdot: {value: -12.23, unit: kg, source: "seed 004 Table 1: Y_vdot = -12.23 kg"}
  Z_wdot: {value: -15.78, unit: kg, source: "seed 004 Table 1: Z_wdot = -15.78 kg"}
  K_pdot: {value: -0.63, unit: "kg m^2", source: "seed 004 Table 1: K_pdot = -0.63 kg m^2"}
  M_qdot: {value: -0.78, unit: "kg m^2", source: "seed 004 Table 1: M_qdot = -0.78 kg m^2"}
  N_rdot: {value: -0.56, unit: "kg m^2", source: "seed 004 Table 1: N_rdot = -0.56 kg m^2"}
  X_u: {value: -0.69, unit: "kg/s", source: "seed 004 Table 1: X_u = -0.69 kg s^-1"}
  Y_v: {value: -0.54, unit: "kg/s", source: "seed 004 Table 1: Y_v = -0.54 kg s^-1"}
  Z_w: {value: -0.65, unit: "kg/s", source: "seed 004 Table 1: Z_w = -0.65 kg s^-1"}
  K_p: {value: -0.19, unit: "kg m^2/s", source: "seed 004 Table 1: K_p = -0.19 (printed unit kg m s^-1)"}
  M_q: {value: -0.27, unit: "kg m^2/s", source: "seed 004 Table 1: M_q = -0.27 (printed unit kg m s^-1)"}
  N_r: {value: -0.23, unit: "kg m^2/s", source: "seed 004 Table 1: N_r = -0.23 (printed unit kg m s^-1)"}
  X_uu: {value: -32.30, unit: "kg/m", source: "seed 004 Table 1: X_u|u| = -32.30 kg m^-1"}
  Y_vv: {value: -96.13, unit: "kg/m", source: "seed 004 Table 1: Y_v|v| = -96.13 kg m^-1"}
  Z_ww: {value: -115.37, unit: "kg/m", source: "seed 004 Table 1: Z_w|w| = -115.37 kg m^-1"}
  K_pp: {value: -15.70, unit: "kg m^2", source: "seed 004 Table 1: K_p|p| = -15.70 (printed unit kg m)"}
  M_qq: {value: -21.25, unit: "kg m^2", source: "seed 004 Table 1: M_q|q| = -21.25 (printed unit kg m)"}
  N_rr: {value: -17.23, unit: "kg m^2", source: "seed 004 Table 1: N_r|r| = -17.23 (printed unit kg m)"}
  d1: {value: 0, unit: m, source: "CHOSEN: not in seed 004 (eq. 14 names d1 without a value); 0 keeps surge thrust out of pitch"}
  d2: {value: 0.18, unit: m, source: "seed 004 Table 1: d_2 = 0.18 m"}
  d4: {value: 0, unit: m, source: "CHOSEN: not in seed 004 (eq. 14 names d4 without a value); 0 keeps heave thrust out of pitch"}
  z_b: {value: -0.02, unit: m, source: "CHOSEN: not in seed 004 (eq. 12 names z_b without a value); CB 2 cm above CG, the vehicle 'designed to minimise roll and pitch moments' (section 4.3)"}
  W_minus_FB: {value: -2, unit: N, source: "seed 004 Table 1: W - F_B = -2 N (section 5.1.1: 'a positive buoyancy of approximately 2N')"}
  g: {value: 9.81, unit: "m/s^2", source: "standard gravity (seed 004 names g without a value)"}
  thrust_max: {value: 20, unit: N, source: "seed 004 section 5.1.3: 'the vertical thruster can normally produce close to 20N'; taken for all three"}
