// Issue 7's benchmark condition "no heap allocation per step", checked on task 3's closed loop:
// the X-Cell 60 with servos (29 states, RK4) trimmed in a 7.5 ft/s climb and an augmented
// adaptive pole placement of the paper's task-3 size (m = 4, nu = 3; synthetic gains, see
// bench/synthetic_gains.h). The trace allocates once per row; nothing may scale with the
// number of plant steps or controller samples.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "adapt/pole_placement.h"
#include "bench/synthetic_gains.h"
#include "core/data_path.h"
#include "heli_model/model_factory.h"
#include "sim/closed_loop.h"
#include "tests/support/allocation_counter.h"
#include "trim/trim.h"

namespace heliadapt::sim {
namespace {

class ClosedLoopAllocation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model::PlantOptions options;
    options.servos = true;
    plant_ = model::MakePlant(ResolveModelFile("xcell60"), options).release();
    trim_ = new trim::TrimResult(trim::SolveTrim(*plant_, trim::MakeStraightManeuver(*plant_, 0.0, 0.0, 7.5 * 0.3048), {}));
  }
  static void TearDownTestSuite() {
    delete trim_;
    delete plant_;
  }

  /// Global allocations of one 2 s closed-loop run.
  long AllocationsOfOneRun(double plant_step_s, double controller_rate_hz) {
    const int m = 4, nu = 3, p = plant_->num_outputs();
    adapt::PolePlacementGains gains = bench::SyntheticGains(m, nu, p);
    gains.postcompensator *= 1e-3;
    gains.u0 = trim_->u0;
    Eigen::VectorXd y0(p);
    for (int i = 0; i < p; ++i) y0[i] = trim_->x0[plant_->output_state_indices()[i]];
    gains.y0 = y0;
    gains.input_indices = {0, 1, 2, 3};
    adapt::PolePlacementOptions options;
    options.controller_period_s = 1.0 / controller_rate_hz;
    options.adaptation_gain = 1e-6;
    std::vector<SignalInfo> names;
    for (int i = 0; i < m; ++i) names.push_back({"z" + std::to_string(i), "1", ""});
    adapt::PolePlacementController controller(gains, options, SignalLayout(names), p, plant_->num_inputs());
    std::vector<CommandSignal> signals(m);
    for (int i = 0; i < m; ++i) signals[i].name = names[i].name;
    const CommandSet commands(signals);
    SimulationOptions sim_options;
    sim_options.duration_s = 2.0;
    sim_options.plant_step_s = plant_step_s;
    sim_options.controller_rate_hz = controller_rate_hz;
    sim_options.trace_interval_s = 0.05;
    sim_options.stop_at_ground = false;
    const long before = testing::AllocationCount();
    const SimulationResult result = Simulate(*plant_, controller, commands, trim_->x0, sim_options);
    const long count = testing::AllocationCount() - before;
    EXPECT_FALSE(result.diverged) << result.divergence_reason;
    EXPECT_EQ(result.trace.num_rows(), 41u);
    return count;
  }

  static model::Plant* plant_;
  static trim::TrimResult* trim_;
};

model::Plant* ClosedLoopAllocation::plant_ = nullptr;
trim::TrimResult* ClosedLoopAllocation::trim_ = nullptr;

// Measured: 63 allocations for each of 2,000 and 8,000 plant steps and 200 and 2,000 controller
// samples (41 trace rows and the setup allocate; the steps do not).
TEST_F(ClosedLoopAllocation, NothingScalesWithThePlantStepsOrControllerSamples) {
  ASSERT_TRUE(trim_->ok) << trim_->message;
  AllocationsOfOneRun(1e-3, 1000.0);  // warm-up: one-time allocations (static tables)
  const long base = AllocationsOfOneRun(1e-3, 1000.0);
  EXPECT_GT(base, 0) << "the counter must see the trace rows";
  EXPECT_LT(base, 4 * 41) << "a few allocations per trace row at most";
  EXPECT_EQ(AllocationsOfOneRun(2.5e-4, 1000.0), base) << "4x the plant steps";
  EXPECT_EQ(AllocationsOfOneRun(1e-3, 100.0), base) << "a tenth of the controller samples";
  RecordProperty("allocations_per_run", std::to_string(base));
}

}  // namespace
}  // namespace heliadapt::sim
