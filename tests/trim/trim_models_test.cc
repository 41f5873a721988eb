// The trim on the real plants (shipped parameter files): quadrotor hover over the seed-000 mass
// range, the helicopter's paper maneuvers. Known solutions where a hand value exists (hover
// thrust = weight), residual and feasibility checks everywhere else.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "core/data_path.h"
#include "heli_model/model_factory.h"
#include "trim/trim.h"

namespace heliadapt::testing {
namespace {

constexpr double kFtS = 0.3048;
constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<model::Plant> LoadOrSkip(const std::string& name, double mass_scale = 1.0,
                                         const std::string& mass_parameter = "mass") {
  const auto file = ResolveModelFile(name);
  if (file.empty()) return nullptr;
  model::PlantOptions options;
  if (mass_scale != 1.0) options.perturbations.push_back({mass_parameter, mass_scale, 0.0});
  try {
    return model::MakePlant(file, options);
  } catch (const InputError&) {
    return nullptr;  // model still a placeholder
  }
}

class QuadMassTest : public ::testing::TestWithParam<double> {};

TEST_P(QuadMassTest, MamboHoverThrustEqualsWeight) {
  const double scale = GetParam();
  const auto plant = LoadOrSkip("mambo", scale);
  if (!plant) GTEST_SKIP() << "mambo not available";
  const trim::TrimResult result =
      trim::SolveTrim(*plant, trim::MakeHoverManeuver(*plant), trim::TrimOptions());
  ASSERT_TRUE(result.ok) << result.BriefReport();
  EXPECT_LE(result.residual_inf, 1e-10);
  EXPECT_NEAR(result.euler_rad[0], 0.0, 1e-9);
  EXPECT_NEAR(result.euler_rad[1], 0.0, 1e-9);
  // Four equal commands (symmetric X layout, yaw torques cancel in pairs).
  for (int j = 1; j < 4; ++j) EXPECT_NEAR(result.u0[j], result.u0[0], 1e-6 * result.u0[0]);
  std::printf(
      "mambo x%.2f hover: U = %.4f, residual_inf %.2e, stage1 %d evals %.2f ms, stage2 %d it %.2f "
      "ms\n",
      scale, result.u0[0], result.residual_inf, result.stage1.iterations,
      result.stage1.seconds * 1e3, result.stage2.iterations, result.stage2.seconds * 1e3);
}

INSTANTIATE_TEST_SUITE_P(SeedMasses, QuadMassTest, ::testing::Values(1.0, 1.27, 1.5, 1.62));

TEST(TrimModels, MamboAt2_3xMassCannotHover) {
  const auto plant = LoadOrSkip("mambo", 2.3);
  if (!plant) GTEST_SKIP() << "mambo not available";
  const trim::TrimResult result =
      trim::SolveTrim(*plant, trim::MakeHoverManeuver(*plant), trim::TrimOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.worst_residual, "w_dot") << result.message;
  EXPECT_NE(result.message.find("at upper bound 500"), std::string::npos) << result.message;
  std::printf("%s\n", result.message.c_str());
}

TEST(TrimModels, HelicopterPaperManeuvers) {
  const auto plant = LoadOrSkip("xcell60");
  if (!plant) GTEST_SKIP() << "helicopter model not available yet";
  std::vector<trim::Maneuver> maneuvers = {trim::MakeHoverManeuver(*plant)};
  for (double v : {28.0, 34.0, 40.0})
    maneuvers.push_back(trim::MakeStraightManeuver(*plant, v * kFtS, 0.0, 0.0));
  for (double w : {5.0, 10.0})
    maneuvers.push_back(trim::MakeStraightManeuver(*plant, 0.0, 0.0, w * kFtS));
  for (double rate : {2.5, 5.0})
    maneuvers.push_back(trim::MakeTurnManeuver(*plant, 5.0 * kFtS, rate * kDeg));
  for (const auto& maneuver : maneuvers) {
    const trim::TrimResult result = trim::SolveTrim(*plant, maneuver, trim::TrimOptions());
    EXPECT_TRUE(result.ok) << result.BriefReport();
    EXPECT_LE(result.residual_inf, 1e-10) << maneuver.description;
    std::printf("%s\n", result.BriefReport().c_str());
  }
}

}  // namespace
}  // namespace heliadapt::testing

namespace heliadapt::testing {
namespace {

// Evidence (issue 4): from random initial guesses (uniform within the bounds of every free
// unknown except the attitude X_a, which keeps its commanded value), how often stage 2 alone
// and both stages reach the reference trim.
TEST(TrimModels, HelicopterRandomStartsEvidence) {
  const auto plant = LoadOrSkip("xcell60");
  if (!plant) GTEST_SKIP() << "helicopter model not available yet";
  const int starts = 40;
  for (const auto& maneuver :
       {trim::MakeHoverManeuver(*plant), trim::MakeStraightManeuver(*plant, 40 * kFtS, 0, 0),
        trim::MakeTurnManeuver(*plant, 5.0 * kFtS, 5.0 * kDeg)}) {
    const trim::TrimResult reference = trim::SolveTrim(*plant, maneuver, trim::TrimOptions());
    ASSERT_TRUE(reference.ok) << reference.BriefReport();
    const auto stats =
        trim::CompareRandomStarts(*plant, maneuver, trim::TrimOptions(), reference, starts, 2026);
    std::printf(
        "%s, %d random starts: true trim found by stage 2 alone %.0f %% (other trim %d), both "
        "stages %.0f %% "
        "(other trim %d)\n",
        maneuver.description.c_str(), starts, 100.0 * stats.stage2_only_rate(),
        stats.stage2_only_other_trim, 100.0 * stats.both_stages_rate(),
        stats.both_stages_other_trim);
    EXPECT_GE(stats.both_stages_found, stats.stage2_only_found - 2) << maneuver.description;
    EXPECT_GE(stats.both_stages_rate(), 0.9) << maneuver.description;
    // The tail thrust rises with U_ped (tests/heli_model/inflow_test.cc), so there is one yaw
    // balance: no start converges to a second equilibrium.
    EXPECT_EQ(stats.stage2_only_other_trim, 0) << maneuver.description;
    EXPECT_EQ(stats.both_stages_other_trim, 0) << maneuver.description;
  }
}

}  // namespace
}  // namespace heliadapt::testing
