// Known-solution tests of the attitude conversions (heli_model/attitude.h): hand-derived
// quaternions and rotations of single-axis turns, the rotation against the product of the
// elementary ZYX rotations, round trips, the gimbal (theta = +-90 deg) neighbourhood and
// exact derivatives through ceres::Jet.
#include "heli_model/attitude.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/jet.h>

namespace heliadapt::model {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const double kHalfSqrt2 = std::sqrt(0.5);

std::array<double, 4> Quaternion(double phi, double theta, double psi) {
  std::array<double, 4> e;
  EulerToQuaternion(phi, theta, psi, e.data());
  return e;
}

std::array<double, 3> Euler(const std::array<double, 4>& e) {
  std::array<double, 3> euler;
  QuaternionToEuler(e.data(), euler.data());
  return euler;
}

Eigen::Matrix3d Rotation(const std::array<double, 4>& e) {
  const std::array<double, 9> R = QuaternionToRotation(e[0], e[1], e[2], e[3]);
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
}

void ExpectQuaternion(const std::array<double, 4>& e, const std::array<double, 4>& expected, double tol) {
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(e[k], expected[k], tol) << "e" << k;
}

// Single-axis turns by 90 deg: e = [cos 45 deg, sin 45 deg along the axis].
TEST(AttitudeTest, SingleAxisQuaternionsByHand) {
  ExpectQuaternion(Quaternion(0.0, 0.0, 0.0), {1.0, 0.0, 0.0, 0.0}, 0.0);
  ExpectQuaternion(Quaternion(90 * kDeg, 0.0, 0.0), {kHalfSqrt2, kHalfSqrt2, 0.0, 0.0}, 1e-15);
  ExpectQuaternion(Quaternion(0.0, 90 * kDeg, 0.0), {kHalfSqrt2, 0.0, kHalfSqrt2, 0.0}, 1e-15);
  ExpectQuaternion(Quaternion(0.0, 0.0, 90 * kDeg), {kHalfSqrt2, 0.0, 0.0, kHalfSqrt2}, 1e-15);
  // Roll 30 deg: [cos 15 deg, sin 15 deg, 0, 0].
  ExpectQuaternion(Quaternion(30 * kDeg, 0.0, 0.0), {std::cos(15 * kDeg), std::sin(15 * kDeg), 0.0, 0.0}, 1e-15);
}

// Where the body axes point in NED (the columns of R_NB), by hand.
TEST(AttitudeTest, SingleAxisRotationsByHand) {
  EXPECT_TRUE(Rotation(Quaternion(0.0, 0.0, 0.0)).isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  // Yaw 90 deg: the nose points east, the right wing south.
  const Eigen::Matrix3d yaw = Rotation(Quaternion(0.0, 0.0, 90 * kDeg));
  EXPECT_TRUE(yaw.col(0).isApprox(Eigen::Vector3d(0, 1, 0), 1e-15)) << yaw;
  EXPECT_TRUE(yaw.col(1).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-15)) << yaw;
  // Pitch 90 deg: the nose points up (negative NED z).
  const Eigen::Matrix3d pitch = Rotation(Quaternion(0.0, 90 * kDeg, 0.0));
  EXPECT_TRUE(pitch.col(0).isApprox(Eigen::Vector3d(0, 0, -1), 1e-15)) << pitch;
  // Roll 90 deg (right wing down): the right wing points down.
  const Eigen::Matrix3d roll = Rotation(Quaternion(90 * kDeg, 0.0, 0.0));
  EXPECT_TRUE(roll.col(1).isApprox(Eigen::Vector3d(0, 0, 1), 1e-15)) << roll;
  // Pitch 30 deg at heading 90 deg: nose [c(theta) c(psi), c(theta) s(psi), -s(theta)] = [0, 0.866, -0.5].
  const Eigen::Matrix3d climb_east = Rotation(Quaternion(0.0, 30 * kDeg, 90 * kDeg));
  EXPECT_NEAR(climb_east(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(climb_east(1, 0), std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_NEAR(climb_east(2, 0), -0.5, 1e-15);
}

// R_NB = Rz(psi) Ry(theta) Rx(phi) from the elementary rotations, at attitudes of every quadrant.
TEST(AttitudeTest, RotationIsTheZyxProduct) {
  for (double phi : {-2.5, -0.3, 0.0, 0.7, 3.0}) {
    for (double theta : {-1.4, -0.2, 0.0, 0.5, 1.5}) {
      for (double psi : {-3.1, -1.0, 0.0, 0.4, 2.2}) {
        const Eigen::Matrix3d expected = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                          Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                             .toRotationMatrix();
        const Eigen::Matrix3d R = Rotation(Quaternion(phi, theta, psi));
        EXPECT_LT((R - expected).cwiseAbs().maxCoeff(), 4e-15) << phi << " " << theta << " " << psi;
      }
    }
  }
}

TEST(AttitudeTest, RotationOfANonUnitQuaternionScalesByTheSquaredNorm) {
  const std::array<double, 4> e = Quaternion(0.3, -0.4, 1.1);
  const std::array<double, 4> twice = {2 * e[0], 2 * e[1], 2 * e[2], 2 * e[3]};
  EXPECT_TRUE(Rotation(twice).isApprox(4.0 * Rotation(e), 1e-15));
}

TEST(AttitudeTest, EulerRoundTrip) {
  for (double phi : {-3.0, -1.0, -0.2, 0.0, 0.4, 1.2, 3.0}) {
    for (double theta : {-1.5, -1.2, -0.1, 0.0, 0.3, 1.1, 1.5}) {
      for (double psi : {-3.1, -0.5, 0.0, 2.0, 3.1}) {
        const std::array<double, 4> e = Quaternion(phi, theta, psi);
        EXPECT_NEAR(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3], 1.0, 1e-15);
        const std::array<double, 3> back = Euler(e);
        EXPECT_NEAR(back[0], phi, 1e-12);
        EXPECT_NEAR(back[1], theta, 1e-12);
        EXPECT_NEAR(back[2], psi, 1e-12);
      }
    }
  }
}

// QuaternionToEuler normalises and does not see the sign; UnitQuaternionToEuler takes e as given.
TEST(AttitudeTest, NormAndSignOfTheQuaternion) {
  const std::array<double, 4> e = Quaternion(0.2, -0.3, 2.5);
  const std::array<double, 4> scaled = {-1.7 * e[0], -1.7 * e[1], -1.7 * e[2], -1.7 * e[3]};
  const std::array<double, 3> back = Euler(scaled);
  EXPECT_NEAR(back[0], 0.2, 1e-12);
  EXPECT_NEAR(back[1], -0.3, 1e-12);
  EXPECT_NEAR(back[2], 2.5, 1e-12);
  std::array<double, 3> unit;
  UnitQuaternionToEuler(e.data(), unit.data());
  EXPECT_NEAR(unit[1], -0.3, 1e-12);
  UnitQuaternionToEuler(scaled.data(), unit.data());
  EXPECT_GT(std::abs(unit[1] + 0.3), 0.1) << "a non-unit quaternion is not normalised";
}

TEST(AttitudeTest, ZeroQuaternionIsABrokenInvariant) {
  const double zero[4] = {0.0, 0.0, 0.0, 0.0};
  double euler[3];
  EXPECT_DEATH(QuaternionToEuler(zero, euler), "zero attitude quaternion");
}

// At theta = +-90 deg only phi - psi (theta > 0) or phi + psi (theta < 0) is defined; eq. (b)
// returns theta and finite phi, psi there (not that combination).
TEST(AttitudeTest, AtTheGimbalThetaIsFound) {
  // By hand: phi = theta = psi = 90 deg is e = [sqrt(1/2), 0, sqrt(1/2), 0], a pure pitch up.
  ExpectQuaternion(Quaternion(90 * kDeg, 90 * kDeg, 90 * kDeg), {kHalfSqrt2, 0.0, kHalfSqrt2, 0.0}, 1e-15);
  for (double theta : {90 * kDeg, -90 * kDeg}) {
    const std::array<double, 3> back = Euler(Quaternion(0.5, theta, -0.8));
    EXPECT_NEAR(back[1], theta, 1e-7);
    EXPECT_TRUE(std::isfinite(back[0]) && std::isfinite(back[2]));
  }
  // A quaternion a rounding past unit with 2 (e0 e2 - e1 e3) > 1: theta is 90 deg, not NaN.
  const double past_unit[4] = {kHalfSqrt2 * (1 + 1e-12), 0.0, kHalfSqrt2 * (1 + 1e-12), 0.0};
  double euler[3];
  UnitQuaternionToEuler(past_unit, euler);
  EXPECT_EQ(euler[1], kPi / 2);
}

// Near the gimbal the angles are still recovered, with the accuracy eq. (b) leaves there
// (about 1e-16 / cos(theta)).
TEST(AttitudeTest, RoundTripNearTheGimbal) {
  for (double offset : {1e-3, 1e-5}) {
    for (double sign : {1.0, -1.0}) {
      const double theta = sign * (kPi / 2 - offset);
      const std::array<double, 3> back = Euler(Quaternion(0.6, theta, -2.0));
      const double tol = 1e-14 / offset;
      EXPECT_NEAR(back[0], 0.6, tol) << theta;
      EXPECT_NEAR(back[1], theta, tol) << theta;
      EXPECT_NEAR(back[2], -2.0, tol) << theta;
    }
  }
}

// Through ceres::Jet: de/d(phi, theta, psi) at zero is half the unit vectors; the round trip's
// Jacobian is the identity.
TEST(AttitudeTest, JetDerivatives) {
  using Jet = ceres::Jet<double, 3>;
  Jet zero[3] = {Jet(0.0, 0), Jet(0.0, 1), Jet(0.0, 2)};
  Jet e[4];
  EulerToQuaternion(zero[0], zero[1], zero[2], e);
  for (int k = 1; k < 4; ++k) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(e[k].v[j], j == k - 1 ? 0.5 : 0.0, 1e-15) << k << " " << j;
  }
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(e[0].v[j], 0.0, 1e-15);

  Jet angles[3] = {Jet(0.4, 0), Jet(-0.7, 1), Jet(2.1, 2)};
  EulerToQuaternion(angles[0], angles[1], angles[2], e);
  Jet back[3];
  QuaternionToEuler(e, back);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(back[k].a, angles[k].a, 1e-12);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(back[k].v[j], k == j ? 1.0 : 0.0, 1e-12) << k << " " << j;
  }
}

}  // namespace
}  // namespace heliadapt::model
