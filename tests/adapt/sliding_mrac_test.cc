// VS-MRAC, UV-MRAC and smooth sliding control (adapt/sliding_mrac.h) on the seeds' examples:
//   - the MRC ideal parameters of the output-feedback regressor by hand (known solution);
//   - seed 003 4.4.2 (Hsu and Costa 1989, case 3): the uncertain nonlinear time-varying plant
//     with and without the unmodelled dynamics (epsilon = 0 and 0.02);
//   - the relative-degree-two VS-MRAC with a lead filter (seed 003 4.4.1, 5.1: the 1-d.o.f.
//     ROV model q_ddot = K (u + d)), whose residual error shrinks with tau;
//   - seed 002 9.4.1: the first-order plant with the lightly damped actuator (omega_n = 240
//     rad/s, zeta = 0.025), relay VS-MRAC against SSC;
//   - UV-MRAC on the two-channel visual-servo plant of seed 003 7.3;
//   - the assumptions refused, the readers, no allocation per sample.
// Values the seeds do not give are CHOSEN where they are set, and every figure is printed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "adapt/binary_mrac.h"
#include "adapt/sliding_mrac.h"
#include "core/config.h"
#include "tests/adapt/linear_design.h"
#include "tests/adapt/loop_support.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::adapt {
namespace {

using testing::LinearDesign;
using testing::OutputsOnly;
using testing::RmsMax;
using testing::Rk4Step;

constexpr double kPi = 3.14159265358979323846;

// Hsu and Costa's case 3 linearized at the origin with a(t) = 0: x1_dot = x2,
// x2_dot = sign x1 - 2 x2 + u (sign +1 as seeds 002/003 print sin x1, -1 as the scan of the paper),
// y = 6 x1 + x2: G(s) = (s + 6) / (s^2 + 2 s - sign), relative degree one.
linearize::LinearModel HsuDesign(double sign) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, sign, -2.0;
  return LinearDesign(A, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(6.0, 1.0));
}

OutputReferenceModel FirstOrder(double a, double gain, int channels = 1) {
  OutputReferenceModel model;
  for (int i = 0; i < channels; ++i) model.channels.push_back({Eigen::VectorXd::Constant(1, gain), Eigen::Vector2d(a, 1.0)});
  return model;
}

// D_p C + k_p N_p D = D_p r_q - N_p Lambda_0 R_m with r_q = s + 1, M = 1/(s + 2): by hand
// (docs/mrac_family.md) theta* = [c0, d0, d1, theta_r] = [-5, -3, -1, 1] for s = +1 and
// [-5, -1, -1, 1] for s = -1 (in Hsu's basis [u/(s+1), y/(s+1), y, r] the latter is
// [-5, 0, -1, 1]).
TEST(SlidingMracTest, SisoIdealParametersByHand) {
  const Eigen::VectorXd r_q = Eigen::Vector2d(1.0, 1.0);
  const TransferFunction M{Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector2d(2.0, 1.0)};
  const Eigen::VectorXd plus = SisoIdealParameters(SisoPlantFromDesign(HsuDesign(1.0), "test"), M, r_q);
  const Eigen::VectorXd minus = SisoIdealParameters(SisoPlantFromDesign(HsuDesign(-1.0), "test"), M, r_q);
  EXPECT_MATRIX_NEAR(plus, Eigen::Vector4d(-5.0, -3.0, -1.0, 1.0), 1e-10, 0.0);
  EXPECT_MATRIX_NEAR(minus, Eigen::Vector4d(-5.0, -1.0, -1.0, 1.0), 1e-10, 0.0);
  // The same plant given as its transfer function (s + 6) / (s^2 + 2 s - 1).
  const TransferFunction G{Eigen::Vector2d(6.0, 1.0), Eigen::Vector3d(-1.0, 2.0, 1.0)};
  const linearize::LinearModel from_tf = DesignFromTransferFunction(G, "u", "y");
  const SisoPlant plant = SisoPlantFromDesign(from_tf, "test");
  EXPECT_EQ(plant.relative_degree, 1);
  EXPECT_NEAR(plant.k_p, 1.0, 1e-12);
  EXPECT_MATRIX_NEAR(SisoIdealParameters(plant, M, r_q), plus, 1e-10, 0.0);
  EXPECT_THROW(DesignFromTransferFunction({Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)}, "u", "y"),
               InputError);
}

