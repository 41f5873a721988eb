// The rotors' induced velocity: momentum theory and blade-element thrust agree at the solved
// v_i for either sign of the thrust, and the tail thrust rises with the pedal over its whole
// range (the pedal is the tail rotor's collective: more pitch, more thrust).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "heli_model/helicopter.h"
#include "tests/heli_model/helicopter_test_support.h"

namespace heliadapt::testing {
namespace {

using model::Helicopter;

/// Momentum-theory thrust 2 rho A G v sqrt(V_xy^2 + (w_r - v)^2 + eps^2) of a rotor at rest in
/// still air (w_r = V_xy = 0), N: what the blade-element thrust must equal at the solved v.
double MomentumThrustAtRest(const Helicopter& heli, double radius_m, double ground_factor, double v_m_s) {
  const auto& P = heli.params();
  const double area = std::numbers::pi * radius_m * radius_m;
  return 2.0 * P.rho * area * ground_factor * v_m_s *
         std::sqrt(v_m_s * v_m_s + P.eps_inflow * P.eps_inflow);
}

/// Blade-element thrust k (w_b - v) of the tail rotor at rest, N.
double BladeElementTailThrustAtRest(const Helicopter& heli, double omega_rad_s, double pedal_rad, double v_m_s) {
  const auto& P = heli.params();
  const double omega_tr = P.D_tr * omega_rad_s;
  const double k = P.rho * P.R_tr * P.R_tr * P.a_tr * P.b_tr * P.c_tr / 4.0 * omega_tr;
  const double w_b = 2.0 / 3.0 * omega_tr * P.R_tr * pedal_rad;
  return k * (w_b - v_m_s);
}

TEST(InflowTest, TailRotorAtStrongLeftPedalPushesTheOtherWay) {
  // Hover at Omega_nom with U_ped = -0.2336 rad: the tail's blade pitch is negative, so its
  // thrust is. Hand solution of a v |v| = k (w_b - v) (eps = 0.01 m/s is negligible) with the
  // shipped tail: D_tr Omega = 4.6 * 157.1 = 722.66 rad/s, k = rho R^2 a b c / 4 D_tr Omega =
  // 1.225 * 0.1651^2 * 3.0 * 2 * 0.0302 / 4 * 722.66 = 1.0931 kg/s, a = 2 rho pi R^2 = 0.20980
  // kg/m, w_b = 2/3 * 722.66 * 0.1651 * (-0.2336) = -18.58 m/s; v = -(-k + sqrt(k^2 + 4 a k
  // |w_b|)) / (2 a) = -7.573 m/s and T = k (w_b - v) = -12.03 N.
  const Helicopter heli = LoadXcell();
  const Eigen::VectorXd x = heli.NominalState();
  Eigen::VectorXd u = heli.NominalInput();
  u[Helicopter::kPed] = -0.2336;
  const auto d = heli.Diagnose(x.data(), u.data());
  const double omega = x[Helicopter::kOmega];
  // The reported v_i satisfies both relations, and the thrust is the blade-element one.
  EXPECT_NEAR(d.thrust_tr_N, MomentumThrustAtRest(heli, heli.params().R_tr, 1.0, d.v_induced_tr_m_s),
              1e-9 * std::abs(d.thrust_tr_N));
  EXPECT_NEAR(d.thrust_tr_N, BladeElementTailThrustAtRest(heli, omega, u[Helicopter::kPed], d.v_induced_tr_m_s),
              1e-9 * std::abs(d.thrust_tr_N));
  EXPECT_NEAR(d.v_induced_tr_m_s, -7.573, 0.002);
  EXPECT_NEAR(d.thrust_tr_N, -12.03, 0.01);
}

/// Tail thrust at `steps` + 1 pedal settings evenly over [U_ped_min, U_ped_max], N.
std::vector<double> TailThrustOverPedal(const Helicopter& heli, const Eigen::VectorXd& x, int steps,
                                        std::vector<double>* v_induced = nullptr) {
  const auto& P = heli.params();
  Eigen::VectorXd u = heli.NominalInput();
  std::vector<double> thrust;
  for (int i = 0; i <= steps; ++i) {
    u[Helicopter::kPed] = P.U_ped_min + (P.U_ped_max - P.U_ped_min) * i / steps;
    const auto d = heli.Diagnose(x.data(), u.data());
    thrust.push_back(d.thrust_tr_N);
    if (v_induced != nullptr) v_induced->push_back(d.v_induced_tr_m_s);
  }
  return thrust;
}

TEST(InflowTest, TailThrustRisesMonotonicallyWithPedalOverItsWholeRange) {
  // Without axial flow through the tail disc (hover, level forward flight) momentum theory holds
  // for either sign of thrust, and the thrust rises with the pedal from end to end.
  const Helicopter heli = LoadXcell();
  for (double forward_m_s : {0.0, 15.0, 30.0}) {
    Eigen::VectorXd x = heli.NominalState();
    x[Helicopter::kU] = forward_m_s;
    const std::vector<double> thrust = TailThrustOverPedal(heli, x, 4000);
    for (std::size_t i = 1; i < thrust.size(); ++i) {
      ASSERT_GT(thrust[i], thrust[i - 1]) << "u = " << forward_m_s << " m/s, step " << i;
    }
    EXPECT_LT(thrust.front(), -10.0) << forward_m_s;  // full left pedal pushes the other way
    EXPECT_GT(thrust.back(), 10.0) << forward_m_s;
  }
}

TEST(InflowTest, WithAxialFlowTheThrustDipsOnlyInTheVortexRingState) {
  // Sideslip or yaw rate blows through the tail disc (w_r != 0). Momentum theory's thrust
  // 2 rho A v |w_r - v| then falls while v goes from w_r / 2 to w_r (it vanishes at v = w_r):
  // the vortex-ring state, where momentum theory is known not to hold (Leishman, Principles of
  // Helicopter Aerodynamics, 2nd ed., sec. 2.13). This model keeps momentum theory there, so
  // near zero thrust the tail thrust dips as the pedal rises; everywhere else it rises.
  const Helicopter heli = LoadXcell();
  const double s = heli.params().spin_mr;
  for (double sideslip_m_s : {-3.0, 3.0}) {
    Eigen::VectorXd x = heli.NominalState();
    x[Helicopter::kV] = sideslip_m_s;
    const double w_r = -s * sideslip_m_s;  // axial flow into the tail disc (tail at the CG's y)
    std::vector<double> v;
    const std::vector<double> thrust = TailThrustOverPedal(heli, x, 4000, &v);
    int dips = 0;
    for (std::size_t i = 1; i < thrust.size(); ++i) {
      if (thrust[i] > thrust[i - 1]) continue;
      ++dips;
      // The step from v[i - 1] to v[i] overlaps v / w_r in [1/2, 1].
      const double a = v[i - 1] / w_r, b = v[i] / w_r;
      EXPECT_GT(std::max(a, b), 0.5) << "sideslip " << sideslip_m_s << ", step " << i;
      EXPECT_LT(std::min(a, b), 1.0) << "sideslip " << sideslip_m_s << ", step " << i;
    }
    EXPECT_GT(dips, 0) << "the vortex-ring dip disappeared: update this test and the model notes";
    EXPECT_LT(thrust.front(), -10.0);
    EXPECT_GT(thrust.back(), 10.0);
  }
}

TEST(InflowTest, MomentumAndBladeElementAgreeForEitherSignOfThrustOnBothRotors) {
  const Helicopter heli = LoadXcell();
  const auto& P = heli.params();
  const Eigen::VectorXd x = heli.NominalState();  // at rest, out of ground effect
  for (double collective = P.U_col_min; collective <= P.U_col_max; collective += 0.01) {
    for (double pedal = P.U_ped_min; pedal <= P.U_ped_max; pedal += 0.01) {
      Eigen::VectorXd u = heli.NominalInput();
      u[Helicopter::kCol] = collective;
      u[Helicopter::kPed] = pedal;
      const auto d = heli.Diagnose(x.data(), u.data());
      const double tol_mr = 1e-9 * std::abs(d.thrust_mr_N) + 1e-12;
      const double tol_tr = 1e-9 * std::abs(d.thrust_tr_N) + 1e-12;
      ASSERT_NEAR(d.thrust_mr_N, MomentumThrustAtRest(heli, P.R_mr, d.ground_factor, d.v_induced_mr_m_s), tol_mr)
          << "collective " << collective;
      ASSERT_NEAR(d.thrust_tr_N, MomentumThrustAtRest(heli, P.R_tr, 1.0, d.v_induced_tr_m_s), tol_tr)
          << "pedal " << pedal;
      // Thrust has the sign of the blade pitch (w_b) at rest.
      if (std::abs(pedal) > 1e-9) {
        EXPECT_EQ(std::signbit(d.thrust_tr_N), std::signbit(pedal)) << pedal;
      }
      if (std::abs(collective) > 1e-9) {
        EXPECT_EQ(std::signbit(d.thrust_mr_N), std::signbit(collective)) << collective;
      }
    }
  }
}

TEST(InflowTest, SolverConvergesFromAnyStartAndInAxialFlowOfEitherDirection) {
  // a, k as the tail rotor's at hover (kg/m, kg/s); w_b and w_r over climb and descent.
  const double a = 2.0 * 1.225 * std::numbers::pi * 0.13 * 0.13, k = 0.1 * 785.0, eps2 = 1e-4;
  for (double w_b = -40.0; w_b <= 40.0; w_b += 0.5) {
    for (double w_r = -20.0; w_r <= 20.0; w_r += 0.5) {
      for (double start : {-1e3, -5.0, 0.0, 5.0, 1e3}) {
        const double v = model::detail::SolveInflow(a, k, w_b, w_r, 0.0, eps2, start);
        const double flow = w_r - v;
        const double thrust = k * (w_b - v);
        const double momentum = a * v * std::sqrt(flow * flow + eps2);
        ASSERT_NEAR(thrust, momentum, 1e-9 * (std::abs(thrust) + k * 1e-3))
            << "w_b " << w_b << " w_r " << w_r << " start " << start;
      }
    }
  }
  EXPECT_TRUE(std::isnan(model::detail::SolveInflow(a, k, NAN, 0.0, 0.0, eps2, 0.0)));
  EXPECT_EQ(model::detail::SolveInflow(a, 0.0, 1.0, 0.0, 0.0, eps2, 3.0), 0.0);  // stopped rotor
}

}  // namespace
}  // namespace heliadapt::testing
