#include "adapt/mrac.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/data_path.h"
#include "heli_model/model_factory.h"
#include "sim/closed_loop.h"
#include "sim/metrics.h"
#include "tests/support/allocation_counter.h"

namespace heliadapt::adapt {
namespace testing {
using heliadapt::testing::AllocationCount;  // tests/support/allocation_counter.h
}  // namespace testing

namespace {

const std::vector<std::string> kLaws = {"cascade", "mit_mrac", "spr_mrac", "modified_mrac"};

std::unique_ptr<model::Plant> Mambo(double mass_scale) {
  const std::filesystem::path file = ResolveModelFile("mambo");
  EXPECT_FALSE(file.empty()) << "mambo parameter file not found";
  model::PlantOptions options;
  if (mass_scale != 1.0) options.perturbations.push_back({"mass", mass_scale, 0.0});
  return model::MakePlant(file, options);
}

struct Scenario {
  double mass_scale = 1.0;
  double climb_to_m = 0.0;  // 0: hold 1.5 m
  double climb_time_s = 2.0;
  double duration_s = 20.0;
};

struct Outcome {
  bool diverged = false;
  double lowest_m = 0.0;
  double highest_m = 0.0;
  double final_error_m = 0.0;    // max |h - h_cmd| over the last 2 s
  double rise_s = std::nan("");  // see docs/mrac.md for the definitions
  double settle_s = std::nan("");
  double settle_2cm_s = std::nan("");
  double overshoot_pct = 0.0;
  double theta_final = 1.0;
  double theta_max = 1.0;
  double reference_gap_m = 0.0;  // max |z_ref - z| (MRAC: the ideal loop of ReferenceOutputs())
  sim::OutputMetrics climb;      // sim/metrics.h on z (climb only)
};

// The seed's mass-step figures: from the step (t = 0) on, drop = 1.5 - lowest;
// rise = first time back within 5 % of the drop after the lowest point; settle = last time
// outside +-5 % of the drop; overshoot = highest point above 1.5 m after the lowest, % of the drop.
// Climb: rise = first time at 95 % of the climb after the step, settle = last time outside
// +-5 % of the climb, overshoot in % of the climb (the seed's definitions, section 4.3 table).
Outcome RunScenario(const std::string& law, const Scenario& scenario,
                    QuadAltitudeOptions* custom = nullptr, double rate_hz = 200.0) {
  const auto nominal = Mambo(1.0);
  const auto plant = Mambo(scenario.mass_scale);
  const Eigen::VectorXd x0 = nominal->NominalState(), u0 = nominal->NominalInput();
  std::unique_ptr<Controller> controller;
  if (custom != nullptr) {
    controller = std::make_unique<QuadAltitudeController>(*custom, *plant, x0, u0);
  } else {
    controller = MakeQuadAltitudeController(law, nullptr, *plant, x0, u0, rate_hz);
  }
  sim::CommandSignal z;
  z.name = "z";
  z.initial = -1.5;
  if (scenario.climb_to_m > 0.0) z.steps.push_back({scenario.climb_time_s, -scenario.climb_to_m});
  const sim::CommandSet commands({z});
  sim::SimulationOptions options;
  options.duration_s = scenario.duration_s;
  options.controller_rate_hz = custom != nullptr ? custom->controller_rate_hz : rate_hz;
  options.plant_step_s = 1e-3;
  options.trace_interval_s = 0.005;
  const sim::SimulationResult result = sim::Simulate(*plant, *controller, commands, x0, options);
  Outcome out;
  out.diverged = result.diverged;
  const sim::TraceTable& trace = result.trace;
  const int t_col = trace.Find("t"), z_col = trace.Find("z"), cmd_col = trace.Find("z_cmd");
  const std::size_t n = trace.num_rows();
  const double start_m = 1.5;
  const double target_m = scenario.climb_to_m > 0.0 ? scenario.climb_to_m : start_m;
  const double t_step = scenario.climb_to_m > 0.0 ? scenario.climb_time_s : 0.0;
  out.lowest_m = std::numeric_limits<double>::infinity();
  out.highest_m = -out.lowest_m;
  std::size_t lowest_row = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double h = -trace.at(i, z_col);
    if (h < out.lowest_m) {
      out.lowest_m = h;
      lowest_row = i;
    }
    if (trace.at(i, t_col) >= t_step) out.highest_m = std::max(out.highest_m, h);
    if (trace.at(i, t_col) >= scenario.duration_s - 2.0) {
      out.final_error_m = std::max(out.final_error_m, std::abs(h + trace.at(i, cmd_col)));
    }
  }
  const double size =
      scenario.climb_to_m > 0.0 ? scenario.climb_to_m - start_m : start_m - out.lowest_m;
  const std::size_t from = scenario.climb_to_m > 0.0 ? 0 : lowest_row;
  double peak = -std::numeric_limits<double>::infinity();
  for (std::size_t i = from; i < n; ++i) {
    const double t = trace.at(i, t_col), h = -trace.at(i, z_col);
    if (t < t_step) continue;
    peak = std::max(peak, h);
    if (std::isnan(out.rise_s) && std::abs(h - target_m) <= 0.05 * size + 1e-12 &&
        (scenario.climb_to_m > 0.0 ? h >= target_m - 0.05 * size : true)) {
      out.rise_s = t - t_step;
    }
    if (std::abs(h - target_m) > 0.05 * size) out.settle_s = t - t_step;
    if (std::abs(h - target_m) > 0.02) out.settle_2cm_s = t - t_step;
  }
  out.overshoot_pct = std::max(0.0, 100.0 * (peak - target_m) / size);
  out.theta_final = controller->ParameterNorm();
  const int theta_col = trace.Find("theta_norm");
  const int ref_col = trace.Find("z_ref");
  for (std::size_t i = 0; i < n; ++i) {
    out.theta_max = std::max(out.theta_max, trace.at(i, theta_col));
    const double gap = std::abs(trace.at(i, ref_col) - trace.at(i, z_col));
    if (!std::isnan(gap)) out.reference_gap_m = std::max(out.reference_gap_m, gap);
  }
  if (scenario.climb_to_m > 0.0) {
    out.climb =
        sim::ComputeOutputMetrics(trace, z_col, cmd_col, z.StepTimes(), 0.0, scenario.duration_s);
  }
  return out;
}

void Print(const std::string& label, const std::string& law, const Outcome& o) {
  std::printf(
      "%-10s %-14s lowest %.4f m  highest %.4f m  rise %.3f s  settle(5%%) %.3f s  settle(2cm) "
      "%.3f s  "
      "overshoot %.1f %%  final err %.4f m  theta %.3f%s\n",
      label.c_str(), law.c_str(), o.lowest_m, o.highest_m, o.rise_s, o.settle_s, o.settle_2cm_s,
      o.overshoot_pct, o.final_error_m, o.theta_final, o.diverged ? "  DIVERGED" : "");
}

// Step response of the discrete reference model at 200 Hz against the seed's table in its
// section 4.3 (rise = 95 % of the step, settle = last time outside +-5 %).
struct StepFigures {
  double rise_s = std::nan(""), settle_s = 0.0, overshoot_pct = 0.0, final_value = 0.0;
};
StepFigures ReferenceStep(const std::string& name) {
  DiscreteReferenceModel model(SeedReferenceModel(name), 10);
  StepFigures f;
  const double dt = 0.005;
  double peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double y = model.Step(1.0, dt), t = k * dt;
    peak = std::max(peak, y);
    if (std::isnan(f.rise_s) && y >= 0.95) f.rise_s = t;
    if (std::abs(y - 1.0) > 0.05) f.settle_s = t;
    f.final_value = y;
  }
  f.overshoot_pct = 100.0 * (peak - 1.0);
  return f;
}