// With no relay (delta = 0, zero bounds) the law is the fixed MRC u = theta*^T omega, which on
// the design plant itself makes e decay to zero in continuous time: the regressor bank and theta*
// agree. Sampled, the measured y is held over the period, so the error is of order dt (checked:
// ten times smaller at a ten times faster rate).
double IdealMrcError(double dt) {
  const linearize::LinearModel design = HsuDesign(1.0);
  SlidingMracOptions o;
  o.controller_period_s = dt;
  o.delta = 0.0;
  o.bound_scale = o.bound_offset = 0.0;
  SlidingMracController controller(o, design, FirstOrder(2.0, 1.0), OutputsOnly(design));
  Eigen::VectorXd x = Eigen::Vector2d(0.3, 0.0), y(1), u(1), command(1);
  double late = 0.0;
  for (long k = 0; k < std::lround(20.0 / dt); ++k) {
    const double t = k * dt;
    command[0] = std::sin(t) + 0.5 * std::sin(2.7 * t);
    y[0] = design.C.row(0).dot(x);
    controller.Update(t, dt, y, command, &u);
    if (t > 15.0) late = std::max(late, std::abs(y[0] - controller.ReferenceOutputs()[0]));
    Rk4Step([&](const Eigen::VectorXd& s, Eigen::VectorXd* sdot) { *sdot = design.A * s + design.B * u[0]; }, dt, &x);
  }
  return late;
}

TEST(SlidingMracTest, IdealMrcMatchesTheReferenceModel) {
  const double coarse = IdealMrcError(1e-3), fine = IdealMrcError(1e-4);
  std::printf("[mrc-ideal] max |e| over t in [15, 20] s: dt 1e-3 -> %.3g, dt 1e-4 -> %.3g (ratio %.1f)\n", coarse,
              fine, coarse / fine);
  EXPECT_LT(fine, 1e-4);
  EXPECT_GT(coarse / fine, 8.0);
}

struct HsuRun {
  double reach_s = -1.0;   ///< first time from which |e| < 0.05 holds to the end
  double max_e_late = 0.0;  ///< max |e| over t in [1, 4] s
  double u_switch_rms = 0.0;  ///< rms of the sample-to-sample change of u over [1, 4] s
  double max_e = 0.0;
};

