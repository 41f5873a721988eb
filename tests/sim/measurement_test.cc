#include "sim/measurement.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.h"
#include "heli_model/attitude.h"
#include "heli_model/held_states_plant.h"
#include "tests/sim/toy_plant.h"

namespace heliadapt::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Records what it was given, so the adapter's output can be checked.
class RecordingController : public adapt::Controller {
 public:
  explicit RecordingController(SignalLayout tracked) : tracked_(std::move(tracked)) {}
  std::string name() const override { return "recording"; }
  const SignalLayout& commanded_outputs() const override { return tracked_; }
  int num_parameters() const override { return 0; }
  int num_filter_states() const override { return 0; }
  void Reset() override {}
  void Update(double, double, const Eigen::VectorXd& y, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    seen = y;
    u->setZero(1);
  }
  Eigen::VectorXd seen;

 private:
  SignalLayout tracked_;
};

SignalLayout Layout(const std::vector<std::string>& names) {
  std::vector<SignalInfo> signals;
  for (const auto& n : names) signals.push_back({n, "1", ""});
  return SignalLayout(signals);
}

TEST(UnwrapAngleTest, ContinuesPastPi) {
  EXPECT_NEAR(UnwrapAngle(-3.1, 3.1), 2.0 * kPi - 3.1, 1e-15);
  EXPECT_NEAR(UnwrapAngle(3.1, -3.1 + 4.0 * kPi), 3.1 + 2.0 * kPi, 1e-12);
  EXPECT_NEAR(UnwrapAngle(0.2, 0.1), 0.2, 1e-15);
}

// Design states [u, theta, psi, a1] from plant outputs [e0..e3, u]; a1 is not measured.
DesignMeasurementSpec Spec(bool feed_back_a1) {
  DesignMeasurementSpec spec;
  spec.plant_outputs = Layout({"e0", "e1", "e2", "e3", "u"});
  spec.design_states = Layout({"u", "theta", "psi", "a1"});
  spec.xi0 = Eigen::Vector4d(10.0, 0.0, 3.0, 0.05);
  spec.C_d = Eigen::MatrixXd::Identity(4, 4);
  if (!feed_back_a1) spec.C_d = spec.C_d.topRows(3).eval();
  spec.tracked = Layout({"u"});
  spec.M_t = Eigen::MatrixXd::Zero(1, spec.C_d.rows());
  spec.M_t(0, 0) = 1.0;
  return spec;
}

TEST(DesignCoordinatesControllerTest, RebuildsEulerAnglesAndUnwrapsHeading) {
  auto inner = std::make_unique<RecordingController>(Layout({"u"}));
  RecordingController* recording = inner.get();
  DesignCoordinatesController adapter(std::move(inner), Spec(false));
  EXPECT_EQ(adapter.unmeasured_states(), std::vector<std::string>{"a1"});
  adapter.Reset();
  Eigen::VectorXd u;
  // Heading winds from +170 deg through 180 to -170 deg (= 190 deg).
  double previous = 0.0;
  for (int k = 0; k <= 4; ++k) {
    const double psi = (170.0 + 5.0 * k) * kPi / 180.0;
    Eigen::VectorXd y(5);
    model::EulerToQuaternion(0.0, 0.1, psi, y.data());
    y[4] = 11.0;
    adapter.Update(0.01 * k, 0.01, y, Eigen::VectorXd::Zero(1), &u);
    ASSERT_EQ(recording->seen.size(), 3);
    EXPECT_NEAR(recording->seen[0], 11.0, 1e-15);
    EXPECT_NEAR(recording->seen[1], 0.1, 1e-12);
    EXPECT_NEAR(recording->seen[2], psi, 1e-12) << "step " << k;  // continuous, not wrapped to -170 deg
    EXPECT_NEAR(adapter.TrackedOutputs()[0], 11.0, 1e-15);
    if (k > 0) {
      EXPECT_GT(recording->seen[2], previous);
    }
    previous = recording->seen[2];
  }
}

TEST(DesignCoordinatesControllerTest, RefusesFeedbackOfAnUnmeasuredState) {
  try {
    DesignCoordinatesController adapter(std::make_unique<RecordingController>(Layout({"u"})), Spec(true));
    FAIL() << "a1 is fed back but not measured";
  } catch (const InputError& error) {
    EXPECT_NE(error.problem().find("'a1'"), std::string::npos) << error.problem();
  }
}

TEST(HeldStatesPlantTest, HeldStatesKeepTheirValue) {
  auto toy = std::make_unique<model::PlantAdapter<testing::FirstOrderModel>>(testing::FirstOrderModel{});
  const model::HeldStatesPlant plant(std::move(toy), {"w"});
  const double x[2] = {1.0, 2.0}, u[2] = {0.0, 5.0};
  double xdot[2];
  plant.Derivatives(x, u, xdot);
  EXPECT_DOUBLE_EQ(xdot[0], -1.0);
  EXPECT_DOUBLE_EQ(xdot[1], 0.0);  // would be 3 without the hold
  EXPECT_EQ(plant.ProvenanceJson()["held_states"], nlohmann::json::array({"w"}));
}

}  // namespace
}  // namespace heliadapt::sim
