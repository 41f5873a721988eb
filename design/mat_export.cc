#include "design/mat_export.h"

#include <matio.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"

namespace heliadapt::design {
namespace {

std::string Names(const SignalLayout& layout) {
  std::string out;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    out += (i ? "," : "") + layout[i].name;
    if (!layout[i].unit.empty()) out += " [" + layout[i].unit + "]";
  }
  return out;
}

class MatWriter {
 public:
  explicit MatWriter(const std::string& path) : path_(path) {
    mat_ = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    if (mat_ == nullptr) throw std::runtime_error("cannot create the MAT file " + path);
  }
  ~MatWriter() {
    if (mat_ != nullptr) Mat_Close(mat_);
  }
  MatWriter(const MatWriter&) = delete;
  MatWriter& operator=(const MatWriter&) = delete;

  void Matrix(const std::string& name, const Eigen::MatrixXd& values) {
    // MATLAB is column-major like Eigen's default: the data go as they are.
    const Eigen::MatrixXd copy = values;
    size_t dims[2] = {static_cast<size_t>(copy.rows()), static_cast<size_t>(copy.cols())};
    Write(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(copy.data()), 0), name);
  }
  void Text(const std::string& name, const std::string& text) {
    size_t dims[2] = {1, text.size()};
    Write(Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0), name);
  }
  void Close() {
    if (Mat_Close(mat_) != 0) {
      mat_ = nullptr;
      throw std::runtime_error("cannot finish the MAT file " + path_);
    }
    mat_ = nullptr;
  }

 private:
  void Write(matvar_t* var, const std::string& name) {
    if (var == nullptr) throw std::runtime_error("cannot create MAT variable " + name);
    const int status = Mat_VarWrite(mat_, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
    if (status != 0) throw std::runtime_error("cannot write MAT variable " + name + " to " + path_);
  }
  std::string path_;
  mat_t* mat_ = nullptr;
};

}  // namespace

void WriteGainFileMat(const std::filesystem::path& path, const GainFile& file) {
  HELIADAPT_CHECK(!file.points.empty(), "a gain file has at least one point");
  const std::filesystem::path temporary =
      path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  try {
    MatWriter mat(temporary.string());
    mat.Text("schema", kGainSchema);
    mat.Text("kind", file.kind);
    mat.Text("heliadapt_version", file.heliadapt_version);
    const bool scheduled = file.points.size() > 1;
    if (scheduled) {
      Eigen::MatrixXd values(1, static_cast<Eigen::Index>(file.points.size()));
      for (std::size_t k = 0; k < file.points.size(); ++k) {
        values(0, static_cast<Eigen::Index>(k)) = file.points[k].schedule_value.value_or(static_cast<double>(k));
      }
      mat.Matrix("schedule_values", values);
      if (file.schedule) mat.Text("schedule_variable", file.schedule->variable);
    }
    mat.Text("state_names", Names(file.points.front().states));
    mat.Text("input_names", Names(file.points.front().inputs));
    for (std::size_t k = 0; k < file.points.size(); ++k) {
      const GainPoint& point = file.points[k];
      const std::string suffix = scheduled ? "_" + std::to_string(k + 1) : "";
      if (point.x0.size()) mat.Matrix("x0" + suffix, point.x0);
      if (point.u0.size()) mat.Matrix("u0" + suffix, point.u0);
      for (const GainMatrix& m : point.matrices) {
        mat.Matrix(m.name + suffix, m.values);
        if (k == 0) {
          mat.Text(m.name + "_rows", Names(m.rows));
          mat.Text(m.name + "_cols", Names(m.cols));
        }
      }
    }
    mat.Close();
    std::filesystem::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace heliadapt::design