TEST(MracTest, DiscreteReferenceModelsReproduceTheSeedsStepTable) {
  const StepFigures g1 = ReferenceStep("g1"), g2 = ReferenceStep("g2"), gs = ReferenceStep("gs");
  std::printf(
      "G1 rise %.3f s settle %.3f s overshoot %.2f %%\nG2 rise %.3f s settle %.3f s overshoot %.2f "
      "%%\n"
      "Gs rise %.3f s settle %.3f s overshoot %.3f %%\n",
      g1.rise_s, g1.settle_s, g1.overshoot_pct, g2.rise_s, g2.settle_s, g2.overshoot_pct, gs.rise_s,
      gs.settle_s, gs.overshoot_pct);
  // Seed: G1 0.24 s, 0.645 s, 16.1991 %; Gs 0.42 s, 0.42 s, "0.0008 %".
  EXPECT_NEAR(g1.rise_s, 0.24, 0.006);
  EXPECT_NEAR(g1.settle_s, 0.645, 0.011);
  EXPECT_NEAR(g1.overshoot_pct, 16.2, 0.3);
  EXPECT_NEAR(gs.rise_s, 0.42, 0.006);
  EXPECT_NEAR(gs.settle_s, 0.42, 0.011);
  EXPECT_LT(gs.overshoot_pct, 0.1);
  // G2 (continuous: 15.44 %, 0.33 s, 0.77 s in the seed) with the s coefficient read as 6.665.
  EXPECT_NEAR(g2.rise_s, 0.33, 0.011);
  EXPECT_NEAR(g2.settle_s, 0.77, 0.02);
  for (const StepFigures& f : {g1, g2, gs})
    EXPECT_NEAR(f.final_value, 1.0, 1e-6);  // b = c2: unit DC gain
}