// Seed 003 4.4.2, case 3: x1_dot = (1 + a(t)) x2, x2_dot = sin x1 - 2 sin x2 + d(t) + u,
// epsilon z_dot = 6 x1 + x2 - z, y = z (y = 6 x1 + x2 when epsilon = 0); y_m_dot = -2 y_m + r.
// From the figure captions: x1(0) = 1, delta = 10, a(t) = +-0.5 square wave of period 0.1 s,
// |d(t)| < 5, r(t) = +-6 square wave of frequency 0.5 (Hz read: period 2 s).
// CHOSEN: d(t) = 2.5 sin 5t + 2.5 sin(13.7 t + 1) (the seed's "coloured noise" is not given),
// the regressor filter pole 1 (the caption's "a = 1"), Hsu's nominal u_nom = 0 and bounds
// theta_bar = 2 |theta*| + 1 of the linearized design, the plant's sin x1 with the slides' sign,
// 10 kHz.
HsuRun RunHsu(double epsilon, bool vs_mrac, double gamma = 0.0) {
  const linearize::LinearModel design = HsuDesign(1.0);
  const double dt = 1e-4;
  std::unique_ptr<Controller> controller;
  if (vs_mrac) {
    SlidingMracOptions o;
    o.controller_period_s = dt;
    o.nominal = NominalControl::kZero;
    o.delta = 10.0;
    o.bound_scale = 2.0;
    o.bound_offset = 1.0;
    controller = std::make_unique<SlidingMracController>(o, design, FirstOrder(2.0, 1.0), OutputsOnly(design));
  } else {
    // Conventional MRAC on the same regressor: B-MRAC without an active projection.
    BinaryMracOptions o;
    o.controller_period_s = dt;
    o.gamma = gamma;
    o.M_theta = 1e9;
    controller = std::make_unique<BinaryMracController>(o, design, FirstOrder(2.0, 1.0), OutputsOnly(design));
  }
  Eigen::VectorXd x = Eigen::Vector3d(1.0, 0.0, 6.0), y(1), u(1), command(1);
  HsuRun run;
  RmsMax du;
  double previous_u = 0.0, last_outside = 0.0;
  const long steps = std::lround(4.0 / dt);
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    command[0] = std::fmod(t, 2.0) < 1.0 ? 6.0 : -6.0;
    const double a = std::fmod(t, 0.1) < 0.05 ? 0.5 : -0.5;
    const double d = 2.5 * std::sin(5.0 * t) + 2.5 * std::sin(13.7 * t + 1.0);
    y[0] = epsilon > 0.0 ? x[2] : 6.0 * x[0] + x[1];
    controller->Update(t, dt, y, command, &u);
    const double e = y[0] - controller->ReferenceOutputs()[0];
    run.max_e = std::max(run.max_e, std::abs(e));
    if (std::abs(e) >= 0.05) last_outside = t;
    if (t >= 1.0) {
      run.max_e_late = std::max(run.max_e_late, std::abs(e));
      du.Add(u[0] - previous_u);
    }
    previous_u = u[0];
    Rk4Step(
        [&](const Eigen::VectorXd& s, Eigen::VectorXd* sdot) {
          (*sdot)[0] = (1.0 + a) * s[1];
          (*sdot)[1] = std::sin(s[0]) - 2.0 * std::sin(s[1]) + d + u[0];
          (*sdot)[2] = epsilon > 0.0 ? (6.0 * s[0] + s[1] - s[2]) / epsilon : 0.0;
        },
        dt, &x);
  }
  run.reach_s = last_outside;
  run.u_switch_rms = du.rms();
  return run;
}

TEST(SlidingMracTest, HsuCostaCase3WithAndWithoutUnmodelledDynamics) {
  const HsuRun ideal = RunHsu(0.0, true);
  const HsuRun parasitic = RunHsu(0.02, true);
  const HsuRun mrac = RunHsu(0.0, false, 10.0);
  std::printf("[hsu-case3] VS-MRAC eps=0:    |e| < 0.05 from %.3f s, max |e| [1,4] s %.4f, u switching rms %.2f\n",
              ideal.reach_s, ideal.max_e_late, ideal.u_switch_rms);
  std::printf("[hsu-case3] VS-MRAC eps=0.02: |e| < 0.05 from %.3f s, max |e| [1,4] s %.4f, u switching rms %.2f\n",
              parasitic.reach_s, parasitic.max_e_late, parasitic.u_switch_rms);
  std::printf("[hsu-case3] MRAC gamma=10 eps=0: |e| < 0.05 from %.3f s, max |e| [1,4] s %.4f, max |e| %.3f\n",
              mrac.reach_s, mrac.max_e_late, mrac.max_e);
  // Seed 003 4.4.1: for n* = 1 the output error becomes zero in finite time (sliding); the
  // sampled relay leaves a switching of order rho dt.
  EXPECT_LT(ideal.reach_s, 1.0);
  EXPECT_LT(ideal.max_e_late, 0.05);
  // With the parasitic pole the relay loop has relative degree two: no ideal sliding, a
  // chattering residual, but the error stays bounded and small against r = +-6.
  EXPECT_GT(parasitic.max_e_late, ideal.max_e_late);
  EXPECT_LT(parasitic.max_e_late, 1.0);
  // VS-MRAC's transient against the conventional (integral) adaptive law on the same plant.
  EXPECT_LT(ideal.reach_s, mrac.reach_s);
}

