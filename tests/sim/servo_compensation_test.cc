#include "sim/servo_compensation.h"

#include <cmath>
#include <complex>
#include <memory>

#include <gtest/gtest.h>

namespace heliadapt::sim {
namespace {

using Complex = std::complex<double>;

// Puts out a demand set by the test.
class DemandController : public adapt::Controller {
 public:
  std::string name() const override { return "demand"; }
  const SignalLayout& commanded_outputs() const override { return tracked_; }
  int num_parameters() const override { return 0; }
  int num_filter_states() const override { return 0; }
  void Reset() override {}
  void Update(double, double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    u->setConstant(demand);
  }
  double demand = 0.0;

 private:
  SignalLayout tracked_;
};

ServoCompensationOptions XCell60Lead(double pole_rad_s) {
  ServoCompensationOptions o;
  o.servo_omega_n_rad_s = 38.23;  // xcell60.yaml (Kahn)
  o.servo_zeta = 0.512;
  o.pole_rad_s = pole_rad_s;
  return o;
}

Complex Evaluate(const Biquad& q, Complex z) {
  const Complex zi = 1.0 / z;
  return (q.b0 + q.b1 * zi + q.b2 * zi * zi) / (1.0 + q.a1 * zi + q.a2 * zi * zi);
}

TEST(ServoLeadBiquad, UnityDcGainAndExactAtTheServoFrequency) {
  const ServoCompensationOptions o = XCell60Lead(400.0);
  const double dt = 1e-3, wn = o.servo_omega_n_rad_s, wf = o.pole_rad_s;
  const Biquad q = ServoLeadBiquad(o, dt);
  EXPECT_NEAR(std::abs(Evaluate(q, 1.0) - 1.0), 0.0, 1e-12);
  // Prewarped at wn: the discrete lead equals C(j wn) there.
  const Complex s(0.0, wn);
  const Complex analog = (s * s + 2.0 * o.servo_zeta * wn * s + wn * wn) / (wn * wn) * wf * wf / ((s + wf) * (s + wf));
  EXPECT_NEAR(std::abs(Evaluate(q, std::exp(s * dt)) - analog), 0.0, 1e-12);
  // High-frequency gain (wf / wn)^2 compressed by the bilinear map at Nyquist: finite, > 1.
  EXPECT_GT(std::abs(Evaluate(q, -1.0)), 1.0);
}

TEST(ServoLeadBiquad, ValidateNamesTheField) {
  ServoCompensationOptions o = XCell60Lead(400.0);
  EXPECT_EQ(o.Validate(), "");
  o.pole_rad_s = 0.0;
  EXPECT_NE(o.Validate().find("pole"), std::string::npos);
  o = XCell60Lead(400.0);
  o.servo_omega_n_rad_s = -1.0;
  EXPECT_NE(o.Validate().find("servo_omega_n"), std::string::npos);
}

// The servo of the helicopter model (x'' = wn^2 (u - x) - 2 zeta wn x'), integrated finely,
// driven at 1 kHz by the wrapper: a unit step in demand must give the critically damped
// wf^2 / (s + wf)^2 response, and the bare servo must not (so the test can fail).
double ServoStepError(bool compensated, double pole_rad_s) {
  const ServoCompensationOptions o = XCell60Lead(pole_rad_s);
  auto inner = std::make_unique<DemandController>();
  DemandController* demand = inner.get();
  std::unique_ptr<adapt::Controller> controller;
  if (compensated) {
    controller = std::make_unique<ServoCompensatedController>(std::move(inner), o, 1);
  } else {
    controller = std::move(inner);
  }
  const double dt = 1e-3, h = 1e-5, wn = o.servo_omega_n_rad_s, z = o.servo_zeta, wf = o.pole_rad_s;
  double x = 0.0, v = 0.0, worst = 0.0;
  Eigen::VectorXd u(1), y(1), command(0);
  demand->demand = 0.0;
  controller->Update(0.0, dt, y, command, &u);  // at rest at 0
  demand->demand = 1.0;
  for (int k = 0; k < 600; ++k) {
    const double t = k * dt;
    controller->Update(t, dt, y, command, &u);
    for (int j = 0; j < 100; ++j) {  // semi-implicit Euler, h = 10 us: far below 1 / wf
      v += h * (wn * wn * (u[0] - x) - 2.0 * z * wn * v);
      x += h * v;
    }
    const double t_end = t + dt;
    const double ideal = 1.0 - (1.0 + wf * t_end) * std::exp(-wf * t_end);
    worst = std::max(worst, std::abs(x - ideal));
  }
  EXPECT_NEAR(x, 1.0, 1e-3);
  return worst;
}

TEST(ServoCompensatedController, MakesTheServoLookCriticallyDampedAtThePole) {
  // Measured: largest deviation from 1 - (1 + wf t) exp(-wf t) over 0.6 s: 0.005 with the lead
  // at 400 rad/s and 1 kHz (the hold's delay), 0.86 for the bare servo.
  const double with_lead = ServoStepError(true, 400.0);
  const double bare = ServoStepError(false, 400.0);
  EXPECT_LT(with_lead, 0.02);
  EXPECT_GT(bare, 0.5);
}

TEST(ServoCompensatedController, StartsAtRestAndCountsItsStates) {
  auto inner = std::make_unique<DemandController>();
  inner->demand = 0.7;
  ServoCompensatedController c(std::move(inner), XCell60Lead(400.0), 3);
  EXPECT_EQ(c.num_filter_states(), 6);
  Eigen::VectorXd u(3), y(1), command(0);
  for (int k = 0; k < 5; ++k) {
    c.Update(k * 1e-3, 1e-3, y, command, &u);
    EXPECT_NEAR((u.array() - 0.7).abs().maxCoeff(), 0.0, 1e-12);
  }
  EXPECT_TRUE(c.ParametersJson().contains("servo_compensation"));
}

}  // namespace
}  // namespace heliadapt::sim