TEST(MracTest, SignFixMakesThetaFallWhenTheVehicleIsTooFastUpwards) {
  // Seed 4.4: the weight is dropped, the vehicle climbs (v > 0) while the reference sinks
  // (v_ref < 0): e = v - v_ref > 0. Theta multiplies the absolute throttle, so it must fall.
  const double e = 0.3, v_ref = -0.2;
  EXPECT_LT(QuadAltitudeController::ThetaRate(7.0, e, v_ref, true), 0.0);
  EXPECT_GT(QuadAltitudeController::ThetaRate(7.0, e, v_ref, false), 0.0);  // the seed's failure
  EXPECT_DOUBLE_EQ(QuadAltitudeController::ThetaRate(7.0, e, v_ref, true), -7.0 * 0.3 * 0.2);
  // Too slow upwards with a rising reference: theta rises either way.
  EXPECT_GT(QuadAltitudeController::ThetaRate(7.0, -0.3, 0.2, true), 0.0);
}

TEST(MracTest, SignFixInClosedLoopWithALighterVehicle) {
  // 0.7x mass on the nominal trim: the vehicle climbs, the altitude loop commands a descent.
  Scenario lighter;
  lighter.mass_scale = 0.7;
  QuadAltitudeOptions fixed = ReadQuadAltitudeOptions("mit_mrac", nullptr, 200.0);
  const Outcome with_fix = RunScenario("mit_mrac", lighter, &fixed);
  QuadAltitudeOptions unfixed = fixed;
  unfixed.absolute_regressor = false;
  const Outcome without_fix = RunScenario("mit_mrac", lighter, &unfixed);
  Print("mass 0.7", "mit |v_ref|", with_fix);
  Print("mass 0.7", "mit v_ref", without_fix);
  EXPECT_LT(with_fix.theta_final, 1.0);  // lighter: less throttle
  EXPECT_LT(with_fix.theta_max, 1.0 + 1e-9);
  EXPECT_GT(without_fix.theta_max, 1.0);  // the wrong direction first
  EXPECT_LT(with_fix.final_error_m, 0.02);
}

TEST(MracTest, EveryControllerRecoversFromTheSeedsMassStep) {
  Outcome cascade;
  for (const std::string& law : kLaws) {
    const Outcome o = RunScenario(law, {1.5});
    Print("mass 1.5", law, o);
    EXPECT_FALSE(o.diverged) << law;
    EXPECT_LT(o.final_error_m, 0.02) << law;
    if (law == "cascade") {
      cascade = o;
    } else {
      EXPECT_GT(o.theta_final, 1.0) << law;            // heavier: more throttle
      EXPECT_GE(o.lowest_m, cascade.lowest_m) << law;  // adaptation never makes the drop worse
    }
  }
}

TEST(MracTest, SeedScenarioTable) {
  // The numbers of docs/mrac.md.
  for (double scale : {1.27, 1.5, 1.62}) {
    for (const std::string& law : kLaws) {
      const Outcome o = RunScenario(law, {scale});
      Print("mass " + std::to_string(scale).substr(0, 4), law, o);
      EXPECT_FALSE(o.diverged) << law << " " << scale;
      EXPECT_LT(o.final_error_m, 0.02) << law << " " << scale;
    }
  }
  for (double scale : {1.0, 2.0}) {
    for (const std::string& law : kLaws) {
      Scenario climb;
      climb.mass_scale = scale;
      climb.climb_to_m = 1.9;
      climb.climb_time_s = scale == 1.0 ? 2.0 : 15.0;  // 2x: climb once the mass step has settled
      climb.duration_s = climb.climb_time_s + 20.0;
      const Outcome o = RunScenario(law, climb);
      Print("climb x" + std::to_string(scale).substr(0, 3), law, o);
      std::printf(
          "%-10s %-14s sim metrics: rise(10-90) %.3f s settle(2%%) %.3f s overshoot %.2f %%\n", "",
          law.c_str(), o.climb.rise_time_s, o.climb.settling_time_s, o.climb.overshoot_percent);
      EXPECT_FALSE(o.diverged) << law << " climb x" << scale;
      EXPECT_LT(o.final_error_m, 0.02) << law << " climb x" << scale;
      if (scale == 1.0) {
        EXPECT_LT(o.overshoot_pct, 10.0) << law;
      }
    }
  }
}

