// The gain files of the shipped Bezout / fixed pole-placement examples, loaded the way the
// simulations load them (adapt::PolePlacementGainsFromGainPoint into a fixed
// adapt::PolePlacementController), closed around the linear model the design used (from
// design.json), sampled at 1 kHz with an exact zero-order hold of the plant: z = T y must
// follow z_m = H_p r_m for a small command step. If this loop is not stable on the linear
// model, the nonlinear simulations of the same operating point cannot work.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "adapt/filters.h"
#include "adapt/gains.h"
#include "adapt/pole_placement.h"
#include "core/error.h"
#include "design/gain_file.h"
#include "tests/support/cli_runner.h"

namespace heliadapt::design {
namespace {

using heliadapt::testing::MakeTempDir;
using heliadapt::testing::ReadText;
using heliadapt::testing::RunCli;
using heliadapt::testing::SourcePath;

Eigen::MatrixXd MatrixFromJson(const nlohmann::json& j) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j.empty() ? 0 : j[0].size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    for (std::size_t k = 0; k < j[i].size(); ++k) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j[i][k];
  return m;
}

struct StepResult {
  double max_tracking_error = 0.0;    ///< max_t max_i |z_i - z_m,i|
  double final_tracking_error = 0.0;  ///< at the end of the run
  double max_reference = 0.0;         ///< max_t max_i |z_m,i| (the step's size seen in z_m)
  double final_state_norm = 0.0;
  bool finite = true;
};

/// Designs with `example`, then runs the fixed controller on the design's linear model with a
/// step of `step` in command channel `channel` at t = 0.5 s, for `duration_s`, controller and
/// plant sampled at `dt`.
StepResult RunStep(const std::string& example, const std::string& gain_file_name, int channel, double step,
                   double duration_s, double dt = 1e-3) {
  const std::string out = MakeTempDir("design_closed_loop");
  const auto result = RunCli({"design", "--config", SourcePath(example), "--out", out});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  StepResult step_result;
  if (result.exit_code != 0) {
    step_result.finite = false;
    return step_result;
  }
  const nlohmann::json report = nlohmann::json::parse(ReadText(out + "/design.json"));
  const nlohmann::json& lm = report["linear_model"];
  const Eigen::MatrixXd A = MatrixFromJson(lm["A"]), B = MatrixFromJson(lm["B"]), C = MatrixFromJson(lm["C"]);
  const GainFile file = LoadGainFile(out + "/" + gain_file_name);
  adapt::PolePlacementGains gains = adapt::PolePlacementGainsFromGainPoint(file, file.points[0], gain_file_name);
  const int m = gains.num_channels(), n = static_cast<int>(A.rows()), p = static_cast<int>(C.rows());
  std::vector<SignalInfo> tracked;
  for (int i = 0; i < m; ++i) tracked.push_back({"z" + std::to_string(i + 1), "", "tracked"});
  adapt::PolePlacementOptions options;
  options.adaptive = false;
  options.controller_period_s = dt;
  // Deviation coordinates: y0 = 0 (gains.y0 empty), U0 = the trim input from the file.
  const Eigen::VectorXd u0 = gains.u0;
  adapt::PolePlacementController controller(gains, options, SignalLayout(tracked), p, static_cast<int>(B.cols()));
  EXPECT_EQ(controller.num_parameters(), 2 * m * m * gains.nu);
  Eigen::MatrixXd Phi, Gamma;
  adapt::ZohDiscretize(A, B, dt, &Phi, &Gamma);
  const Eigen::MatrixXd& T = gains.postcompensator;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), u(B.cols()), command = Eigen::VectorXd::Zero(m);
  const int steps = static_cast<int>(std::lround(duration_s / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    command.setZero();
    if (t >= 0.5) command[channel] = step;
    const Eigen::VectorXd y = C * x;
    controller.Update(t, dt, y, command, &u);
    const Eigen::VectorXd z = T * y, z_m = controller.ReferenceOutputs();
    const double error = (z - z_m).cwiseAbs().maxCoeff();
    step_result.max_tracking_error = std::max(step_result.max_tracking_error, error);
    step_result.final_tracking_error = error;
    step_result.max_reference = std::max(step_result.max_reference, z_m.cwiseAbs().maxCoeff());
    x = Phi * x + Gamma * (u - u0);
    if (!x.allFinite()) {
      step_result.finite = false;
      break;
    }
  }
  step_result.final_state_norm = x.norm();
  std::filesystem::remove_all(out);
  return step_result;
}

void ExpectTracks(const StepResult& r, double step, double max_fraction = 0.02, double final_fraction = 0.005) {
  ASSERT_TRUE(r.finite);
  std::cout << "step " << step << ": max |z - z_m| " << r.max_tracking_error << ", final " << r.final_tracking_error
            << ", max |z_m| " << r.max_reference << ", final |x| " << r.final_state_norm << "\n";
  // z_m reaches the step (unit DC gain of G H_p), z stays within 2 % of the step of z_m all the
  // time (sample-and-hold of y at 1 kHz is the only mismatch against the continuous design).
  EXPECT_NEAR(r.max_reference, std::abs(step), 0.05 * std::abs(step));
  EXPECT_LT(r.max_tracking_error, max_fraction * std::abs(step));
  EXPECT_LT(r.final_tracking_error, final_fraction * std::abs(step));
}

TEST(DesignClosedLoop, FixedPpHoverGainFileTracksHpOnTheLinearModel) {
  for (int channel : {0, 3, 4}) {
    SCOPED_TRACE("channel " + std::to_string(channel));
    const StepResult r = RunStep("examples/design_fixed_pp_hover.yaml", "gains_fixed_pp_hover.json", channel, 0.01, 8.0);
    ExpectTracks(r, 0.01);
  }
}

// The adaptive controller's initial gains (kind bezout) serve the fixed controller as well.
TEST(DesignClosedLoop, BezoutHoverGainFileServesTheFixedController) {
  const StepResult r = RunStep("examples/design_bezout_hover.yaml", "gains_bezout_hover.json", 1, 0.01, 8.0);
  ExpectTracks(r, 0.01);
}

// Task 3 (7.5 ft/s climb, throttle held: 4 of the 5 inputs, rigid-body + flapping model).
// Looser than hover (measured max 3.8 %, final 0.77 % of the step at 8 s): the slowest
// closed-loop pole is the cancelled zero at -0.17 1/s, so the sampling mismatch decays slowly.
TEST(DesignClosedLoop, Task3GainFilesTrackHpOnTheLinearModel) {
  for (int channel : {0, 3}) {
    SCOPED_TRACE("channel " + std::to_string(channel));
    ExpectTracks(RunStep("examples/design_fixed_pp_task3.yaml", "gains_fixed_pp_task3.json", channel, 0.01, 8.0), 0.01,
                 0.05, 0.01);
  }
  ExpectTracks(RunStep("examples/design_bezout_task3.yaml", "gains_bezout_task3.json", 1, 0.01, 8.0), 0.01, 0.05, 0.01);
}

// Task 3's gains drive 4 of the 5 plant inputs: loaded with the plant's input layout, the
// controller writes U_rcyc .. U_col and holds U_thr at its trim value.
TEST(DesignClosedLoop, Task3GainFileHoldsTheThrottle) {
  const std::string out = MakeTempDir("design_task3_inputs");
  const auto result = RunCli({"design", "--config", SourcePath("examples/design_fixed_pp_task3.yaml"), "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
  const GainFile file = LoadGainFile(out + "/gains_fixed_pp_task3.json");
  const GainPoint& point = file.points[0];
  ASSERT_EQ(point.inputs.size(), 4u);
  std::vector<SignalInfo> plant_inputs = point.inputs.signals();
  plant_inputs.push_back({"U_thr", "1", "throttle (held)"});
  Eigen::VectorXd plant_u0(5);
  plant_u0 << point.u0, 0.7;
  adapt::PolePlacementGains gains = adapt::PolePlacementGainsFromGainPoint(
      file, point, "gains_fixed_pp_task3.json", SignalLayout(plant_inputs), plant_u0);
  EXPECT_EQ(gains.input_indices, (std::vector<int>{0, 1, 2, 3}));
  adapt::PolePlacementOptions options;
  options.adaptive = false;
  options.controller_period_s = 1e-3;
  std::vector<SignalInfo> tracked;
  for (int i = 0; i < 4; ++i) tracked.push_back({"z" + std::to_string(i + 1), "", "tracked"});
  const int p = static_cast<int>(gains.postcompensator.cols());
  adapt::PolePlacementController controller(gains, options, SignalLayout(tracked), p, 5);
  Eigen::VectorXd u(5), command = Eigen::VectorXd::Zero(4), y = Eigen::VectorXd::Zero(p);
  command[3] = 0.01;
  for (int k = 0; k < 100; ++k) controller.Update(k * 1e-3, 1e-3, y, command, &u);
  EXPECT_EQ(u[4], 0.7);
  EXPECT_GT((u.head(4) - point.u0).norm(), 0.0);
  EXPECT_THROW(adapt::PolePlacementGainsFromGainPoint(file, point, "f", SignalLayout(plant_inputs), plant_u0.head(4)),
               InputError);
  std::filesystem::remove_all(out);
}

// Task 4 (coordinated turn at 5 ft/s, 2.5 deg/s; 5 inputs, rigid-body + flapping model).
// At 1 kHz the yaw and w channels leave z_m by up to 10 % / 5 % of the step during the
// transient (the sample-and-hold of y against the continuous design: at 5 kHz 1.9 % / 1.0 %);
// the steady error is below 0.1 %.
TEST(DesignClosedLoop, Task4GainFilesTrackHpOnTheLinearModel) {
  for (int channel : {0, 2, 3}) {
    SCOPED_TRACE("channel " + std::to_string(channel));
    ExpectTracks(RunStep("examples/design_fixed_pp_task4.yaml", "gains_fixed_pp_task4.json", channel, 0.01, 8.0), 0.01,
                 0.15, 0.005);
    ExpectTracks(RunStep("examples/design_fixed_pp_task4.yaml", "gains_fixed_pp_task4.json", channel, 0.01, 8.0, 2e-4),
                 0.01, 0.025, 0.005);
  }
  ExpectTracks(RunStep("examples/design_bezout_task4.yaml", "gains_bezout_task4.json", 1, 0.01, 8.0), 0.01);
}

// Task 3 with the servos in the design (examples/design_bezout_task3_servos.yaml): the exact
// solution (|C_2| ~ 1.2e8) follows W_m only when sampled very fast. Measured, step 0.01 in
// z_pitch over 4 s: at 100 kHz max |z - z_m| 5.9e-4 (6 % of the step), at 10 kHz 0.067
// (6.7 steps) and at 1 kHz 484 (diverging): a controller no flight computer can run, which is
// why the task-3 scenario flies the servo-free design with a servo lead.
TEST(DesignClosedLoop, Task3ServoDesignNeedsAHundredKilohertz) {
  const char* example = "examples/design_bezout_task3_servos.yaml";
  const char* gains = "gains_bezout_task3_servos.json";
  const StepResult fast = RunStep(example, gains, 1, 0.01, 4.0, 1e-5);
  ASSERT_TRUE(fast.finite);
  EXPECT_LT(fast.max_tracking_error, 0.1 * 0.01);
  const StepResult flight_rate = RunStep(example, gains, 1, 0.01, 4.0, 1e-3);
  EXPECT_TRUE(!flight_rate.finite || flight_rate.max_tracking_error > 0.01);
}

}  // namespace
}  // namespace heliadapt::design
