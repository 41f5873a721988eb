# X-Cell-60-class small helicopter: the default parameter set of the nonlinear helicopter
# model (heli_model/helicopter.h; shared/docs/helicopter_model.md). SI units.
# Sources: "Kahn" = the Kahn & Hudson autopilot X-Cell model (Heli.cpp, ft/in/slug values,
# converted); "Gavrilets" = Gavrilets, Mettler & Feron, "Nonlinear model for a small-size
# acrobatic helicopter", AIAA 2001-4333 (X-Cell 60); "H&M" = Heffley & Mnich, NASA
# CR-177476 (1988); "est." = an engineering estimate consistent with the rest.
schema: heliadapt.params/1
model: helicopter
name: X-Cell 60 class
parameters:
  m_e: {value: 8.40, unit: kg, source: "est. (gross 8.845 kg Kahn minus about 0.5 l methanol)"}
  m_f: {value: 0.445, unit: kg, source: "est. (X-Cell 60 tank about 0.5 l methanol)"}
  g: {value: 9.81, unit: m/s^2, source: "standard gravity"}
  Ixx: {value: 0.2961, unit: kg m^2, source: "Kahn"}
  Iyy: {value: 0.4358, unit: kg m^2, source: "Kahn"}
  Izz: {value: 0.6248, unit: kg m^2, source: "Kahn"}
  x_mr: {value: 0.0, unit: m, source: "Kahn"}
  z_mr: {value: -0.2771, unit: m, source: "Kahn (hub above the CG)"}
  R_mr: {value: 0.6858, unit: m, source: "Kahn"}
  a_mr: {value: 6.0, unit: 1/rad, source: "Kahn"}
  b_mr: {value: 2, unit: "1", source: "Kahn"}
  c_mr: {value: 0.0603, unit: m, source: "Kahn"}
  CD0_mr: {value: 0.01, unit: "1", source: "Kahn"}
  I_b: {value: 0.1148, unit: kg m^2, source: "Kahn"}
  K_GE: {value: 1.0, unit: "1", source: "est. (thrust gain at constant power 1.12 at hub height 0.73 R; Cheeseman-Bennett 1.13)"}
  R_FB: {value: 0.33, unit: m, source: "est. (gamma_fb 0.283, tau_fb 0.36 s at 157.1 rad/s)"}
  a_FB: {value: 3.0, unit: 1/rad, source: "est."}
  c_FB: {value: 0.06, unit: m, source: "est."}
  s_FB: {value: 0.10, unit: m, source: "est."}
  I_FB: {value: 0.0071, unit: kg m^2, source: "est. (tau_fb 0.36 s: Tischler & Mettler via Kahn)"}
  K_cyc_fb: {value: 0.27, unit: "1", source: "Kahn (flybar drive gain)"}
  K_fb_cyc: {value: 0.30, unit: "1", source: "Kahn (flybar mixing gain)"}
  rho: {value: 1.225, unit: kg/m^3, source: "ISA sea level"}
  x_tr: {value: -1.054, unit: m, source: "Kahn"}
  z_tr: {value: -0.093, unit: m, source: "Kahn"}
  D_tr: {value: 4.6, unit: "1", source: "Kahn (Gavrilets: 4.66)"}
  R_tr: {value: 0.1651, unit: m, source: "Kahn"}
  a_tr: {value: 3.0, unit: 1/rad, source: "Kahn"}
  b_tr: {value: 2, unit: "1", source: "Kahn"}
  c_tr: {value: 0.0302, unit: m, source: "Kahn"}
  CD0_tr: {value: 0.01, unit: "1", source: "Kahn"}
  P_bhp: {value: 1864.25, unit: W, source: "est. 2.5 hp (Gavrilets P_max 2000 W)"}
  eta: {value: 0.85, unit: "1", source: "est."}
  Omega_max: {value: 1675.0, unit: rad/s, source: "est. (engine speed of maximum power)"}
  mdot_max: {value: 0.001, unit: kg/s, source: "est."}
  D_e: {value: 9.0, unit: "1", source: "Gavrilets (engine gear ratio 9.0)"}
  z_fus: {value: 0.028, unit: m, source: "Kahn"}
  X_uu_fus: {value: -0.0394, unit: m^2, source: "Kahn"}
  Y_vv_fus: {value: -0.1163, unit: m^2, source: "Kahn"}
  Z_ww_fus: {value: -0.0823, unit: m^2, source: "Kahn"}
  x_ht: {value: -0.71, unit: m, source: "Gavrilets"}
  z_ht: {value: 0.0, unit: m, source: "Gavrilets"}
  Z_uu_ht: {value: 0.0, unit: m^2, source: "Gavrilets (no incidence)"}
  Z_uw_ht: {value: -0.030, unit: m^2, source: "Gavrilets (S 0.01 m^2, CL_alpha 3.0)"}
  Z_ww_ht: {value: 0.0, unit: m^2, source: "est. (Gavrilets has no such term; the stall limit bounds the force)"}
  Z_VV_ht_max: {value: -0.010, unit: m^2, source: "Gavrilets (S 0.01 m^2, CL_max 1)"}
  x_vt: {value: -0.95, unit: m, source: "Gavrilets"}
  z_vt: {value: -0.05, unit: m, source: "Gavrilets"}
  Y_uu_vt: {value: 0.0, unit: m^2, source: "Gavrilets (no incidence)"}
  Y_uv_vt: {value: -0.024, unit: m^2, source: "Gavrilets (S 0.012 m^2, CL_alpha 2.0)"}
  Y_vv_vt: {value: 0.0, unit: m^2, source: "est. (Gavrilets has no such term; the stall limit bounds the force)"}
  Y_VV_vt_max: {value: -0.012, unit: m^2, source: "Gavrilets (S 0.012 m^2, CL_max 1)"}
  Ixz: {value: 0.0457, unit: kg m^2, source: "Kahn"}
  e_mr: {value: 0.00686, unit: m, source: "Kahn (hinge offset)"}
  spin_mr: {value: -1, unit: "1", source: "est. (X-Cell 60 main rotor turns clockwise seen from above)"}
  I_rot: {value: 0.287, unit: kg m^2, source: "2.5 I_b (Gavrilets-based code via Kahn)"}
  Omega_nom: {value: 157.1, unit: rad/s, source: "Kahn 1500 rpm (Gavrilets: 167 rad/s)"}
  K_mu_profile: {value: 4.65, unit: "1", source: "classical profile-power factor 1 + 4.65 mu^2 (Prouty, Helicopter Performance, Stability and Control)"}
  K_wake_ht: {value: 1.0, unit: "1", source: "est. (H&M: horizontal tail in the main-rotor wake)"}
  K_wake_vt: {value: 0.2, unit: "1", source: "Gavrilets (fraction of the fin in the tail-rotor wash)"}
  eps_speed: {value: 0.1, unit: m/s, source: "model choice: smoothing of |u| at hover (method.md trap)"}
  eps_inflow: {value: 0.01, unit: m/s, source: "model choice: keeps the momentum flow speed positive"}
  eps_Omega: {value: 1.0, unit: rad/s, source: "model choice: a stopped rotor (Omega = 0) stays finite and feels no profile torque"}
  stall_sharpness: {value: 8, unit: "1", source: "model choice: smooth stall limit exponent"}
  K_quat: {value: 1.0, unit: 1/s, source: "model choice: quaternion norm restoring"}
  servo_omega_n: {value: 38.23, unit: rad/s, source: "Kahn"}
  servo_zeta: {value: 0.512, unit: "1", source: "Kahn"}
  U_rcyc_min: {value: -0.15, unit: rad, source: "est. (about 8.5 deg cyclic)"}
  U_rcyc_max: {value: 0.15, unit: rad, source: "est."}
  U_pcyc_min: {value: -0.15, unit: rad, source: "est."}
  U_pcyc_max: {value: 0.15, unit: rad, source: "est."}
  U_ped_min: {value: -0.35, unit: rad, source: "est."}
  U_ped_max: {value: 0.35, unit: rad, source: "est."}
  U_col_min: {value: -0.05, unit: rad, source: "est."}
  U_col_max: {value: 0.30, unit: rad, source: "est."}
  U_thr_min: {value: 0.0, unit: "1", source: "throttle closed"}
  U_thr_max: {value: 1.0, unit: "1", source: "throttle open"}
  U_rcyc_rate_max: {value: 2.0, unit: rad/s, source: "est. (hobby servo 0.1 s / 60 deg through the linkage)"}
  U_pcyc_rate_max: {value: 2.0, unit: rad/s, source: "est."}
  U_ped_rate_max: {value: 4.0, unit: rad/s, source: "est."}
  U_col_rate_max: {value: 1.5, unit: rad/s, source: "est."}
  U_thr_rate_max: {value: 4.0, unit: 1/s, source: "est."}
