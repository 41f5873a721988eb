#include "design/mat_export.h"

#include <matio.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"
#include "tests/support/matrix_compare.h"

namespace heliadapt::design {
namespace {

Eigen::MatrixXd ReadMatrix(mat_t* mat, const char* name) {
  matvar_t* var = Mat_VarRead(mat, name);
  EXPECT_NE(var, nullptr) << name;
  if (var == nullptr) return {};
  EXPECT_EQ(var->class_type, MAT_C_DOUBLE);
  Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(var->data),
                                                         static_cast<Eigen::Index>(var->dims[0]),
                                                         static_cast<Eigen::Index>(var->dims[1]));
  Mat_VarFree(var);
  return m;
}

std::string ReadText(mat_t* mat, const char* name) {
  matvar_t* var = Mat_VarRead(mat, name);
  EXPECT_NE(var, nullptr) << name;
  if (var == nullptr) return {};
  std::string text(static_cast<const char*>(var->data), var->dims[1]);
  Mat_VarFree(var);
  return text;
}

GainFile TwoPointSchedule() {
  GainFile file;
  file.kind = "lq";
  file.heliadapt_version = "test";
  file.schedule = GainSchedule{"u", "m/s", "linear"};
  for (int k = 0; k < 2; ++k) {
    GainPoint point;
    point.schedule_value = 10.0 + k;
    point.states = SignalLayout({{"u", "m/s", ""}, {"w", "m/s", ""}, {"q", "rad/s", ""}});
    point.inputs = SignalLayout({{"U_col", "rad", ""}, {"U_pcyc", "rad", ""}});
    point.x0 = Eigen::Vector3d(10.0 + k, 0.1, 0.0);
    point.u0 = Eigen::Vector2d(0.14, -0.02);
    Eigen::MatrixXd K(2, 3);
    K << 1, 2, 3, 4, 5, 6 + k;  // not symmetric, so a transposed write would show
    point.matrices.push_back({"K", "u = K x", point.inputs, point.states, K});
    file.points.push_back(point);
  }
  return file;
}

TEST(MatExportTest, ScheduleRoundTripsThroughMatio) {
  const std::string folder = testing::MakeTempDir("mat_export");
  const std::filesystem::path path = std::filesystem::path(folder) / "gains.mat";
  const GainFile file = TwoPointSchedule();
  WriteGainFileMat(path, file);
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  EXPECT_MATRIX_NEAR(ReadMatrix(mat, "K_1"), file.points[0].matrices[0].values, 0.0, 0.0);
  EXPECT_MATRIX_NEAR(ReadMatrix(mat, "K_2"), file.points[1].matrices[0].values, 0.0, 0.0);
  EXPECT_MATRIX_NEAR(ReadMatrix(mat, "x0_2"), Eigen::MatrixXd(file.points[1].x0), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(ReadMatrix(mat, "schedule_values"), Eigen::MatrixXd(Eigen::RowVector2d(10.0, 11.0)), 0.0, 0.0);
  EXPECT_EQ(ReadText(mat, "K_rows"), "U_col [rad],U_pcyc [rad]");
  EXPECT_EQ(ReadText(mat, "kind"), "lq");
  EXPECT_EQ(ReadText(mat, "schema"), kGainSchema);
  Mat_Close(mat);
  // Whole or absent: no temporary file is left next to it.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(folder);
}

TEST(MatExportTest, UnwritableFolderThrowsAndLeavesNothing) {
  EXPECT_THROW(WriteGainFileMat("/nonexistent_folder_heliadapt/gains.mat", TwoPointSchedule()), std::runtime_error);
}

}  // namespace
}  // namespace heliadapt::design
