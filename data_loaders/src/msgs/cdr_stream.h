// Primitive CDR reading and writing (XCDR1, OMG DDS-XTypes 1.3 section 7.4.3, as rmw_fastrtps /
// rmw_cyclonedds write ROS 2 messages): a 4-byte encapsulation header (00 00 = CDR big-endian, 00 01 = CDR
// little-endian, then two option bytes), then each primitive aligned to min(its size, 8) counted from the end
// of that header.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "bag/byte_span.h"
#include "pgff/common/time.h"

namespace pgff::loaders::msgs::cdr {

inline constexpr std::size_t kEncapsulationBytes = 4;

class CdrReader {
 public:
  /// Reads the encapsulation header; throws InputError naming `what` for one that is not plain CDR.
  CdrReader(ByteSpan bytes, const std::string& what);

  bool BigEndian() const { return big_endian_; }
  template <typename T>
  T Read(std::string_view field) {
    static_assert(std::is_arithmetic_v<T>);
    Align(sizeof(T), field);
    T value = cursor_.Read<T>(field);
    if (big_endian_ && sizeof(T) > 1) value = Swapped(value);
    return value;
  }
  bool ReadBool(std::string_view field) { return Read<std::uint8_t>(field) != 0; }
  /// uint32 length (including the terminating NUL) + bytes; the NUL is dropped.
  std::string ReadString(std::string_view field);
  /// A sequence length, checked against the bytes left assuming each element takes at least
  /// `min_element_bytes`, so a corrupt count never drives an allocation.
  std::uint32_t ReadSequenceLength(std::string_view field, std::size_t min_element_bytes);
  /// uint8[] (sequence) as bytes.
  ByteSpan ReadByteSequence(std::string_view field);
  ByteSpan ReadBytes(std::size_t n, std::string_view field) { return cursor_.Take(n, field); }
  /// builtin_interfaces/Time: int32 sec + uint32 nanosec, as nanoseconds.
  TimeNs ReadTime(std::string_view field);
  const std::string& What() const { return cursor_.What(); }

 private:
  void Align(std::size_t size, std::string_view field);
  template <typename T>
  static T Swapped(T value) {
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  ByteCursor cursor_;
  bool big_endian_ = false;
};

/// Little-endian CDR writer (encapsulation 00 01 00 00).
class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  void Write(T value) {
    static_assert(std::is_arithmetic_v<T>);
    Align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void WriteBool(bool value) { Write<std::uint8_t>(value ? 1 : 0); }
  void WriteString(std::string_view text);
  void WriteSequenceLength(std::size_t count);
  void WriteByteSequence(const std::vector<std::uint8_t>& bytes);
  void WriteTime(TimeNs stamp_ns);
  std::vector<std::uint8_t> Finish() { return std::move(bytes_); }

 private:
  void Align(std::size_t size);
  std::vector<std::uint8_t> bytes_;
};

}  // namespace pgff::loaders::msgs::cdr
