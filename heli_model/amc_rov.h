#pragma once
// The AMC ROV of seed 004 (Makavita et al., "Composite model reference adaptive control for an
// unmanned underwater vehicle", 004_9e753cf454cbaeb0.txt): a small three-thruster remotely
// operated vehicle, as the paper's 6-DOF simulation model (its section 3, eqs. 2-14) with the
// hydrodynamic coefficients of its Table 1. Templated on the scalar so that trim and
// linearization get exact Jacobians through ceres::Jet.
//
// Frames (seed section 3.1, SNAME notation): {n} Earth-fixed NED (north, east, down), {b}
// body-fixed with the origin at the centre of gravity (x forward, y starboard, z down).
//
// States (12): eta_1 = [north, east, depth] (m), eta_2 = [phi, theta, psi] (rad, ZYX Euler),
//              nu_1 = [u, v, w] (m/s, body), nu_2 = [p, q, r] (rad/s, body).
// Inputs (3):  the generalized forces of eq. 14 the thrusters produce,
//              tau_u = T1 + T2 (N), tau_w = T3 (N), tau_r = (T1 - T2) d2 / 2 (N m);
//              the pitch moment tau_q = tau_u d1 - tau_w d4 follows from them (eq. 14).
//              The controllers of seed 004 command tau_r (heading) and tau_w (depth) directly
//              (its eqs. 25, 28), so these are the plant's inputs rather than T1..T3.
// Outputs:     every state (seed eq. 15: "x(t) is the state vector available for feedback").
//
// Equations (seed eq. 9):  (M_RB + M_A) nu_dot = tau - C_RB(nu) nu - C_A(nu) nu - D(nu) nu - g(eta)
//   M_RB = diag(m, m, m, Ix, Iy, Iz)             (origin at CG, products of inertia zero:
//                                                 Table 1 gives none)
//   M_A  = -diag(X_udot, Y_vdot, Z_wdot, K_pdot, M_qdot, N_rdot)                      (eq. 10)
//   C_RB(nu) nu = [m nu_2 x nu_1; nu_2 x (I nu_2)]     (Fossen 2011, origin at CG)
//   C_A(nu)  as eq. 11, with the added-mass derivatives X_udot, Y_vdot, Z_wdot, K_pdot,
//            M_qdot, N_rdot in its entries: the seed prints X_u, Y_v, Z_w, K_p, M_q, N_r
//            there, but C_A is built from the added mass (Fossen 2011 eq. 6.43; a linear
//            damping coefficient in kg/s cannot multiply a velocity into a force there).
//   D(nu)    = -diag(X_u + X_uu |u|, ..., N_r + N_rr |r|)                             (eq. 13)
//   g(eta)   as eq. 12 with W - F_B and the centre of buoyancy at (0, 0, z_b):
//            [(W-F_B) s_theta; -(W-F_B) c_theta s_phi; -(W-F_B) c_theta c_phi;
//             -z_b F_B c_theta s_phi; -z_b F_B s_theta; 0],  F_B = m g - (W - F_B).
//   kinematics eqs. 2-7 (ZYX Euler angles, theta != +-90 deg).
//
// With the vehicle at rest in surge and sway, roll and pitch zero and d1 = d4 = 0 (the shipped
// values), the heading (psi, r) and depth (depth, w) motions are exactly the paper's decoupled
// control models (eqs. 24-29):
//   psi_dot = r,    (Iz - N_rdot) r_dot = N_r r + N_rr r |r| + tau_r
//   depth_dot = w,  (m - Z_wdot)  w_dot = Z_w w + Z_ww w |w| + tau_w + (W - F_B)
// since every Coriolis, Munk and restoring term that couples them vanishes on that manifold
// (tests/heli_model/amc_rov_test.cc checks it).

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "heli_model/parameters.h"
#include "heli_model/plant.h"

