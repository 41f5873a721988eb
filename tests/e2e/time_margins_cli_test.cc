// Time-domain margins (scenario/time_margins.h) against a known solution: the integrator
// w' = F under the LQ gain K = sqrt(q / r) = 10 has the loop L(s) = 10 / s, gain margins
// infinite both ways and the delay margin pi / 20 s (phase margin 90 deg at 10 rad/s), which
// the linear analysis (design/margins.h) must give to round-off and the flights on the plant
// must bracket to the plant step (the growth just past the margin is slow, so the flight at
// the margin itself may stay bounded over a finite run).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

namespace fs = std::filesystem;

const char* kIntegrator = R"(model:
  linear:
    A: [[0]]
    B: [[1]]
    states: [{name: w, unit: m/s}]
    inputs: [{name: F, unit: m/s^2}]
operating_point:
  input: {F: 0.0}
linearize:
  reduce: {minimal: {mode: off}}
simulation:
  plant_step: 0.001
  controller_rate: 1000
  trace_interval: 0.01
  max_speed: 5
scenario:
  name: integrator_lq
  duration: 30
  commands:
    w: {initial: 0, steps: [[1, 1]]}
margins:
  time_domain: {max_delay: 0.3, resolution: 0.001}
controllers:
  lq:
    design:
      kind: lq
      lq:
        state_weights: {w: 100}
        input_weights: {F: 1}
        tracked_outputs: [w]
)";

TEST(TimeMarginsCli, IntegratorUnderLqHasTheDelayMarginPiOverTwenty) {
  const std::string dir = MakeTempDir("e2e_time_margins");
  WriteText(dir + "/int.yaml", kIntegrator);
  const CliResult r = RunCli({"compare", "--config", dir + "/int.yaml", "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto report = nlohmann::json::parse(ReadText(dir + "/out/compare.json"));
  const auto& c = report["controllers"]["lq"];
  const double tau = std::acos(-1.0) / 20.0;
  const auto& linear = c["design"]["margins"]["plant_input"]["channels"][0];
  EXPECT_NEAR(linear["delay_margin_s"].get<double>(), tau, 1e-6 * tau) << linear.dump();
  EXPECT_NEAR(linear["phase_margin_deg"].get<double>(), 90.0, 1e-6);
  const auto& t = c["time_domain_margins"];
  ASSERT_EQ(t["nominal_bounded"], true) << t.dump();
  const double bounded = t["input_delay_s"]["bounded"].get<double>();
  const double diverged = t["input_delay_s"]["diverged"].get<double>();
  EXPECT_GE(bounded, tau - 0.004);  // sampling and the hold add about a step of delay
  EXPECT_LE(diverged, tau + 0.004);
  EXPECT_NEAR(diverged - bounded, 0.001, 1e-9);  // bracketed to the plant step
  EXPECT_EQ(t["input_gain_up"]["beyond_limit"], true);
  EXPECT_EQ(t["input_gain_down"]["beyond_limit"], true);
  EXPECT_NE(r.out.find("lq: time-domain margins on the nonlinear plant: input delay"), std::string::npos) << r.out;
  EXPECT_NE(ReadText(dir + "/out/report.md").find("## Time-domain margins on the nonlinear plant"), std::string::npos);

  // Hostile options are the configuration's errors, named.
  std::string bad = kIntegrator;
  bad.replace(bad.find("max_delay: 0.3"), 14, "max_gain: 0.5");
  WriteText(dir + "/bad.yaml", bad);
  const CliResult refused = RunCli({"compare", "--config", dir + "/bad.yaml", "--out", dir + "/bad"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("margins.time_domain.max_gain"), std::string::npos) << refused.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace heliadapt::testing
