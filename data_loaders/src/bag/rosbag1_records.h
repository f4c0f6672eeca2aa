// The record level of ROS 1 bag v2.0 (http://wiki.ros.org/Bags/Format/2.0), shared by the reader and the
// writer: a record is <uint32 header_len><header><uint32 data_len><data>; a header is a list of fields
// <uint32 field_len><name>=<value>. Times are uint32 sec + uint32 nsec.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bag/byte_span.h"
#include "pgff/common/time.h"

namespace pgff::loaders::rosbag1 {

inline constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
/// rosbag pads the bag header record to this many bytes so it can be rewritten in place on close.
inline constexpr std::size_t kBagHeaderRecordBytes = 4096;

/// The "op" header field (spec, "Records").
enum class Op : std::uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07
};

/// "message data", "chunk", ... ("record" for an unknown op).
std::string_view OpName(std::uint8_t op);

/// A list of header fields (a view: the bytes must outlive it), as in record headers and in the data of
/// connection records. The constructor checks the layout; `what` prefixes every error.
class FieldList {
 public:
  FieldList(ByteSpan bytes, std::string what);

  const std::string& What() const { return what_; }
  std::optional<ByteSpan> Find(std::string_view name) const;
  /// The field's value; throws InputError "<what>: expected header field 'name'" when absent.
  ByteSpan Required(std::string_view name) const;
  std::uint32_t RequiredU32(std::string_view name) const;
  std::uint64_t RequiredU64(std::string_view name) const;
  TimeNs RequiredTime(std::string_view name) const;
  std::string RequiredString(std::string_view name) const;

 protected:
  ByteSpan FixedSize(std::string_view name, std::size_t size) const;

  ByteSpan bytes_;
  std::string what_;
};

/// A record header: a field list with "op". What() is "<file>: <kind> <location>" once the op is known,
/// e.g. "x.bag: chunk at byte 4109".
class RecordHeader : public FieldList {
 public:
  RecordHeader(ByteSpan bytes, std::string_view file, std::string_view location);
  std::uint8_t Op() const { return op_; }

 private:
  std::uint8_t op_ = 0;
};

/// ROS time (uint32 sec, uint32 nsec, little-endian) to nanoseconds.
TimeNs DecodeTime(ByteSpan eight_bytes);
/// Nanoseconds to ROS time; throws InputError naming `what` when the stamp does not fit (negative, or
/// past 2106).
std::uint64_t EncodeTime(TimeNs stamp_ns, std::string_view what);

/// Builds a record header field by field (the writer's side).
class HeaderBuilder {
 public:
  HeaderBuilder& Add(std::string_view name, ByteSpan value);
  HeaderBuilder& AddOp(Op op);
  HeaderBuilder& AddU32(std::string_view name, std::uint32_t value);
  HeaderBuilder& AddU64(std::string_view name, std::uint64_t value);
  HeaderBuilder& AddString(std::string_view name, std::string_view value);
  const std::vector<std::uint8_t>& Bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

void AppendU32(std::vector<std::uint8_t>& out, std::uint32_t value);
void AppendU64(std::vector<std::uint8_t>& out, std::uint64_t value);
/// Appends a whole record: header length, header, data length, data.
void AppendRecord(std::vector<std::uint8_t>& out, const HeaderBuilder& header, ByteSpan data);

}  // namespace pgff::loaders::rosbag1