TEST(MracTest, ModifiedMracErrorGainSensitivityAtOnePointFiveMass) {
  // The seed's throttle unit is not stated; how strong the PID on e must be, relative to our
  // scale (1 % = command_max / 100 per motor), to reach the seed's 1.472 m.
  double previous = 0.0;
  for (double factor : {1.0, 3.0, 10.0, 30.0}) {
    QuadAltitudeOptions o = ReadQuadAltitudeOptions("modified_mrac", nullptr, 200.0);
    o.kp_error_pct_per_m_s *= factor;
    o.ki_error_pct_per_m *= factor;
    o.kd_error_pct_per_m_s2 *= factor;
    const Outcome out = RunScenario("modified_mrac", {1.5}, &o);
    Print("x" + std::to_string(factor).substr(0, 4) + " PID", "modified_mrac", out);
    EXPECT_FALSE(out.diverged) << factor;
    EXPECT_GT(out.lowest_m, previous) << factor;
    previous = out.lowest_m;
  }
}

TEST(MracTest, ReferenceModelAndGammaVariantsAtOnePointFiveMass) {
  // Seed 5.1.2: 1.472 m with G1, 1.469 m with the second model ("no major difference").
  for (const char* reference : {"g1", "g2", "gs"}) {
    QuadAltitudeOptions o = ReadQuadAltitudeOptions("modified_mrac", nullptr, 200.0);
    o.reference_model_name = reference;
    o.reference = SeedReferenceModel(reference);
    const Outcome out = RunScenario("modified_mrac", {1.5}, &o);
    Print(std::string("ref ") + reference, "modified_mrac", out);
    EXPECT_LT(out.final_error_m, 0.02) << reference;
  }
  for (double gamma : {7.0, 20.0, 70.0}) {
    for (const char* law : {"mit_mrac", "modified_mrac"}) {
      QuadAltitudeOptions o = ReadQuadAltitudeOptions(law, nullptr, 200.0);
      o.gamma_s_m2 = gamma;
      const Outcome out = RunScenario(law, {1.5}, &o);
      Print("gamma " + std::to_string(gamma).substr(0, 4), law, out);
      EXPECT_FALSE(out.diverged) << law << " gamma " << gamma;
    }
  }
}

// The CMRAC option of the three MRAC laws (adapt/mrac.h, composite_rate_1_s): at 1.5x mass
// the prediction error drives theta toward theta* = m / m_nom = 1.5 (the MIT/SPR rules alone
// end near 1.01, docs/mrac.md), so the adapted throttle, not the PI integral, carries the weight.
TEST(MracTest, CompositeTermLearnsTheMassRatio) {
  for (const char* law : {"mit_mrac", "spr_mrac", "modified_mrac"}) {
    QuadAltitudeOptions o = ReadQuadAltitudeOptions(law, nullptr, 200.0);
    const Outcome without = RunScenario(law, {1.5}, &o);
    o.composite_rate_1_s = 2.0;
    ASSERT_EQ(o.Validate(), "");
    const Outcome with = RunScenario(law, {1.5}, &o);
    Print("cmrac 1.5", law, with);
    std::printf("%-14s theta at 20 s: %.4f without the composite term, %.4f with it (theta* = 1.5); lowest %.4f / "
                "%.4f m\n",
                law, without.theta_final, with.theta_final, without.lowest_m, with.lowest_m);
    EXPECT_FALSE(with.diverged) << law;
    EXPECT_LT(with.final_error_m, 0.02) << law;
    EXPECT_NEAR(with.theta_final, 1.5, 0.05) << law;
    EXPECT_GT(std::abs(without.theta_final - 1.5), 0.3) << law;
  }
  // The key is read for the MRAC laws only, and only then its filter.
  const ConfigNode root = ConfigNode::Parse("c: {composite_rate_1_s: 2, composite_filter_rad_s: 5}\n", "q.yaml");
  const ConfigNode section = root.Child("c");
  const QuadAltitudeOptions read = ReadQuadAltitudeOptions("mit_mrac", &section, 200.0);
  EXPECT_EQ(read.composite_rate_1_s, 2.0);
  EXPECT_EQ(read.composite_filter_rad_s, 5.0);
}

