#include "msgs/cdr_stream.h"

#include <fmt/format.h>

#include <limits>

#include "pgff/common/error.h"

namespace pgff::loaders::msgs::cdr {

CdrReader::CdrReader(ByteSpan bytes, const std::string& what) : cursor_(bytes, what) {
  const ByteSpan header = cursor_.Take(kEncapsulationBytes, "CDR encapsulation header");
  // Representation identifiers (DDS-XTypes 7.6.3.1.2): 0x0000 CDR_BE, 0x0001 CDR_LE; PL_CDR and XCDR2 are
  // not what ROS 2 messages are written in.
  if (header[0] != 0x00 || header[1] > 0x01)
    throw InputError(
        fmt::format("{}: CDR encapsulation {:02x} {:02x} is not plain CDR (expected 00 00 or 00 01)", what,
                    header[0], header[1]));
  big_endian_ = header[1] == 0x00;
}

void CdrReader::Align(std::size_t size, std::string_view field) {
  const std::size_t alignment = size < 8 ? size : 8;
  const std::size_t body = cursor_.Position() - kEncapsulationBytes;
  const std::size_t padding = (alignment - body % alignment) % alignment;
  if (padding != 0) cursor_.Skip(padding, field);
}

std::string CdrReader::ReadString(std::string_view field) {
  const auto length = Read<std::uint32_t>(field);
  const ByteSpan bytes = cursor_.Take(length, field);
  std::size_t size = bytes.size();
  if (size > 0 && bytes[size - 1] == 0) --size;  // the NUL terminator (some writers omit it for "")
  return std::string(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size));
}

std::uint32_t CdrReader::ReadSequenceLength(std::string_view field, std::size_t min_element_bytes) {
  const auto count = Read<std::uint32_t>(field);
  if (min_element_bytes > 0 && count > cursor_.Remaining() / min_element_bytes)
    throw InputError(fmt::format(
        "{}: {} holds {} elements of at least {} bytes but only {} bytes remain at byte {}", cursor_.What(),
        field, count, min_element_bytes, cursor_.Remaining(), cursor_.Position()));
  return count;
}

ByteSpan CdrReader::ReadByteSequence(std::string_view field) {
  const std::uint32_t count = ReadSequenceLength(field, 1);
  return cursor_.Take(count, field);
}

TimeNs CdrReader::ReadTime(std::string_view field) {
  const auto sec = Read<std::int32_t>(field);
  const auto nanosec = Read<std::uint32_t>(field);
  if (nanosec >= kNsPerSecond)
    throw InputError(fmt::format("{}: {} has nanosec {} (expected < 1e9) at byte {}", cursor_.What(), field,
                                 nanosec, cursor_.Position() - 4));
  return static_cast<TimeNs>(sec) * kNsPerSecond + nanosec;
}

void CdrWriter::Align(std::size_t size) {
  const std::size_t alignment = size < 8 ? size : 8;
  const std::size_t body = bytes_.size() - kEncapsulationBytes;
  bytes_.resize(bytes_.size() + (alignment - body % alignment) % alignment, 0);
}

void CdrWriter::WriteString(std::string_view text) {
  Write(static_cast<std::uint32_t>(text.size() + 1));
  bytes_.insert(bytes_.end(), text.begin(), text.end());
  bytes_.push_back(0);
}

void CdrWriter::WriteSequenceLength(std::size_t count) {
  PGFF_CHECK(count <= std::numeric_limits<std::uint32_t>::max(), "CDR sequence of {} elements", count);
  Write(static_cast<std::uint32_t>(count));
}

void CdrWriter::WriteByteSequence(const std::vector<std::uint8_t>& bytes) {
  WriteSequenceLength(bytes.size());
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
}

void CdrWriter::WriteTime(TimeNs stamp_ns) {
  // Floor division so that negative stamps keep 0 <= nanosec < 1e9.
  TimeNs sec = stamp_ns / kNsPerSecond, nanosec = stamp_ns % kNsPerSecond;
  if (nanosec < 0) {
    sec -= 1;
    nanosec += kNsPerSecond;
  }
  Write(static_cast<std::int32_t>(sec));
  Write(static_cast<std::uint32_t>(nanosec));
}

}  // namespace pgff::loaders::msgs::cdr
