#include "design/mat_export.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/data_path.h"
#include "core/error.h"
#include "design/matio_plugin.h"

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

// Where libheliadapt_matio.so may be, in order: $HELIADAPT_MATIO_PLUGIN, <prefix>/LIBDIR/heliadapt
// beside an installed <prefix>/bin program, the build tree, the configured install prefix.
std::vector<std::filesystem::path> PluginCandidates() {
  std::vector<std::filesystem::path> candidates;
  if (const char* given = std::getenv("HELIADAPT_MATIO_PLUGIN")) candidates.emplace_back(given);
  if (const std::filesystem::path prefix = InstalledPrefix(); !prefix.empty()) {
    candidates.push_back(prefix / HELIADAPT_MATIO_PLUGIN_RELATIVE);
  }
  candidates.emplace_back(HELIADAPT_MATIO_PLUGIN_BUILD);
  candidates.emplace_back(HELIADAPT_MATIO_PLUGIN_INSTALL);
  return candidates;
}

using WriteFunction = int (*)(const char*, const HeliadaptMatVariable*, size_t, char*, size_t);

// The plugin's writer, loaded once per process and kept (it is never unloaded).
WriteFunction LoadWriter() {
  static const WriteFunction writer = [] {
    std::string tried;
    for (const auto& candidate : PluginCandidates()) {
      std::error_code error;
      if (!std::filesystem::is_regular_file(candidate, error)) {
        tried += "\n  " + candidate.string() + " (absent)";
        continue;
      }
      void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        tried += "\n  " + candidate.string() + " (" + ::dlerror() + ")";
        continue;
      }
      if (void* symbol = ::dlsym(handle, HELIADAPT_MATIO_WRITE_SYMBOL)) return reinterpret_cast<WriteFunction>(symbol);
      tried += "\n  " + candidate.string() + " (no " HELIADAPT_MATIO_WRITE_SYMBOL ")";
    }
    throw std::runtime_error("the MAT export needs libheliadapt_matio.so (built with heliadapt, needs libmatio); tried:" +
                             tried);
  }();
  return writer;
}

// The variables of one MAT file, owning their data until written.
class MatVariables {
 public:
  void Matrix(const std::string& name, const Eigen::MatrixXd& values) {
    names_.push_back(name);
    matrices_.push_back(values);  // column-major like MATLAB: the data go as they are
    const Eigen::MatrixXd& m = matrices_.back();
    entries_.push_back({nullptr, static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols()), m.data(), nullptr, 0});
  }
  void Text(const std::string& name, const std::string& text) {
    names_.push_back(name);
    texts_.push_back(text);
    entries_.push_back({nullptr, 1, texts_.back().size(), nullptr, texts_.back().data(), texts_.back().size()});
  }
  void WriteTo(const std::string& path) {
    for (std::size_t i = 0; i < entries_.size(); ++i) entries_[i].name = names_[i].c_str();
    char error[512] = {};
    if (LoadWriter()(path.c_str(), entries_.data(), entries_.size(), error, sizeof error) != 0) {
      throw std::runtime_error(error);
    }
  }

 private:
  // Deques: adding an element never moves the earlier ones the entries point into.
  std::deque<std::string> names_;
  std::deque<Eigen::MatrixXd> matrices_;
  std::deque<std::string> texts_;
  std::vector<HeliadaptMatVariable> entries_;
};

}  // namespace

void WriteGainFileMat(const std::filesystem::path& path, const GainFile& file) {
  HELIADAPT_CHECK(!file.points.empty(), "a gain file has at least one point");
  const std::filesystem::path temporary =
      path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  try {
    MatVariables mat;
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
    mat.WriteTo(temporary.string());
    std::filesystem::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace heliadapt::design