namespace heliadapt::model {

/// Physical parameters of the AMC ROV (one parameter file, model: amc_rov). SNAME names; the
/// file's units are the table's (kAmcRovParameters).
struct AmcRovParams {
  double m;       ///< mass, kg
  double Ix;      ///< moment of inertia about x_b, kg m^2
  double Iy;      ///< about y_b, kg m^2
  double Iz;      ///< about z_b, kg m^2
  double X_udot;  ///< added mass in surge, kg (negative)
  double Y_vdot;  ///< in sway, kg
  double Z_wdot;  ///< in heave, kg
  double K_pdot;  ///< added inertia in roll, kg m^2
  double M_qdot;  ///< in pitch, kg m^2
  double N_rdot;  ///< in yaw, kg m^2
  double X_u;     ///< linear drag in surge, kg/s (negative)
  double Y_v;     ///< kg/s
  double Z_w;     ///< kg/s
  double K_p;     ///< linear roll damping, kg m^2/s
  double M_q;     ///< kg m^2/s
  double N_r;     ///< kg m^2/s
  double X_uu;    ///< quadratic drag in surge, kg/m (negative)
  double Y_vv;    ///< kg/m
  double Z_ww;    ///< kg/m
  double K_pp;    ///< quadratic roll damping, kg m^2
  double M_qq;    ///< kg m^2
  double N_rr;    ///< kg m^2
  double d1;      ///< CG to the horizontal thrusters along z_b, m
  double d2;      ///< lateral spacing of the two horizontal thrusters, m
  double d4;      ///< CG to the vertical thruster along x_b, m
  double z_b;     ///< centre of buoyancy below the CG along z_b, m (negative: above)
  double W_minus_FB;  ///< weight minus buoyancy, N (negative: positively buoyant)
  double g;           ///< gravitational acceleration, m/s^2
  double thrust_max;  ///< largest thrust of one thruster, N (input bounds)
};

inline constexpr std::size_t kNumAmcRovParameters = 29;
extern const ParameterSpec<AmcRovParams> kAmcRovParameters[kNumAmcRovParameters];

struct AmcRovOptions {
  /// Depth of NominalState(), m (seed 004 section 5.1.2 holds 1.5 m).
  double nominal_depth_m = 1.5;
  /// Throws InputError naming the bad field.
  void Validate() const;
};

class AmcRov {
 public:
  static constexpr int kNumStates = 12;
  static constexpr int kNumInputs = 3;
  // State indices.
  static constexpr int kNorth = 0, kEast = 1, kDepth = 2, kPhi = 3, kTheta = 4, kPsi = 5;
  static constexpr int kU = 6, kV = 7, kW = 8, kP = 9, kQ = 10, kR = 11;
  // Input indices.
  static constexpr int kTauU = 0, kTauW = 1, kTauR = 2;

  /// Throws InputError (source.file, key) for inconsistent parameters: a positive diagonal
  /// mass matrix M_RB + M_A is required.
  AmcRov(AmcRovParams params, ParameterSource source, AmcRovOptions options = {});
  /// Loads a `model: amc_rov` parameter file and applies the perturbations. Throws InputError.
  static AmcRov FromFile(const std::filesystem::path& file,
                         const std::vector<ParameterPerturbation>& perturbations,
                         AmcRovOptions options = {});
  /// The same, on a file already read and parsed (MakePlant's).
  static AmcRov FromFile(const ParameterFile& file, const std::vector<ParameterPerturbation>& perturbations,
                     AmcRovOptions options = {});

  std::string kind() const { return "amc_rov"; }
  const SignalLayout& states() const { return states_; }
  const SignalLayout& inputs() const { return inputs_; }
  const SignalLayout& outputs() const { return states_; }
  const std::vector<int>& output_state_indices() const { return output_indices_; }

  /// xdot = f(x, u) (see the file comment). x (12), u (3), xdot (12). No heap allocation.
  template <typename T>
  void Derivatives(const T* x, const T* u, T* xdot) const;

  /// At rest at options.nominal_depth_m, level, heading 0.
  Eigen::VectorXd NominalState() const;
  /// tau_w = -(W - F_B) holds the depth at rest; tau_u = tau_r = 0.
  Eigen::VectorXd NominalInput() const;
  /// The negatives of InputUpperBounds() (the thrusters are taken as reversible).
  Eigen::VectorXd InputLowerBounds() const;
  /// tau_u: 2 thrust_max (both horizontal thrusters), tau_w: thrust_max, tau_r: thrust_max d2
  /// (T1 = -T2 = thrust_max).
  Eigen::VectorXd InputUpperBounds() const;

  double Mass(const double* /*x*/) const { return params_.m; }
  nlohmann::json ParametersJson() const;
  nlohmann::json ProvenanceJson() const;
  const AmcRovParams& params() const { return params_; }
  std::string ParametersYaml() const;

  /// Diagonal of M_RB + M_A (surge, sway, heave, roll, pitch, yaw).
  const Eigen::Matrix<double, 6, 1>& mass_diagonal() const { return mass_; }
  /// Buoyancy F_B = m g - (W - F_B), N.
  double buoyancy_N() const { return params_.m * params_.g - params_.W_minus_FB; }