// Seed 003 5.1: the 1-d.o.f. ROV coordinate q_ddot = K (u + d), relative degree two, with the
// lead filter L = s + 1 and the averaging filter 1/(tau s + 1); M = 1/(s + 1)^2 (ML = 1/(s + 1)
// SPR). CHOSEN: K = 1.5 against the design's 1, d = 0.5 sin t, r a 0.2 Hz square wave of +-1,
// 100 kHz: the theorem's O(tau) residual is a continuous-time result, and a sampled relay adds a
// floor that grows as tau approaches the period (measured at 10 kHz: tau 0.05, 0.02, 0.01,
// 0.005, 0.002 s give 0.0226, 0.0108, 0.0087, 0.0115, 0.0253; at 100 kHz 0.0218, 0.0090, 0.0048,
// 0.0030, 0.0031; docs/mrac_family.md), so dt << tau here.
double RunLead(double tau) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, 0.0, 0.0;
  const linearize::LinearModel design = LinearDesign(A, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0));
  SlidingMracOptions o;
  o.controller_period_s = 1e-5;
  o.lead_poles_rad_s = {1.0};
  o.averaging_time_constant_s = tau;
  o.delta = 1.0;
  o.bound_scale = 1.0;
  o.bound_offset = 0.5;
  OutputReferenceModel M;
  M.channels.push_back({Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector3d(1.0, 2.0, 1.0)});
  SlidingMracController controller(o, design, M, OutputsOnly(design));
  EXPECT_EQ(controller.relative_degree(), 2);
  Eigen::VectorXd x = Eigen::Vector2d(0.5, 0.0), y(1), u(1), command(1);
  RmsMax late;
  const double dt = 1e-5;
  for (long k = 0; k < std::lround(15.0 / dt); ++k) {
    const double t = k * dt;
    command[0] = std::fmod(t, 5.0) < 2.5 ? 1.0 : -1.0;
    y[0] = x[0];
    controller.Update(t, dt, y, command, &u);
    if (t >= 10.0) late.Add(y[0] - controller.ReferenceOutputs()[0]);
    const double d = 0.5 * std::sin(t);
    Rk4Step([&](const Eigen::VectorXd& s, Eigen::VectorXd* sdot) { *sdot << s[1], 1.5 * (u[0] + d); }, dt, &x);
  }
  return late.rms();
}

TEST(SlidingMracTest, RelativeDegreeTwoResidualShrinksWithTau) {
  const double coarse = RunLead(0.02), fine = RunLead(0.005);
  std::printf("[vs-mrac n*=2] e rms over [10, 15] s at 100 kHz: tau 0.02 -> %.4g, tau 0.005 -> %.4g (ratio %.2f)\n", coarse, fine,
              coarse / fine);
  // Seed 003 4.4.4 Theorem 2: a residual set of order tau.
  EXPECT_LT(fine, coarse);
  EXPECT_LT(coarse, 0.1);
}

struct ActuatorRun {
  double e_rms = 0.0, actuator_rate_rms = 0.0;
};

// Seed 002 9.4.1: G(s) = K_p / (s + 1) * w_n^2 / (s^2 + 2 zeta w_n s + w_n^2), w_n = 240 rad/s,
// zeta = 0.025, the design knowing only K_p / (s + 1). CHOSEN: K_p = 1, M = 2 / (s + 2),
// r = sin t + 0.5 sin 3t, bounds 0.5 |theta*| + 0.1, delta 0.2, tau = 0.02 s, 10 kHz.
ActuatorRun RunActuator(bool smooth) {
  const linearize::LinearModel design =
      LinearDesign(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
                   Eigen::MatrixXd::Constant(1, 1, 1.0));
  SlidingMracOptions o;
  o.controller_period_s = 1e-4;
  o.delta = 0.2;
  o.bound_scale = 0.5;
  o.bound_offset = 0.1;
  o.smooth = smooth;
  o.averaging_time_constant_s = 0.02;
  SlidingMracController controller(o, design, FirstOrder(2.0, 2.0), OutputsOnly(design));
  const double wn = 240.0, zeta = 0.025;
  // States: y, actuator output a, its rate.
  Eigen::VectorXd x = Eigen::Vector3d::Zero(), y(1), u(1), command(1);
  RmsMax e, rate;
  for (long k = 0; k < 100000; ++k) {
    const double t = k * 1e-4;
    command[0] = std::sin(t) + 0.5 * std::sin(3.0 * t);
    y[0] = x[0];
    controller.Update(t, 1e-4, y, command, &u);
    if (t >= 5.0) {
      e.Add(y[0] - controller.ReferenceOutputs()[0]);
      rate.Add(x[2]);
    }
    Rk4Step([&](const Eigen::VectorXd& s, Eigen::VectorXd* sdot) {
      *sdot << -s[0] + s[1], s[2], wn * wn * (u[0] - s[1]) - 2.0 * zeta * wn * s[2];
    }, 1e-4, &x);
  }
  return {e.rms(), rate.rms()};
}

