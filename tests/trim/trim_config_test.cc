// The `trim:` section reader (strict keys, units at the boundary) and every shipped example,
// solved through the library exactly as `heliadapt trim` does.
#include <gtest/gtest.h>

#include <cmath>

#include "heli_model/model_factory.h"
#include "tests/support/cli_runner.h"
#include "tests/trim/toy_plant.h"
#include "trim/trim.h"

namespace heliadapt::testing {
namespace {

TEST(TrimConfig, FeetPerSecondAndDegreesConvertToSI) {
  const auto plant = MakeToyPlant();
  const ConfigNode node = ConfigNode::Parse(
      "maneuver: {kind: turn, speed: {value: 10, unit: ft/s}, turn_rate: {value: 5, unit: "
      "deg/s}}\n",
      "t.yaml");
  const trim::TrimSetup setup = trim::ReadTrimSetup(node, plant);
  node.CheckAllKeysUsed();
  ASSERT_EQ(setup.points.size(), 1u);
  EXPECT_DOUBLE_EQ(setup.points[0].Variable("u").value, 3.048);
  EXPECT_DOUBLE_EQ(setup.points[0].Row("psi").commanded, 5.0 * M_PI / 180.0);
}

TEST(TrimConfig, GeneralSpecificationByName) {
  const auto plant = MakeToyPlant();
  const ConfigNode node = ConfigNode::Parse(
      "maneuver:\n"
      "  kind: general\n"
      "  fixed: {u: 2.0, v: 0, w: 0, psi: 0, Omega: 157.1}\n"
      "  free: {U_col: {guess: 0.12, min: 0.0, max: 0.25}}\n"
      "  derivatives: {x: 2.0}\n"
      "  exclude_derivatives: [z]\n"
      "  weights: {w: 10}\n"
      "options: {simplex: nelder_mead, residual_tolerance: 1e-9}\n",
      "t.yaml");
  const trim::TrimSetup setup = trim::ReadTrimSetup(node, plant);
  node.CheckAllKeysUsed();
  const trim::Maneuver& m = setup.points[0];
  EXPECT_TRUE(m.Variable("u").fixed);
  EXPECT_EQ(m.Variable("U_col").upper, 0.25);
  EXPECT_EQ(m.Variable("U_col").bound_source, "config");
  EXPECT_TRUE(m.Row("x").constrained);
  EXPECT_EQ(m.Row("x").commanded, 2.0);
  EXPECT_FALSE(m.Row("z").constrained);
  EXPECT_EQ(m.Row("w").weight, 10.0);
  EXPECT_EQ(setup.options.simplex, trim::SimplexAlgorithm::kNelderMead);
  EXPECT_EQ(setup.options.residual_tolerance, 1e-9);
  // u = 2 m/s with the x rate 2 m/s and w fixed to 0 is level flight with theta = 0; the toy's
  // drag then needs a pitch, so this over-constrained maneuver must fail rather than pass.
  const trim::TrimResult result = trim::SolveTrim(plant, m, setup.options);
  EXPECT_FALSE(result.ok) << result.BriefReport();
}

TEST(TrimConfig, BadInputNamesKeyAndLine) {
  const auto plant = MakeToyPlant();
  auto expect_error = [&plant](const std::string& text, const std::string& expected) {
    const ConfigNode node = ConfigNode::Parse(text, "bad.yaml");
    try {
      trim::ReadTrimSetup(node, plant);
      node.CheckAllKeysUsed();
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
  };
  expect_error("maneuver: {kind: turn, speed: {value: 5, unit: deg}, turn_rate: 0.1}\n",
               "not a unit of m/s");
  expect_error("maneuver: {kind: hover, fixed: {wobble: 1}}\n", "no state or input 'wobble'");
  expect_error("maneuver: {kind: hovr}\n", "kind");
  expect_error("maneuver: {kind: hover}\nschedule: {points: []}\n", "exactly one");
  expect_error("maneuver: {kind: hover}\noptions: {residual_tolerance: -1}\n",
               "residual_tolerance");
  expect_error("maneuver: {kind: hover, colour: red}\n", "bad.yaml:1");
}

TEST(TrimConfig, AbsurdManeuverValuesAreInputErrorsAtTheirKey) {
  const auto plant = MakeToyPlant();
  auto expect_error = [&plant](const std::string& text, const std::string& key, const std::string& expected) {
    const ConfigNode node = ConfigNode::Parse(text, "bad.yaml");
    try {
      trim::ReadTrimSetup(node, plant);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), "bad.yaml") << text;
      EXPECT_EQ(error.line(), 1) << text;
      EXPECT_EQ(error.key(), key) << error.what();
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
  };
  expect_error("maneuver: {kind: straight, forward: 1e308}\n", "maneuver.forward", "-200 to 200 m/s");
  expect_error("maneuver: {kind: straight, forward: {value: 1e300, unit: kn}}\n", "maneuver.forward", "m/s");
  expect_error("maneuver: {kind: straight, climb: -1e9}\n", "maneuver.climb", "m/s");
  expect_error("maneuver: {kind: straight, right: 500}\n", "maneuver.right", "m/s");
  expect_error("maneuver: {kind: straight, speed: 1e5}\n", "maneuver.speed", "m/s");
  expect_error("maneuver: {kind: straight, speed: 10, flight_path_angle: 4}\n", "maneuver.flight_path_angle",
               "rad");
  expect_error("maneuver: {kind: turn, speed: 10, turn_rate: 1e10}\n", "maneuver.turn_rate", "rad/s");
  expect_error("maneuver: {kind: hover, psi: 1e20}\n", "maneuver.psi", "rad");
  expect_error("maneuver: {kind: hover, altitude: -10}\n", "maneuver.altitude", "underground");
  expect_error("maneuver: {kind: hover, altitude: {value: -1, unit: ft}}\n", "maneuver.altitude", "underground");
  expect_error("maneuver: {kind: hover, altitude: 1e9}\n", "maneuver.altitude", "m");
  expect_error("maneuver: {kind: hover, rotor_speed: -5}\n", "maneuver.rotor_speed", "rad/s");
  expect_error("maneuver: {kind: hover, fixed: {u: 1e308}}\n", "maneuver.fixed.u", "magnitude");
  expect_error("maneuver: {kind: hover, free: {U_col: {guess: 1e300}}}\n", "maneuver.free.U_col.guess",
               "magnitude");
  expect_error("maneuver: {kind: general, fixed: {u: 0, v: 0, w: 0}, derivatives: {x: 1e300}}\n",
               "maneuver.derivatives.x", "magnitude");
  expect_error("schedule: {circle: {center_forward: 1e308, radius: 1}}\n", "schedule.circle.center_forward", "m/s");
  expect_error("schedule: {circle: {center_forward: 5, radius: 1, altitude: -3}}\n", "schedule.circle.altitude",
               "underground");
  // Ordinary values still pass.
  const ConfigNode fine = ConfigNode::Parse(
      "maneuver: {kind: straight, forward: {value: 100, unit: kn}, climb: -5, psi: {value: -180, unit: deg}, "
      "altitude: 0}\n",
      "ok.yaml");
  EXPECT_NO_THROW(trim::ReadTrimSetup(fine, plant));
}

struct ExampleCase {
  const char* file;
  bool feasible;
};

class TrimExampleTest : public ::testing::TestWithParam<ExampleCase> {};

TEST_P(TrimExampleTest, SolvesAsDocumented) {
  const ExampleCase example = GetParam();
  const ConfigNode root = ConfigNode::LoadFile(SourcePath(std::string("examples/") + example.file));
  std::unique_ptr<model::Plant> plant;
  try {
    plant = model::MakePlantFromConfig(root.Child("model"));
  } catch (const InputError& error) {
    GTEST_SKIP() << "model not available: " << error.what();
  }
  trim::TrimSetup setup = trim::ReadTrimSetup(root.Child("trim"), *plant);
  root.CheckAllKeysUsed();
  const auto results = trim::SolveTrimSetup(*plant, setup);
  for (const auto& result : results) {
    EXPECT_EQ(result.ok, example.feasible) << result.BriefReport();
    if (example.feasible) {
      EXPECT_LE(result.residual_inf, 1e-10);
    }
    std::printf(
        "%s: ok %d residual_inf %.2e, stage1 %d evals %.2f ms, stage2 %d iterations %.2f ms%s%s\n",
        example.file, result.ok, result.residual_inf, result.stage1.iterations,
        result.stage1.seconds * 1e3, result.stage2.iterations, result.stage2.seconds * 1e3,
        result.ok ? "" : "\n  ", result.message.c_str());
  }
  const nlohmann::json body = trim::TrimReportJson(setup, results, *plant);
  EXPECT_EQ(body["all_ok"], example.feasible);
}

INSTANTIATE_TEST_SUITE_P(
    Examples, TrimExampleTest,
    ::testing::Values(
        ExampleCase{"trim_hover.yaml", true}, ExampleCase{"trim_forward_28fts.yaml", true},
        ExampleCase{"trim_forward_34fts.yaml", true}, ExampleCase{"trim_forward_40fts.yaml", true},
        ExampleCase{"trim_climb_5fts.yaml", true}, ExampleCase{"trim_climb_10fts.yaml", true},
        ExampleCase{"trim_climb_throttle_held.yaml", true},
        ExampleCase{"trim_turn_2.5dps.yaml", true}, ExampleCase{"trim_turn_5dps.yaml", true},
        ExampleCase{"trim_circle_schedule.yaml", true}, ExampleCase{"trim_quad_hover.yaml", true},
        ExampleCase{"trim_quad_mass_1.27.yaml", true}, ExampleCase{"trim_quad_mass_1.5.yaml", true},
        ExampleCase{"trim_quad_mass_1.62.yaml", true},
        ExampleCase{"trim_quad_mass_2.3.yaml", false},
        ExampleCase{"trim_climb_too_steep.yaml", false}));

}  // namespace
}  // namespace heliadapt::testing
