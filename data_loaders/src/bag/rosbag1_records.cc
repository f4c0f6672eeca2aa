#include "bag/rosbag1_records.h"

#include <fmt/format.h>

#include <cstring>
#include <limits>

#include "pgff/common/error.h"

namespace pgff::loaders::rosbag1 {
namespace {

ByteSpan AsBytes(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

std::string_view AsText(ByteSpan bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// Calls `visit(name, value)` for each field; throws naming `what` when a field runs past the header or
// has no '='.
template <typename Visit>
void ForEachField(ByteSpan header, const std::string& what, Visit&& visit) {
  ByteCursor cursor(header, what + " header");
  while (!cursor.AtEnd()) {
    const auto field_len = cursor.Read<std::uint32_t>("field length");
    const std::string_view field = AsText(cursor.Take(field_len, "header field"));
    const std::size_t equals = field.find('=');
    if (equals == std::string_view::npos)
      throw InputError(fmt::format("{}: header field at byte {} has no '=' (expected name=value)", what,
                                   cursor.Position() - field_len));
    if (visit(field.substr(0, equals),
              header.subspan(cursor.Position() - field_len + equals + 1, field_len - equals - 1)))
      return;
  }
}

}  // namespace

std::string_view OpName(std::uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::kMessageData:
      return "message data";
    case Op::kBagHeader:
      return "bag header";
    case Op::kIndexData:
      return "index data";
    case Op::kChunk:
      return "chunk";
    case Op::kChunkInfo:
      return "chunk info";
    case Op::kConnection:
      return "connection";
  }
  return "record";
}

FieldList::FieldList(ByteSpan bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {
  ForEachField(bytes_, what_, [](std::string_view, ByteSpan) { return false; });
}

RecordHeader::RecordHeader(ByteSpan bytes, std::string_view file, std::string_view location)
    : FieldList(bytes, fmt::format("{}: record {}", file, location)) {
  const auto op = Find("op");
  if (!op || op->size() != 1)
    throw InputError(fmt::format("{}: expected header field 'op' of 1 byte", what_));
  op_ = (*op)[0];
  what_ = fmt::format("{}: {} {}", file, OpName(op_), location);
}

std::optional<ByteSpan> FieldList::Find(std::string_view name) const {
  std::optional<ByteSpan> found;
  ForEachField(bytes_, what_, [&](std::string_view field, ByteSpan value) {
    if (field != name) return false;
    found = value;
    return true;
  });
  return found;
}

ByteSpan FieldList::Required(std::string_view name) const {
  const auto value = Find(name);
  if (!value) throw InputError(fmt::format("{}: expected header field '{}'", what_, name));
  return *value;
}

ByteSpan FieldList::FixedSize(std::string_view name, std::size_t size) const {
  const ByteSpan value = Required(name);
  if (value.size() != size)
    throw InputError(
        fmt::format("{}: header field '{}' has {} bytes, expected {}", what_, name, value.size(), size));
  return value;
}

std::uint32_t FieldList::RequiredU32(std::string_view name) const {
  std::uint32_t value;
  std::memcpy(&value, FixedSize(name, 4).data(), 4);
  return value;
}

std::uint64_t FieldList::RequiredU64(std::string_view name) const {
  std::uint64_t value;
  std::memcpy(&value, FixedSize(name, 8).data(), 8);
  return value;
}

TimeNs FieldList::RequiredTime(std::string_view name) const {
  return DecodeTime(FixedSize(name, 8));
}

std::string FieldList::RequiredString(std::string_view name) const {
  return std::string(AsText(Required(name)));
}

TimeNs DecodeTime(ByteSpan eight_bytes) {
  std::uint32_t sec, nsec;
  std::memcpy(&sec, eight_bytes.data(), 4);
  std::memcpy(&nsec, eight_bytes.data() + 4, 4);
  return static_cast<TimeNs>(sec) * kNsPerSecond + static_cast<TimeNs>(nsec);
}

std::uint64_t EncodeTime(TimeNs stamp_ns, std::string_view what) {
  const TimeNs sec = stamp_ns / kNsPerSecond;
  if (stamp_ns < 0 || sec > std::numeric_limits<std::uint32_t>::max())
    throw InputError(
        fmt::format("{}: stamp {} ns does not fit a ROS 1 time (uint32 seconds)", what, stamp_ns));
  const auto nsec = static_cast<std::uint64_t>(stamp_ns % kNsPerSecond);
  return static_cast<std::uint64_t>(sec) | (nsec << 32);
}

HeaderBuilder& HeaderBuilder::Add(std::string_view name, ByteSpan value) {
  AppendU32(bytes_, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
  bytes_.insert(bytes_.end(), name.begin(), name.end());
  bytes_.push_back('=');
  bytes_.insert(bytes_.end(), value.begin(), value.end());
  return *this;
}

HeaderBuilder& HeaderBuilder::AddOp(Op op) {
  const auto value = static_cast<std::uint8_t>(op);
  return Add("op", ByteSpan(&value, 1));
}

HeaderBuilder& HeaderBuilder::AddU32(std::string_view name, std::uint32_t value) {
  std::uint8_t bytes[4];
  std::memcpy(bytes, &value, 4);
  return Add(name, bytes);
}

HeaderBuilder& HeaderBuilder::AddU64(std::string_view name, std::uint64_t value) {
  std::uint8_t bytes[8];
  std::memcpy(bytes, &value, 8);
  return Add(name, bytes);
}

HeaderBuilder& HeaderBuilder::AddString(std::string_view name, std::string_view value) {
  return Add(name, AsBytes(value));
}

void AppendU32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), bytes, bytes + 4);
}

void AppendU64(std::vector<std::uint8_t>& out, std::uint64_t value) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), bytes, bytes + 8);
}

void AppendRecord(std::vector<std::uint8_t>& out, const HeaderBuilder& header, ByteSpan data) {
  AppendU32(out, static_cast<std::uint32_t>(header.Bytes().size()));
  out.insert(out.end(), header.Bytes().begin(), header.Bytes().end());
  AppendU32(out, static_cast<std::uint32_t>(data.size()));
  out.insert(out.end(), data.begin(), data.end());
}

}  // namespace pgff::loaders::rosbag1
