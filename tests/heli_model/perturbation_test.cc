// A `perturb:` entry that names no parameter, or that makes a value impossible, is the user's
// configuration's error: its file, line and key, never the shipped parameter file's.
#include <string>

#include <gtest/gtest.h>

#include "core/config.h"
#include "heli_model/model_factory.h"
#include "tests/support/cli_runner.h"

namespace heliadapt::testing {
namespace {

/// The InputError building the plant of `model_text` (a configuration's `model:` value) throws.
InputError PlantError(const std::string& config_text) {
  const ConfigNode root = ConfigNode::Parse(config_text, "/home/user/flight.yaml");
  try {
    model::MakePlantFromConfig(root.Child("model"));
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "no InputError for\n" << config_text;
  return InputError("", 0, "", "");
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PerturbationTest, ImpossibleValueAfterPerturbationIsBlamedOnTheConfiguration) {
  const InputError error = PlantError(
      "model:\n"
      "  params: xcell60\n"
      "  perturb:\n"
      "    m_e: {scale: 1.2}\n"
      "    Iyy: {scale: 0}\n");
  EXPECT_EQ(error.file(), "/home/user/flight.yaml");
  EXPECT_EQ(error.line(), 5);
  EXPECT_EQ(error.key(), "model.perturb.Iyy");
  EXPECT_TRUE(Contains(error.problem(), "Iyy = 0 kg m^2")) << error.what();
  EXPECT_TRUE(Contains(error.problem(), "physically impossible")) << error.what();
  // The shipped file is named as where the unperturbed value came from, not as the culprit.
  EXPECT_TRUE(Contains(error.problem(), "xcell60.yaml")) << error.what();
}

TEST(PerturbationTest, UnknownNameIsBlamedOnTheConfigurationWithASuggestion) {
  const InputError error = PlantError("model: {params: xcell60, perturb: {Iyyy: {scale: 1.1}}}\n");
  EXPECT_EQ(error.file(), "/home/user/flight.yaml");
  EXPECT_EQ(error.line(), 1);
  EXPECT_EQ(error.key(), "model.perturb.Iyyy");
  EXPECT_TRUE(Contains(error.problem(), "did you mean 'Iyy'")) << error.what();

  const InputError quad = PlantError("model:\n  params: mambo\n  perturb:\n    mas: {scale: 1.5}\n");
  EXPECT_EQ(quad.line(), 4);
  EXPECT_EQ(quad.key(), "model.perturb.mas");
  EXPECT_TRUE(Contains(quad.problem(), "did you mean 'mass'")) << quad.what();
}

TEST(PerturbationTest, CrossParameterCheckBrokenByAPerturbationIsBlamedOnIt) {
  // Ixx Izz - Ixz^2 <= 0 after the offset: the inertia matrix is no longer positive definite.
  const InputError error = PlantError("model:\n  params: xcell60\n  perturb:\n    Ixz: {offset: 10}\n");
  EXPECT_EQ(error.file(), "/home/user/flight.yaml");
  EXPECT_EQ(error.line(), 4);
  EXPECT_EQ(error.key(), "model.perturb.Ixz");
  EXPECT_TRUE(Contains(error.problem(), "positive definite")) << error.what();
  // The hinge offset check involves R_mr: shrinking the rotor moves the hinge outside it.
  const InputError hinge = PlantError("model:\n  params: xcell60\n  perturb: {R_mr: {scale: 0.005}}\n");
  EXPECT_EQ(hinge.line(), 3);
  EXPECT_EQ(hinge.key(), "model.perturb.R_mr");
}

TEST(PerturbationTest, ValidPerturbationsStillApply) {
  const ConfigNode root = ConfigNode::Parse("model: {params: mambo, perturb: {mass: {scale: 1.5}}}\n", "f.yaml");
  const auto plant = model::MakePlantFromConfig(root.Child("model"));
  EXPECT_EQ(plant->ProvenanceJson()["perturbations"][0]["name"], "mass");
  EXPECT_EQ(plant->ProvenanceJson()["perturbations"][0]["scale"], 1.5);
}

}  // namespace
}  // namespace heliadapt::testing
