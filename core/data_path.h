#pragma once
// Finding the data that ships with heliadapt (model parameter files, examples).

#include <filesystem>
#include <string>
#include <vector>

namespace heliadapt {

/// <prefix> when the running program is <prefix>/bin/NAME (read from /proc/self/exe), else an
/// empty path (e.g. a program in the build tree).
std::filesystem::path InstalledPrefix();

/// Folders searched for shipped data, in order: $HELIADAPT_DATA_DIR, <prefix>/share/heliadapt
/// of the prefix the running program is installed in (<prefix>/bin), the source tree the
/// program was built from, the configured install prefix's share/heliadapt.
std::vector<std::filesystem::path> DataDirectories();

/// Resolves a model given by name ("xcell60", "mambo") or by parameter file path. A path
/// (relative to `base_dir` when relative) is used as is when it exists; a bare name is
/// looked up as heli_model/params/<name>.yaml in DataDirectories(). Returns an empty path
/// when nothing matches.
std::filesystem::path ResolveModelFile(const std::string& name_or_path,
                                       const std::filesystem::path& base_dir = {});

/// The names of the shipped parameter files (without .yaml).
std::vector<std::string> ShippedModelNames();

}  // namespace heliadapt
