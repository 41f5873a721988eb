#include "core/data_path.h"

#include <algorithm>
#include <cstdlib>

#include "core/version.h"

namespace heliadapt {

std::filesystem::path InstalledPrefix() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error || exe.parent_path().filename() != "bin") return {};
  return exe.parent_path().parent_path();
}

namespace {

// <prefix>/share/heliadapt beside an installed program (empty when there is none).
std::filesystem::path InstalledBesideExecutable() {
  const std::filesystem::path prefix = InstalledPrefix();
  if (prefix.empty()) return {};
  std::error_code error;
  const std::filesystem::path share = prefix / "share" / "heliadapt";
  return std::filesystem::is_directory(share, error) ? share : std::filesystem::path();
}

}  // namespace

std::vector<std::filesystem::path> DataDirectories() {
  std::vector<std::filesystem::path> folders;
  if (const char* override_dir = std::getenv("HELIADAPT_DATA_DIR")) folders.emplace_back(override_dir);
  if (auto beside = InstalledBesideExecutable(); !beside.empty()) folders.push_back(std::move(beside));
  folders.emplace_back(kSourceDataDir);
  folders.emplace_back(kInstallDataDir);
  return folders;
}

std::filesystem::path ResolveModelFile(const std::string& name_or_path,
                                       const std::filesystem::path& base_dir) {
  std::filesystem::path candidate(name_or_path);
  if (candidate.is_relative() && !base_dir.empty()) candidate = base_dir / candidate;
  std::error_code error;
  if (std::filesystem::is_regular_file(candidate, error)) return candidate.lexically_normal();
  if (name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".yaml")) return {};
  for (const auto& folder : DataDirectories()) {
    const auto file = folder / "heli_model" / "params" / (name_or_path + ".yaml");
    if (std::filesystem::is_regular_file(file, error)) return file;
  }
  return {};
}

std::vector<std::string> ShippedModelNames() {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& folder : DataDirectories()) {
    const auto params = folder / "heli_model" / "params";
    if (!std::filesystem::is_directory(params, error)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(params, error)) {
      if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
    }
    if (!names.empty()) break;
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace heliadapt
