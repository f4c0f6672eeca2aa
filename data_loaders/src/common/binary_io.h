// Reading fixed-size binary records (KITTI .bin, NCLT velodyne_sync): the whole file at once, because a
// scan is small (< 3 MB) and one read is the fastest way to get it; a size that is not a whole number of
// records is an error naming the file and the truncated record.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

namespace pgff::loaders {

static_assert(std::endian::native == std::endian::little, "the binary formats read here are little-endian");

/// The bytes of `path`; throws InputError naming the file when it cannot be read.
std::vector<char> ReadFileBytes(const std::filesystem::path& path);

/// Throws InputError "<file>: N bytes is not a multiple of the R-byte record (<layout>): record K is
/// truncated" when `size` is not a multiple of `record_bytes`.
void CheckWholeRecords(const std::filesystem::path& path, std::size_t size, std::size_t record_bytes,
                       std::string_view layout);

/// Writes `size` bytes to `path` (replacing it); throws RuntimeError naming the file on failure.
void WriteFileBytes(const std::filesystem::path& path, const char* data, std::size_t size);

/// How a binary scalar is stored (PointCloud2's PointField datatypes, PCD's TYPE): a signed or unsigned
/// integer or an IEEE floating-point number.
enum class ScalarKind { kSigned, kUnsigned, kFloat };

namespace binary_io_internal {
template <typename T>
double As(const char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<double>(value);
}
}  // namespace binary_io_internal

/// The scalar of `size` bytes at `p` as a double (exact but for 64-bit integers beyond 2^53), its bytes
/// swapped when `big_endian`. size is 1, 2, 4 or 8, and 4 or 8 for kFloat: the caller's format check.
/// Inline: the readers call it per value in their decode loops.
inline double LoadScalar(const char* p, ScalarKind kind, std::size_t size, bool big_endian) {
  using binary_io_internal::As;
  char bytes[8] = {};
  std::memcpy(bytes, p, size);
  if (big_endian) std::reverse(bytes, bytes + size);
  if (kind == ScalarKind::kFloat) return size == 4 ? As<float>(bytes) : As<double>(bytes);
  const bool is_signed = kind == ScalarKind::kSigned;
  switch (size) {
    case 1:
      return is_signed ? As<std::int8_t>(bytes) : As<std::uint8_t>(bytes);
    case 2:
      return is_signed ? As<std::int16_t>(bytes) : As<std::uint16_t>(bytes);
    case 4:
      return is_signed ? As<std::int32_t>(bytes) : As<std::uint32_t>(bytes);
    default:
      return is_signed ? As<std::int64_t>(bytes) : As<std::uint64_t>(bytes);
  }
}

/// A little-endian value at `p` (unaligned access is fine with memcpy).
template <typename T>
T LoadLittleEndian(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

}  // namespace pgff::loaders