  /// Seed 004 eqs. 25, 28: the decoupled control model parameters of one channel,
  /// x_dot = [0 1; 0 theta1] x + [0; 1] theta3 (u + theta2 x2 |x2| + theta4).
  struct ControlModel {
    double theta1;  ///< linear damping over mass, 1/s (N_r / m_r or Z_w / m_w)
    double theta2;  ///< quadratic damping, kg m^2 or kg/m (N_rr or Z_ww)
    double theta3;  ///< 1 / m_r (1/(kg m^2)) or 1 / m_w (1/kg)
    double theta4;  ///< constant force, N (0 for heading, W - F_B for depth)
  };
  ControlModel HeadingControlModel() const;
  ControlModel DepthControlModel() const;

 private:
  AmcRovParams params_;
  ParameterSource source_;
  AmcRovOptions options_;
  SignalLayout states_, inputs_;
  std::vector<int> output_indices_;
  Eigen::Matrix<double, 6, 1> mass_;
};

template <typename T>
void AmcRov::Derivatives(const T* x, const T* tau, T* xdot) const {
  using std::abs;
  using std::cos;
  using std::sin;
  using std::tan;
  const AmcRovParams& P = params_;
  const T phi = x[kPhi], theta = x[kTheta], psi = x[kPsi];
  const T u = x[kU], v = x[kV], w = x[kW], p = x[kP], q = x[kQ], r = x[kR];
  const T cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
  const T cpsi = cos(psi), spsi = sin(psi);

  // Kinematics, eqs. 2-7.
  xdot[kNorth] = u * cpsi * cth + v * (cpsi * sth * sphi - spsi * cphi) +
                 w * (spsi * sphi + cpsi * cphi * sth);
  xdot[kEast] = u * spsi * cth + v * (cpsi * cphi + sphi * sth * spsi) +
                w * (sth * spsi * cphi - cpsi * sphi);
  xdot[kDepth] = -u * sth + v * cth * sphi + w * cth * cphi;
  xdot[kPhi] = p + q * sphi * tan(theta) + r * cphi * tan(theta);
  xdot[kTheta] = q * cphi - r * sphi;
  xdot[kPsi] = (q * sphi + r * cphi) / cth;

  // Generalized force on the right-hand side of eq. 9, per axis.
  const T tau_u = tau[kTauU], tau_w = tau[kTauW], tau_r = tau[kTauR];
  const double net = P.W_minus_FB, zbF = P.z_b * buoyancy_N();
  // C_RB(nu) nu (origin at CG).
  const T crb[6] = {T(P.m) * (q * w - r * v),    T(P.m) * (r * u - p * w),
                    T(P.m) * (p * v - q * u),    T(P.Iz - P.Iy) * q * r,
                    T(P.Ix - P.Iz) * r * p,      T(P.Iy - P.Ix) * p * q};
  // C_A(nu) nu, eq. 11 with the added-mass derivatives.
  const T ca[6] = {T(-P.Z_wdot) * w * q + T(P.Y_vdot) * v * r,
                   T(P.Z_wdot) * w * p - T(P.X_udot) * u * r,
                   T(-P.Y_vdot) * v * p + T(P.X_udot) * u * q,
                   T(P.Y_vdot - P.Z_wdot) * v * w + T(P.M_qdot - P.N_rdot) * q * r,
                   T(P.Z_wdot - P.X_udot) * u * w + T(P.N_rdot - P.K_pdot) * p * r,
                   T(P.X_udot - P.Y_vdot) * u * v + T(P.K_pdot - P.M_qdot) * p * q};
  // -D(nu) nu, eq. 13 (the drag force itself: negative coefficients oppose the motion).
  const T drag[6] = {(T(P.X_u) + T(P.X_uu) * abs(u)) * u, (T(P.Y_v) + T(P.Y_vv) * abs(v)) * v,
                     (T(P.Z_w) + T(P.Z_ww) * abs(w)) * w, (T(P.K_p) + T(P.K_pp) * abs(p)) * p,
                     (T(P.M_q) + T(P.M_qq) * abs(q)) * q, (T(P.N_r) + T(P.N_rr) * abs(r)) * r};
  // g(eta), eq. 12.
  const T restoring[6] = {T(net) * sth, T(-net) * cth * sphi, T(-net) * cth * cphi,
                          T(-zbF) * cth * sphi, T(-zbF) * sth, T(0.0)};
  // tau, eq. 14.
  const T input[6] = {tau_u, T(0.0), tau_w, T(0.0), tau_u * T(P.d1) - tau_w * T(P.d4), tau_r};
  for (int i = 0; i < 6; ++i) {
    xdot[kU + i] = (input[i] - crb[i] - ca[i] + drag[i] - restoring[i]) / T(mass_[i]);
  }
}

}  // namespace heliadapt::model