TEST(SlidingMracTest, SmoothSlidingAlleviatesChatteringOfTheResonantActuator) {
  const ActuatorRun relay = RunActuator(false), ssc = RunActuator(true);
  std::printf("[seed002 actuator] VS-MRAC: e rms %.4g, actuator rate rms %.4g; SSC: e rms %.4g, rate rms %.4g "
              "(e ratio %.1f, rate ratio %.1f)\n",
              relay.e_rms, relay.actuator_rate_rms, ssc.e_rms, ssc.actuator_rate_rms, relay.e_rms / ssc.e_rms,
              relay.actuator_rate_rms / ssc.actuator_rate_rms);
  // Seed 002 9.2-9.4: the prediction-error loop with the averaging filter alleviates chattering.
  EXPECT_LT(ssc.actuator_rate_rms, relay.actuator_rate_rms);
  EXPECT_LT(ssc.e_rms, relay.e_rms);
}

// UV-MRAC (seed 003 6.1.1) on the visual-servo plant of seed 003 7.3: x_c_dot = K_p u,
// K_p the rotation by phi = 30 deg, designed with phi_n = 45 deg; y_m_dot = -y_m + r.
TEST(SlidingMracTest, UnitVectorMracOnTheVisualServo) {
  const auto rotation = [](double phi) {
    Eigen::Matrix2d R;
    R << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    return R;
  };
  const linearize::LinearModel design =
      LinearDesign(Eigen::Matrix2d::Zero(), rotation(45.0 * kPi / 180.0), Eigen::Matrix2d::Identity());
  SlidingMracOptions o;
  o.controller_period_s = 1e-4;
  o.delta = 0.5;
  o.bound_scale = 1.0;
  o.bound_offset = 0.1;
  SlidingMracController controller(o, design, FirstOrder(1.0, 1.0, 2), OutputsOnly(design));
  EXPECT_EQ(controller.name(), "uv_mrac");
  const Eigen::Matrix2d K_p = rotation(30.0 * kPi / 180.0);
  Eigen::VectorXd x = Eigen::Vector2d(5.0, 5.0), u(2), command(2);
  double late = 0.0;
  for (long k = 0; k < 100000; ++k) {
    const double t = k * 1e-4;
    command << 10.0 * std::sin(3.0 * t), 10.0 * std::sin(0.5 * t);
    controller.Update(t, 1e-4, x, command, &u);
    if (t >= 2.0) late = std::max(late, (x - controller.ReferenceOutputs()).norm());
    x += 1e-4 * K_p * u;  // exact for the held u
  }
  std::printf("[uv-mrac visual servo] max ||e|| over [2, 10] s: %.4g\n", late);
  EXPECT_LT(late, 0.05);
}