TEST(MracTest, FasterUpdateRateKeepsTheSeedsLoopRates) {
  // At 1 kHz the attitude PD runs every call, the speed loop every 5th, the altitude loop every
  // 25th: the altitude response barely changes against 200 Hz.
  for (const std::string& law : {std::string("cascade"), std::string("modified_mrac")}) {
    const Outcome slow = RunScenario(law, {1.5}, nullptr, 200.0);
    const Outcome fast = RunScenario(law, {1.5}, nullptr, 1000.0);
    Print("1 kHz", law, fast);
    EXPECT_NEAR(fast.lowest_m, slow.lowest_m, 0.003) << law;
    EXPECT_LT(fast.final_error_m, 0.02) << law;
  }
}

TEST(MracTest, IdealLoopReferenceFollowsTheClimb) {
  Scenario climb;
  climb.climb_to_m = 1.9;
  for (const char* law : {"mit_mrac", "spr_mrac", "modified_mrac"}) {
    const Outcome o = RunScenario(law, climb);
    std::printf("%-14s climb: max |z_ref - z| %.4f m\n", law, o.reference_gap_m);
    EXPECT_GT(o.reference_gap_m, 0.0) << law;  // the reference is traced
    EXPECT_LT(o.reference_gap_m, 0.05) << law;
  }
}

TEST(MracTest, HoverFeasibilityAtTheSeedsMassFactors) {
  const auto nominal = Mambo(1.0);
  const HoverFeasibility one = QuadHoverFeasibility(*nominal, 1.0);
  EXPECT_TRUE(one.feasible);
  EXPECT_NEAR(one.thrust_to_weight, 2.11, 0.01);  // quadrotor_model.md: about 2.1
  EXPECT_NEAR(one.hover_command, 236.5, 0.5);     // mambo.yaml: 236.5
  for (double scale : {1.27, 1.5, 1.62, 2.0})
    EXPECT_TRUE(QuadHoverFeasibility(*nominal, scale).feasible) << scale;
  const HoverFeasibility heavy = QuadHoverFeasibility(*nominal, 2.3);
  std::printf("%s\n", heavy.message.c_str());
  EXPECT_FALSE(heavy.feasible);
  EXPECT_LT(heavy.thrust_to_weight, 1.0);
  EXPECT_GT(heavy.hover_command, heavy.command_max);
  EXPECT_NE(heavy.message.find("infeasible"), std::string::npos);
}

TEST(MracTest, UpdateDoesNotAllocate) {
  const auto plant = Mambo(1.5);
  const auto nominal = Mambo(1.0);
  Eigen::VectorXd y = nominal->NominalState().head(13),
                  command = Eigen::VectorXd::Constant(1, -1.6);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(4);
  for (const std::string& law : kLaws) {
    auto controller = MakeQuadAltitudeController(law, nullptr, *plant, nominal->NominalState(),
                                                 nominal->NominalInput(), 400.0);
    controller->Update(0.0, 1.0 / 400.0, y, command, &u);
    const long before = testing::AllocationCount();
    for (int k = 1; k < 200; ++k) {
      y[6] = 0.1 * std::sin(0.1 * k);  // w: moving, so every branch runs
      controller->Update(k / 400.0, 1.0 / 400.0, y, command, &u);
    }
    EXPECT_EQ(testing::AllocationCount(), before) << law;
  }
}

TEST(MracTest, FrozenAdaptationKeepsTheta) {
  const auto plant = Mambo(1.0);
  auto controller = MakeQuadAltitudeController("modified_mrac", nullptr, *plant,
                                               plant->NominalState(), plant->NominalInput(), 200.0);
  Eigen::VectorXd y = plant->NominalState().head(13), command = Eigen::VectorXd::Constant(1, -1.8),
                  u(4);
  y[6] = 0.3;  // sinking (w down) while a climb is commanded: e < 0, theta rises
  controller->Reset();
  for (int k = 0; k < 100; ++k) controller->Update(k * 0.005, 0.005, y, command, &u);
  const double adapted = controller->ParameterNorm();
  EXPECT_GT(adapted, 1.0);
  controller->SetAdaptation(false);
  for (int k = 100; k < 200; ++k) controller->Update(k * 0.005, 0.005, y, command, &u);
  EXPECT_EQ(controller->ParameterNorm(), adapted);
  EXPECT_EQ(controller->ParametersJson().at("theta").get<double>(), adapted);
  controller->Reset();
  EXPECT_EQ(controller->ParameterNorm(), 1.0);
}

