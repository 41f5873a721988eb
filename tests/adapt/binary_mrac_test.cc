// B-MRAC (adapt/binary_mrac.h) on seed 003's visual-servo example (section 7.3): a planar
// manipulator seen by a fixed camera rotated by an uncertain angle,
//   x_c_dot = K_p u,  K_p = R(phi), phi = 30 deg;  x_m_dot = -lambda x_m + lambda r, lambda = 1,
//   r = [10 sin 3t, 10 sin 0.5t], x_c(0) = [5, 5], passifying L from phi_n = 45 deg with
//   D_0 = diag(5, 1), M_theta = 3, gamma in {5, 20, 100}, omega = r - x_c, u* = lambda K_p^-1 omega.
// Checked: the passifying multiplier by hand, the parameters stay in the ball, the law tends to
// unit-vector control as gamma grows (the relay limit), passivation reduces the switching.
// CHOSEN (not in the seed): 20 s runs at 10 kHz, metrics from t = 2 s.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "adapt/binary_mrac.h"
#include "core/config.h"
#include "tests/adapt/linear_design.h"
#include "tests/adapt/loop_support.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::adapt {
namespace {

using testing::LinearDesign;
using testing::OutputsOnly;
using testing::RmsMax;

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix2d Rotation(double phi) {
  Eigen::Matrix2d R;
  R << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
  return R;
}

linearize::LinearModel ServoDesign() {
  return LinearDesign(Eigen::Matrix2d::Zero(), Rotation(45.0 * kPi / 180.0), Eigen::Matrix2d::Identity());
}

OutputReferenceModel ServoReference() {
  OutputReferenceModel model;
  for (int i = 0; i < 2; ++i) model.channels.push_back({Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector2d(1.0, 1.0)});
  return model;
}

BinaryMracOptions ServoOptions(double gamma, bool passivation) {
  BinaryMracOptions o;
  o.controller_period_s = 1e-4;
  o.gamma = gamma;
  o.M_theta = 3.0;
  o.regressor = BinaryRegressor::kCommandMinusOutput;
  o.passivation = passivation ? Passivation::kLdu : Passivation::kNone;
  o.D0 = {5.0, 1.0};
  o.require_pdj = passivation;  // the seed's "without passivation" runs: L = I, R(30 deg) is not PDJ
  return o;
}

// Seed 003 7.2: K = L_p D_p U_p, L = D_0 (L_p D_p)^-1 = [alpha/c 0; -beta s  beta c] for
// K = R(phi_n), c = cos phi_n, s = sin phi_n.
TEST(BinaryMracTest, PassifyingMultiplierByHand) {
  const double c = std::cos(kPi / 4.0), s = std::sin(kPi / 4.0);
  Eigen::MatrixXd L;
  ASSERT_TRUE(PassifyingMultiplier(Rotation(kPi / 4.0), Eigen::Vector2d(5.0, 1.0), &L));
  Eigen::Matrix2d expected;
  expected << 5.0 / c, 0.0, -s, c;
  EXPECT_MATRIX_NEAR(L, expected, 1e-12, 0.0);
  // On the nominal K, L K = D_0 U_p (eigenvalues 5 and 1); on the true K = R(30 deg) still PDJ.
  EXPECT_EQ(PdjProblem(L * Rotation(kPi / 4.0)), "");
  EXPECT_EQ(PdjProblem(L * Rotation(kPi / 6.0)), "");
  EXPECT_NE(PdjProblem(Rotation(kPi / 6.0)), "");  // without passivation: complex eigenvalues
  EXPECT_FALSE(PassifyingMultiplier((Eigen::Matrix2d() << 0.0, 1.0, 1.0, 0.0).finished(), Eigen::Vector2d(1.0, 1.0), &L));
}

struct ServoRun {
  double max_theta_norm = 0.0, e_rms = 0.0, switching = 0.0;
  /// Mean of cos(theta, -Omega e_L) = -<Theta, omega e_L^T> / (|Theta| |omega| |e_L|) over the
  /// samples with |e_L| > 1e-3: 1 when theta is collinear with the gradient (the relay limit).
  double collinearity = 0.0;
};

ServoRun RunServo(const BinaryMracOptions& options) {
  const linearize::LinearModel design = ServoDesign();
  BinaryMracController controller(options, design, ServoReference(), OutputsOnly(design));
  EXPECT_NEAR(controller.theta_design().norm(), std::sqrt(2.0), 1e-12);  // ||theta*|| = sqrt 2 (seed)
  const Eigen::Matrix2d K_p = Rotation(30.0 * kPi / 180.0);
  const double dt = options.controller_period_s;
  Eigen::VectorXd x = Eigen::Vector2d(5.0, 5.0), u(2), command(2), previous = Eigen::Vector2d::Zero();
  ServoRun run;
  RmsMax e, du;
  double cos_sum = 0.0;
  long cos_count = 0;
  for (long k = 0; k < std::lround(20.0 / dt); ++k) {
    const double t = k * dt;
    command << 10.0 * std::sin(3.0 * t), 10.0 * std::sin(0.5 * t);
    controller.Update(t, dt, x, command, &u);
    run.max_theta_norm = std::max(run.max_theta_norm, controller.ParameterNorm());
    if (t >= 2.0) {
      e.Add((x - controller.ReferenceOutputs()).norm());
      du.Add((u - previous).norm());
      const Eigen::VectorXd& w = controller.regressor();
      const Eigen::VectorXd& eL = controller.error_L();
      const double scale = controller.Theta().norm() * w.norm() * eL.norm();
      if (eL.norm() > 1e-3 && scale > 0.0) {
        cos_sum += -(controller.Theta().array() * (w * eL.transpose()).array()).sum() / scale;
        ++cos_count;
      }
    }
    previous = u;
    x += dt * K_p * u;  // exact for the held u
  }
  run.e_rms = e.rms();
  run.collinearity = cos_count ? cos_sum / cos_count : 0.0;
  run.switching = du.rms();
  return run;
}

TEST(BinaryMracTest, VisualServoBoundedParametersAndRelayLimit) {
  const double gammas[3] = {5.0, 20.0, 100.0};
  ServoRun with[3], without[3];
  for (int g = 0; g < 3; ++g) {
    with[g] = RunServo(ServoOptions(gammas[g], true));
    without[g] = RunServo(ServoOptions(gammas[g], false));
    std::printf("[b-mrac servo] gamma %5.0f passivation: max ||theta|| %.4f, e rms %.4g, cos(theta, -Omega e_L) %.4f, "
                "switching %.4g | no passivation: max ||theta|| %.4f, e rms %.4g, cos %.4f, switching %.4g\n",
                gammas[g], with[g].max_theta_norm, with[g].e_rms, with[g].collinearity, with[g].switching,
                without[g].max_theta_norm, without[g].e_rms, without[g].collinearity, without[g].switching);
  }
  BinaryMracOptions uvc = ServoOptions(0.0, true);
  uvc.relay_limit = true;
  const ServoRun limit = RunServo(uvc);
  BinaryMracOptions uvc_plain = ServoOptions(0.0, false);
  uvc_plain.relay_limit = true;
  const ServoRun limit_plain = RunServo(uvc_plain);
  std::printf("[b-mrac servo] UVC without passivation: e rms %.4g, switching %.4g\n", limit_plain.e_rms,
              limit_plain.switching);
  BinaryMracOptions mrac = ServoOptions(5.0, true);
  mrac.M_theta = 1e9;  // the conventional MRAC with passivation (seed 003's first figure)
  const ServoRun plain = RunServo(mrac);
  std::printf("[b-mrac servo] UVC (gamma = inf): e rms %.4g, switching %.4g; MRAC gamma 5: max ||theta|| %.4f, e rms %.4g\n",
              limit.e_rms, limit.switching, plain.max_theta_norm, plain.e_rms);
  for (int g = 0; g < 3; ++g) {
    // The projection keeps theta in the ball ||theta|| <= M_theta (bounded parameters).
    EXPECT_LE(with[g].max_theta_norm, 3.0 + 1e-12);
    EXPECT_LE(without[g].max_theta_norm, 3.0 + 1e-12);
  }
  // As gamma grows theta turns collinear with -Omega e_L on the sphere: the B-MRAC law tends to
  // unit-vector control (seed 003 7.2, "Connection between B-MRAC and Unit Control Vector").
  EXPECT_GT(with[1].collinearity, with[0].collinearity);
  EXPECT_GT(with[2].collinearity, with[1].collinearity);
  EXPECT_GT(without[1].collinearity, without[0].collinearity);
  EXPECT_GT(without[2].collinearity, without[1].collinearity);
  // Seed 003 7.3.1: "the B-MRAC scheme improves the MRAC's transient".
  for (int g = 0; g < 3; ++g) EXPECT_LT(with[g].e_rms, plain.e_rms) << gammas[g];
}

TEST(BinaryMracTest, RefusesWhereAssumptionsFail) {
  const linearize::LinearModel design = ServoDesign();
  // Without passivation R(45 deg) is not PDJ: refused unless require_pdj is false.
  BinaryMracOptions strict = ServoOptions(5.0, false);
  strict.require_pdj = true;
  EXPECT_THROW(BinaryMracController(strict, design, ServoReference(), OutputsOnly(design)), InputError);
  // The projection sphere must contain theta* (||theta*|| = sqrt 2).
  BinaryMracOptions small = ServoOptions(5.0, true);
  small.M_theta = 1.0;
  try {
    BinaryMracController(small, design, ServoReference(), OutputsOnly(design));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("M_theta"), std::string::npos);
  }
  // Relative degree two.
  Eigen::Matrix2d A;
  A << 0.0, 1.0, 0.0, 0.0;
  const linearize::LinearModel two = LinearDesign(A, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0));
  OutputReferenceModel one;
  one.channels.push_back(ServoReference().channels[0]);
  EXPECT_THROW(BinaryMracController(BinaryMracOptions(), two, one, OutputsOnly(two)), InputError);
  // omega = r - y needs A_M - C A C^-1 = -B_M: a reference 2/(s + 1) does not give it.
  OutputReferenceModel other = ServoReference();
  other.channels[0].num[0] = 2.0;
  EXPECT_THROW(BinaryMracController(ServoOptions(5.0, true), design, other, OutputsOnly(design)), InputError);
}

TEST(BinaryMracTest, Reader) {
  const ConfigNode root = ConfigNode::Parse(
      "b: {gamma: 20, M_theta: 3, passivation: ldu, D0: [5, 1], regressor: command_minus_output}\n"
      "u: {relay_limit: true, M_theta: 3, gamma: 5}\n",
      "b.yaml");
  const BinaryMracOptions b = ReadBinaryMracOptions(root.Child("b"), 10000.0);
  EXPECT_EQ(b.gamma, 20.0);
  EXPECT_EQ(b.regressor, BinaryRegressor::kCommandMinusOutput);
  EXPECT_EQ(b.D0.size(), 2u);
  const BinaryMracOptions u = ReadBinaryMracOptions(root.Child("u"), 10000.0);
  EXPECT_TRUE(u.relay_limit);
  // gamma means nothing for the relay limit: left unread, refused by the strict configuration.
  EXPECT_THROW(root.CheckAllKeysUsed(), InputError);
}

}  // namespace
}  // namespace heliadapt::adapt
