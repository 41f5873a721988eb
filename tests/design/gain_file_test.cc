#include "design/gain_file.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/support/cli_runner.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::design {
namespace {

GainFile MakeFile() {
  GainFile file;
  file.kind = "lq";
  file.heliadapt_version = "test";
  file.model = {{"kind", "helicopter"}, {"provenance", {{"file", "x.yaml"}, {"sha256", "abc"}}}};
  GainPoint point;
  point.states = SignalLayout({{"u", "m/s", ""}, {"q", "rad/s", ""}});
  point.inputs = SignalLayout({{"U_pcyc", "1", ""}});
  point.x0 = Eigen::Vector2d(12.0, 0.0);
  point.u0 = Eigen::VectorXd::Constant(1, 0.1);
  Eigen::MatrixXd K(1, 2);
  K << -0.5, -2.0;
  point.matrices.push_back({"K", "eq. 44", point.inputs, point.states, K});
  point.poles_achieved = Eigen::Vector2cd(std::complex<double>(-1.0, 2.0), std::complex<double>(-1.0, -2.0));
  point.residuals = {{"riccati_residual", 1e-16}};
  file.points.push_back(point);
  return file;
}

TEST(GainFile, RoundTripThroughDisk) {
  const std::string folder = testing::MakeTempDir("gains");
  const auto path = std::filesystem::path(folder) / "gains.json";
  const GainFile file = MakeFile();
  WriteGainFile(path, file);
  const GainFile back = LoadGainFile(path);
  EXPECT_EQ(back.kind, "lq");
  ASSERT_EQ(back.points.size(), 1u);
  const GainMatrix* K = back.points[0].Find("K");
  ASSERT_NE(K, nullptr);
  EXPECT_MATRIX_NEAR(K->values, file.points[0].matrices[0].values, 0.0, 0.0);
  EXPECT_EQ(K->cols.Names(), (std::vector<std::string>{"u", "q"}));
  EXPECT_EQ(K->rows[0].unit, "1");
  EXPECT_MATRIX_NEAR(back.points[0].x0, file.points[0].x0, 0.0, 0.0);
  EXPECT_NEAR(back.points[0].poles_achieved[1].imag(), -2.0, 0.0);
  std::filesystem::remove_all(folder);
}

void ExpectRefused(const nlohmann::json& json, const std::string& key_part) {
  try {
    GainFileFromJson(json, "f.json");
    ADD_FAILURE() << "accepted a bad file (expected a complaint about " << key_part << ")";
  } catch (const InputError& error) {
    EXPECT_NE(error.key().find(key_part), std::string::npos) << error.key() << ": " << error.problem();
    EXPECT_EQ(error.file(), "f.json");
  }
}

TEST(GainFile, ValidationNamesTheKey) {
  const nlohmann::json good = GainFileToJson(MakeFile());
  EXPECT_NO_THROW(GainFileFromJson(good, "f.json"));
  nlohmann::json bad = good;
  bad["schema"] = "heliadapt.gains/2";
  ExpectRefused(bad, "schema");
  bad = good;
  bad["points"][0]["matrices"]["K"]["values"][0].push_back(1.0);  // 1 x 3 for 1 x 2 signals
  ExpectRefused(bad, "matrices.K.values");
  bad = good;
  bad["points"][0]["matrices"]["K"]["values"][0][1] = "nan";
  ExpectRefused(bad, "matrices.K.values[0][1]");
  bad = good;
  bad["points"][0]["trim"]["x0"] = {1.0};
  ExpectRefused(bad, "trim.x0");
  bad = good;
  bad["kind"] = "pid";
  ExpectRefused(bad, "kind");
  bad = good;
  bad["points"][0]["trim"]["states"][1]["name"] = "u";
  ExpectRefused(bad, "trim.states[1].name");
}

TEST(GainFile, RefusesAnotherPlant) {
  const GainFile file = MakeFile();
  GainFileExpectation expected;
  expected.states = {"u", "q"};
  expected.inputs = {"U_pcyc"};
  expected.required_matrices = {"K"};
  EXPECT_NO_THROW(CheckGainFileMatches(file, expected, "f.json"));
  expected.states = {"u", "w"};
  EXPECT_THROW(CheckGainFileMatches(file, expected, "f.json"), InputError);
  expected.states = {"u", "q"};
  expected.parameter_sha256 = "def";
  try {
    CheckGainFileMatches(file, expected, "f.json");
    ADD_FAILURE() << "accepted gains for another parameter file";
  } catch (const InputError& error) {
    EXPECT_EQ(error.key(), "model.provenance.sha256");
  }
  expected.parameter_sha256.reset();
  expected.model_kind = "quadrotor";
  EXPECT_THROW(CheckGainFileMatches(file, expected, "f.json"), InputError);
}

/// The InputError LoadGainFile(path) throws; any other exception fails the test.
InputError LoadError(const std::filesystem::path& path) {
  try {
    LoadGainFile(path);
  } catch (const InputError& error) {
    return error;
  } catch (const std::exception& error) {
    ADD_FAILURE() << "a raw exception left the loader: " << error.what();
    return InputError("", 0, "", "");
  }
  ADD_FAILURE() << "no error for " << path;
  return InputError("", 0, "", "");
}

TEST(GainFile, HostileFilesGiveInputErrorsNamingFileAndKey) {
  const std::string folder = testing::MakeTempDir("gains_hostile");
  const auto path = std::filesystem::path(folder) / "gains.json";
  const std::string good = GainFileToJson(MakeFile()).dump(2);

  // A number beyond double's range: JSON allows it, nlohmann refuses it with out_of_range.
  std::string text = good;
  const std::string gain = "-0.5";
  ASSERT_NE(text.find(gain), std::string::npos);
  text.replace(text.find(gain), gain.size(), "1e400");
  testing::WriteText(path.string(), text);
  InputError error = LoadError(path);
  EXPECT_EQ(error.file(), path.string());
  EXPECT_NE(error.problem().find("1e400"), std::string::npos) << error.what();
  EXPECT_GT(error.line(), 1) << error.what();
  EXPECT_EQ(error.key(), "points[0].matrices.K.values[0][0]") << error.what();

  // A numeric sha256 (and kind) where text belongs: the checks against the plant name the key.
  nlohmann::json json = GainFileToJson(MakeFile());
  json["model"]["provenance"]["sha256"] = 12345;
  const GainFile numeric_sha = GainFileFromJson(json, "f.json");
  GainFileExpectation expected;
  expected.parameter_sha256 = "abc";
  expected.model_kind = "helicopter";
  try {
    CheckGainFileMatches(numeric_sha, expected, "f.json");
    ADD_FAILURE() << "a numeric sha256 passed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "model.provenance.sha256");
    EXPECT_NE(e.problem().find("text"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "raw exception: " << e.what();
  }
  json = GainFileToJson(MakeFile());
  json["model"]["provenance"] = "x.yaml";
  try {
    CheckGainFileMatches(GainFileFromJson(json, "f.json"), expected, "f.json");
    ADD_FAILURE() << "a provenance that is not an object passed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "model.provenance");
  } catch (const std::exception& e) {
    ADD_FAILURE() << "raw exception: " << e.what();
  }

  // A folder, a device and an empty file.
  error = LoadError(folder);
  EXPECT_EQ(error.file(), folder);
  EXPECT_NE(error.problem().find("folder"), std::string::npos) << error.what();
  error = LoadError("/dev/zero");
  EXPECT_NE(error.problem().find("not a regular file"), std::string::npos) << error.what();
  testing::WriteText(path.string(), "");
  error = LoadError(path);
  EXPECT_NE(error.problem().find("JSON"), std::string::npos) << error.what();
  std::filesystem::remove_all(folder);
}

TEST(GainFile, ScheduleInterpolatesLinearlyAndClamps) {
  GainFile file = MakeFile();
  file.schedule = GainSchedule{"point_index", "1", "linear"};
  file.points[0].schedule_value = 0.0;
  GainPoint second = file.points[0];
  second.schedule_value = 2.0;
  second.matrices[0].values *= 3.0;
  file.points.push_back(second);
  const nlohmann::json json = GainFileToJson(file);
  const GainFile back = GainFileFromJson(json, "f.json");
  const GainPoint mid = InterpolateSchedule(back, 1.0);
  EXPECT_MATRIX_NEAR(mid.matrices[0].values, 2.0 * file.points[0].matrices[0].values, 1e-15, 0.0);
  EXPECT_MATRIX_NEAR(InterpolateSchedule(back, 5.0).matrices[0].values, second.matrices[0].values, 0.0, 0.0);
  nlohmann::json bad = json;
  bad["points"][1]["schedule_value"] = 0.0;
  ExpectRefused(bad, "points[1].schedule_value");
}

}  // namespace
}  // namespace heliadapt::design
