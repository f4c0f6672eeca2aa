#include "common/binary_io.h"

#include <fmt/format.h>

#include <fstream>

#include "pgff/common/error.h"
#include "pgff/common/input_file.h"

namespace pgff::loaders {

std::vector<char> ReadFileBytes(const std::filesystem::path& path) {
  RequireRegularFile(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  const std::streamsize size = in.tellg();
  std::vector<char> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(bytes.data(), size))
    throw InputError(fmt::format("{}: read failed", path.string()));
  return bytes;
}

void CheckWholeRecords(const std::filesystem::path& path, std::size_t size, std::size_t record_bytes,
                       std::string_view layout) {
  if (size % record_bytes == 0) return;
  throw InputError(
      fmt::format("{}: {} bytes is not a multiple of the {}-byte record ({}): record {} is truncated",
                  path.string(), size, record_bytes, layout, size / record_bytes));
}

void WriteFileBytes(const std::filesystem::path& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !out.write(data, static_cast<std::streamsize>(size))) {
    throw RuntimeError(fmt::format("{}: cannot write", path.string()));
  }
}

}  // namespace pgff::loaders