TEST(MracTest, FactoryReadsTheControllerSectionStrictly) {
  const auto plant = Mambo(1.0);
  const Eigen::VectorXd x0 = plant->NominalState(), u0 = plant->NominalInput();
  {
    const ConfigNode root = ConfigNode::Parse(
        "modified_mrac: {reference_model: gs, gamma_s_m2: 5, kp_error_pct_per_m_s: 3, theta_max: "
        "4}\n",
        "test.yaml");
    const ConfigNode node = root.Child("modified_mrac");
    const QuadAltitudeOptions o = ReadQuadAltitudeOptions("modified_mrac", &node, 200.0);
    EXPECT_EQ(o.law, QuadAltitudeLaw::kModified);
    EXPECT_EQ(o.reference.c1, 17.0);
    EXPECT_EQ(o.gamma_s_m2, 5.0);
    EXPECT_EQ(o.kp_error_pct_per_m_s, 3.0);
    EXPECT_EQ(o.ki_error_pct_per_m, 2.0);
    EXPECT_EQ(o.theta_max, 4.0);
    EXPECT_NO_THROW(root.CheckAllKeysUsed());
    const auto controller =
        MakeQuadAltitudeController("modified_mrac", node, *plant, x0, u0, 200.0);
    EXPECT_EQ(controller->name(), "modified_mrac");
    EXPECT_EQ(controller->num_parameters(), 13);
    EXPECT_EQ(controller->num_filter_states(),
              1 + 2 * 2 + 1 + 2);  // gs: a = 0, no derivative buffer
    EXPECT_EQ(controller->commanded_outputs().size(), 1u);
    EXPECT_EQ(controller->commanded_outputs()[0].name, "z");
  }
  {
    // A key of another law is not read, so the strict check refuses it.
    const ConfigNode root = ConfigNode::Parse("cascade: {gamma_s_m2: 5}\n", "test.yaml");
    const ConfigNode node = root.Child("cascade");
    const auto controller = MakeQuadAltitudeController("cascade", node, *plant, x0, u0, 200.0);
    EXPECT_EQ(controller->num_parameters(), 9);
    EXPECT_EQ(controller->num_filter_states(), 1);
    EXPECT_FALSE(controller->adaptive());
    EXPECT_THROW(root.CheckAllKeysUsed(), InputError);
  }
  {
    const ConfigNode root = ConfigNode::Parse("spr_mrac: {reference_model: custom}\n", "test.yaml");
    const ConfigNode node = root.Child("spr_mrac");
    EXPECT_THROW(ReadQuadAltitudeOptions("spr_mrac", &node, 200.0),
                 InputError);  // coefficients missing
  }
  {
    const ConfigNode root = ConfigNode::Parse(
        "mit_mrac: {reference_model: custom, reference_coefficients: [0, 20, 9, 20]}\n", "t.yaml");
    const ConfigNode node = root.Child("mit_mrac");
    const QuadAltitudeOptions o = ReadQuadAltitudeOptions("mit_mrac", &node, 400.0);
    EXPECT_EQ(o.reference.b, 20.0);
    EXPECT_EQ(o.gamma_s_m2, 7.0);
  }
  {
    const ConfigNode root = ConfigNode::Parse("spr_mrac: 3\n", "t.yaml");
    const ConfigNode scalar = root.Child("spr_mrac");
    EXPECT_THROW(ReadQuadAltitudeOptions("spr_mrac", &scalar, 200.0), InputError);
  }
  EXPECT_EQ(ReadQuadAltitudeOptions("spr_mrac", nullptr, 200.0).gamma_s_m2, 4.0);
  EXPECT_THROW(ReadQuadAltitudeOptions("cascade", nullptr, 190.0),
               InputError);  // not a multiple of 200 Hz
  EXPECT_THROW(ReadQuadAltitudeOptions("cascade", nullptr, 100.0), InputError);
  EXPECT_NO_THROW(ReadQuadAltitudeOptions("cascade", nullptr, 1000.0));
  EXPECT_TRUE(IsQuadAltitudeController("spr_mrac"));
  EXPECT_FALSE(IsQuadAltitudeController("adaptive"));
}

}  // namespace
}  // namespace heliadapt::adapt
