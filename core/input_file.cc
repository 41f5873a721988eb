#include "core/input_file.h"

#include <algorithm>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace heliadapt {
namespace {

std::string FormatBytes(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 20)) return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (std::uintmax_t{1} << 10)) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace

std::string ReadInputFile(const std::filesystem::path& path, const std::string& what, std::size_t max_bytes) {
  const std::string label = path.string();
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    throw InputError(label, 0, "", "cannot open the " + what + ": no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(label, 0, "", "is a folder, not a " + what);
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(label, 0, "", "is not a regular file (a device, pipe or socket): give a " + what);
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw InputError(label, 0, "", "cannot read the " + what + ": " + error.message());
  const std::string limit = "a " + what + " is limited to " + FormatBytes(max_bytes);
  if (size > max_bytes) throw InputError(label, 0, "", "is " + FormatBytes(size) + ": " + limit);
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(label, 0, "", "cannot open the " + what + " for reading");
  // Read at most one byte past the limit: the file may grow between the size check and here.
  std::string bytes(static_cast<std::size_t>(size) + 1, '\0');
  std::size_t total = 0;
  while (total <= max_bytes) {
    if (total == bytes.size()) bytes.resize(std::min(bytes.size() * 2, max_bytes + 1));
    stream.read(bytes.data() + total, static_cast<std::streamsize>(bytes.size() - total));
    total += static_cast<std::size_t>(stream.gcount());
    if (!stream) break;
  }
  if (stream.bad()) throw InputError(label, 0, "", "cannot read the " + what);
  if (total > max_bytes) throw InputError(label, 0, "", "grew past the limit while being read: " + limit);
  bytes.resize(total);
  return bytes;
}

}  // namespace heliadapt
