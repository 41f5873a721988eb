#pragma once
// Reading a user's input file (configuration, parameter set, gain file) whole, with a size
// limit: a device such as /dev/zero, a pipe, a folder or a file larger than the limit is an
// InputError before anything is read, never a read until memory runs out.

#include <cstddef>
#include <filesystem>
#include <string>

namespace heliadapt {

/// Largest configuration or parameter file read (YAML): 4 MiB, about a thousand times the
/// largest shipped one.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{4} << 20;

/// The bytes of the regular file `path`. Throws InputError (file = path) when it does not
/// exist, is not a regular file (folder, device, pipe, socket), is larger than `max_bytes`
/// (also when it grows beyond it while being read) or cannot be read. `what` names the kind of
/// file in the message, e.g. "configuration file".
std::string ReadInputFile(const std::filesystem::path& path, const std::string& what,
                          std::size_t max_bytes = kMaxConfigBytes);

}  // namespace heliadapt