TEST(SlidingMracTest, RefusesWhereAssumptionsFail) {
  const auto expect_refusal = [](const auto& make, const std::string& needle) {
    try {
      make();
      ADD_FAILURE() << "no InputError (" << needle << ")";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  SlidingMracOptions o;
  // Non-minimum phase: y = -6 x1 + x2 has its zero at +6.
  Eigen::Matrix2d A;
  A << 0.0, 1.0, 1.0, -2.0;
  const linearize::LinearModel nmp = LinearDesign(A, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(-6.0, 1.0));
  expect_refusal([&] { SlidingMracController(o, nmp, FirstOrder(2.0, 1.0), OutputsOnly(nmp)); }, "minimum phase");
  // Relative degree two without its lead pole; a reference of the wrong relative degree.
  const linearize::LinearModel two = LinearDesign(A, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0));
  OutputReferenceModel M2;
  M2.channels.push_back({Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector3d(1.0, 2.0, 1.0)});
  expect_refusal([&] { SlidingMracController(o, two, M2, OutputsOnly(two)); }, "lead poles");
  expect_refusal([&] { SlidingMracController(o, two, FirstOrder(2.0, 1.0), OutputsOnly(two)); }, "relative degree");
  // W_M L not SPR: M = 1/(s+1)^2 with the lead pole 5 (SPR needs alpha <= 2).
  SlidingMracOptions lead = o;
  lead.lead_poles_rad_s = {5.0};
  expect_refusal([&] { SlidingMracController(lead, two, M2, OutputsOnly(two)); }, "positive real");
  // The sign of the high-frequency gain: S_p of the wrong sign.
  const linearize::LinearModel hsu = HsuDesign(1.0);
  SlidingMracOptions sign = o;
  sign.S_p = Eigen::MatrixXd::Constant(1, 1, -1.0);
  expect_refusal([&] { SlidingMracController(sign, hsu, FirstOrder(2.0, 1.0), OutputsOnly(hsu)); }, "Hurwitz");
  // Non-square.
  const linearize::LinearModel wide =
      LinearDesign(A, Eigen::Matrix2d::Identity(), Eigen::RowVector2d(1.0, 0.0));
  expect_refusal([&] { SlidingMracController(o, wide, FirstOrder(2.0, 1.0), OutputsOnly(wide)); }, "square");
  // The plant does not measure the tracked output.
  PlantInterface blind = OutputsOnly(hsu);
  blind.outputs = SignalLayout({{"other", "1", ""}});
  expect_refusal([&] { SlidingMracController(o, hsu, FirstOrder(2.0, 1.0), blind); }, "not a measured plant output");
}

TEST(SlidingMracTest, ReadersAndNoAllocation) {
  const ConfigNode root = ConfigNode::Parse(R"(
law: {delta: 10, nominal: zero, bound_scale: 2, bound_offset: 1, filter_pole: 1, smooth: true,
      averaging_time_constant: 0.02, lead_poles: [1.0]}
reference: [{num: [1], den: [1, 2]}, {first_order: 3}]
)",
                                            "vs.yaml");
  const SlidingMracOptions o = ReadSlidingMracOptions(root.Child("law"), 10000.0);
  EXPECT_EQ(o.delta, 10.0);
  EXPECT_EQ(o.nominal, NominalControl::kZero);
  EXPECT_TRUE(o.smooth);
  EXPECT_EQ(o.lead_poles_rad_s.size(), 1u);
  EXPECT_EQ(o.controller_period_s, 1e-4);
  const OutputReferenceModel M = ReadOutputReferenceModel(root.Child("reference"), 2);
  EXPECT_MATRIX_NEAR(M.channels[0].den, Eigen::Vector2d(2.0, 1.0), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(M.channels[1].num, Eigen::VectorXd::Constant(1, 3.0), 0.0, 0.0);
  EXPECT_NO_THROW(root.CheckAllKeysUsed());
  EXPECT_THROW(ReadOutputReferenceModel(root.Child("reference"), 1), InputError);
  const ConfigNode bad = ConfigNode::Parse("r: [{num: [1], den: [1, -2]}]\n", "bad.yaml");
  EXPECT_THROW(ReadOutputReferenceModel(bad.Child("r"), 1), InputError);

  const linearize::LinearModel hsu = HsuDesign(1.0);
  SlidingMracOptions smooth;
  smooth.smooth = true;
  SlidingMracController controller(smooth, hsu, FirstOrder(2.0, 1.0), OutputsOnly(hsu));
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 0.2), command = Eigen::VectorXd::Constant(1, 1.0), u(1);
  controller.Update(0.0, 1e-3, y, command, &u);
  const long before = heliadapt::testing::AllocationCount();
  for (int k = 1; k < 100; ++k) controller.Update(k * 1e-3, 1e-3, y, command, &u);
  EXPECT_EQ(heliadapt::testing::AllocationCount(), before);
}

}  // namespace
}  // namespace heliadapt::adapt
