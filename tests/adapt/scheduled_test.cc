#include "adapt/scheduled.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace heliadapt::adapt {
namespace {

// u = constant per point, adaptation weight recorded.
class ConstantController : public Controller {
 public:
  ConstantController(double value, SignalLayout tracked) : value_(value), tracked_(std::move(tracked)) {}
  std::string name() const override { return "constant"; }
  const SignalLayout& commanded_outputs() const override { return tracked_; }
  int num_parameters() const override { return 1; }
  int num_filter_states() const override { return 2; }
  void Reset() override {}
  void Update(double, double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    u->setConstant(1, value_);
  }
  void SetAdaptationWeight(double weight) override { weight_ = weight; }
  double weight_ = -1.0;

 private:
  double value_;
  SignalLayout tracked_;
};

struct Circle {
  std::vector<ConstantController*> points;
  std::unique_ptr<ScheduledController> controller;
};

// Twelve points on a circle of radius 2 around (10, 0) in the (u, w) plane, point k at angle
// 2 pi k / 12 with output value k.
Circle MakeCircle() {
  const SignalLayout tracked({{"u", "m/s", ""}, {"w", "m/s", ""}});
  std::vector<std::unique_ptr<Controller>> points;
  std::vector<Eigen::VectorXd> anchors;
  Circle circle;
  for (int k = 0; k < 12; ++k) {
    auto point = std::make_unique<ConstantController>(static_cast<double>(k), tracked);
    circle.points.push_back(point.get());
    points.push_back(std::move(point));
    const double angle = 2.0 * std::numbers::pi * k / 12.0;
    anchors.push_back(Eigen::Vector2d(10.0 + 2.0 * std::cos(angle), 2.0 * std::sin(angle)));
  }
  circle.controller = std::make_unique<ScheduledController>(std::move(points), std::move(anchors),
                                                             std::vector<bool>{true, true}, true);
  return circle;
}

TEST(ScheduledControllerTest, ScheduleFollowsTheCommandAroundTheCircle) {
  Circle circle = MakeCircle();
  for (double s : {0.0, 0.5, 3.25, 7.0, 11.5}) {
    const double angle = 2.0 * std::numbers::pi * s / 12.0;
    // A point on the chord between the anchors, so the projection is exact.
    const int k = static_cast<int>(std::floor(s));
    const double lambda = s - k;
    const double a0 = 2.0 * std::numbers::pi * k / 12.0, a1 = 2.0 * std::numbers::pi * (k + 1) / 12.0;
    const Eigen::Vector2d c = (1.0 - lambda) * Eigen::Vector2d(10.0 + 2.0 * std::cos(a0), 2.0 * std::sin(a0)) +
                              lambda * Eigen::Vector2d(10.0 + 2.0 * std::cos(a1), 2.0 * std::sin(a1));
    EXPECT_NEAR(circle.controller->ScheduleFor(c), s, 1e-9) << "angle " << angle;
  }
}

TEST(ScheduledControllerTest, BlendsTheTwoNeighboursAndWeightsTheirAdaptation) {
  Circle circle = MakeCircle();
  const double a0 = 2.0 * std::numbers::pi * 11 / 12.0;
  // 30 % of the way from point 11 to point 0 (the closing segment of the circle).
  const Eigen::Vector2d c = 0.7 * Eigen::Vector2d(10.0 + 2.0 * std::cos(a0), 2.0 * std::sin(a0)) +
                            0.3 * Eigen::Vector2d(12.0, 0.0);
  Eigen::VectorXd u;
  circle.controller->Update(0.0, 0.01, Eigen::VectorXd::Zero(2), c, &u);
  EXPECT_NEAR(circle.controller->schedule_value(), 11.3, 1e-9);
  EXPECT_NEAR(u[0], 0.7 * 11.0 + 0.3 * 0.0, 1e-9);
  EXPECT_NEAR(circle.points[11]->weight_, 0.7, 1e-9);
  EXPECT_NEAR(circle.points[0]->weight_, 0.3, 1e-9);
  EXPECT_EQ(circle.points[5]->weight_, 0.0);
  EXPECT_EQ(circle.controller->num_parameters(), 12);
  EXPECT_EQ(circle.controller->num_filter_states(), 24);
}

}  // namespace
}  // namespace heliadapt::adapt
