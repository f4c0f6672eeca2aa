#include "bag/rosbag1_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "bag/rosbag1_records.h"
#include "pgff/common/error.h"

namespace pgff::loaders {
namespace {

using rosbag1::HeaderBuilder;
using rosbag1::Op;

const char* CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "none";
    case Compression::kBz2:
      return "bz2";
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      break;
  }
  return nullptr;
}

std::uint32_t CheckedU32(std::size_t size, std::string_view what) {
  if (size > std::numeric_limits<std::uint32_t>::max())
    throw InputError(
        fmt::format("{} of {} bytes does not fit a ROS 1 bag record (uint32 length)", what, size));
  return static_cast<std::uint32_t>(size);
}

// ROS times (sec | nsec << 32) compare as times only by their parts.
bool EarlierTime(std::uint64_t a, std::uint64_t b) {
  const auto sec_a = static_cast<std::uint32_t>(a), sec_b = static_cast<std::uint32_t>(b);
  return sec_a != sec_b ? sec_a < sec_b : (a >> 32) < (b >> 32);
}

}  // namespace

Rosbag1Writer::Rosbag1Writer(std::filesystem::path path, Compression compression, std::size_t chunk_bytes)
    : path_(std::move(path)), compression_(compression), chunk_bytes_(std::max<std::size_t>(chunk_bytes, 1)) {
  if (!CompressionName(compression_))
    throw InputError(fmt::format("{}: ROS 1 bags compress chunks with none, bz2 or lz4", path_.string()));
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw RuntimeError(fmt::format("{}: cannot open for writing", path_.string()));
  out_.write(rosbag1::kMagic.data(), static_cast<std::streamsize>(rosbag1::kMagic.size()));
  position_ = rosbag1::kMagic.size();
  WriteBagHeader(0);  // rewritten by Close(); 0 marks a bag that was not closed
}

Rosbag1Writer::~Rosbag1Writer() {
  if (closed_) return;
  try {
    Close();
  } catch (const std::exception&) {  // a destructor must not throw; Close() reports errors to callers
  }
}

std::uint32_t Rosbag1Writer::AddTopic(const std::string& name, const std::string& type,
                                      const std::string& md5sum, const std::string& definition) {
  PGFF_CHECK(!closed_, "AddTopic after Close of {}", path_.string());
  topics_.push_back(Topic{name, type, md5sum, definition});
  return static_cast<std::uint32_t>(topics_.size() - 1);
}

void Rosbag1Writer::WriteRecord(const std::vector<std::uint8_t>& header, ByteSpan data) {
  std::vector<std::uint8_t> lengths;
  rosbag1::AppendU32(lengths, CheckedU32(header.size(), "a record header"));
  out_.write(reinterpret_cast<const char*>(lengths.data()), 4);
  out_.write(reinterpret_cast<const char*>(header.data()), static_cast<std::streamsize>(header.size()));
  rosbag1::AppendU32(lengths, CheckedU32(data.size(), "record data"));
  out_.write(reinterpret_cast<const char*>(lengths.data() + 4), 4);
  out_.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  position_ += 8 + header.size() + data.size();
}

void Rosbag1Writer::WriteBagHeader(std::uint64_t index_pos) {
  HeaderBuilder header;
  header.AddOp(Op::kBagHeader)
      .AddU64("index_pos", index_pos)
      .AddU32("conn_count", static_cast<std::uint32_t>(topics_.size()))
      .AddU32("chunk_count", static_cast<std::uint32_t>(chunk_infos_.size()));
  const std::vector<std::uint8_t> padding(rosbag1::kBagHeaderRecordBytes - 8 - header.Bytes().size(), ' ');
  WriteRecord(header.Bytes(), padding);
}

void Rosbag1Writer::AppendConnection(std::vector<std::uint8_t>& out, std::uint32_t id) const {
  const Topic& topic = topics_[id];
  HeaderBuilder header;
  header.AddOp(Op::kConnection).AddU32("conn", id).AddString("topic", topic.name);
  HeaderBuilder data;
  data.AddString("topic", topic.name)
      .AddString("type", topic.type)
      .AddString("md5sum", topic.md5sum)
      .AddString("message_definition", topic.definition);
  rosbag1::AppendRecord(out, header, data.Bytes());
}

void Rosbag1Writer::Write(std::uint32_t topic, TimeNs log_stamp_ns, ByteSpan data) {
  PGFF_CHECK(!closed_, "Write after Close of {}", path_.string());
  PGFF_CHECK(topic < topics_.size(), "topic id {} of {} topics", topic, topics_.size());
  const std::uint64_t time = rosbag1::EncodeTime(log_stamp_ns, path_.string());
  CheckedU32(data.size(), "a message");
  if (!topics_[topic].in_a_chunk) {
    AppendConnection(chunk_, topic);
    topics_[topic].in_a_chunk = true;
  }
  const bool first_in_chunk = chunk_info_.message_counts.empty();
  if (first_in_chunk || EarlierTime(time, chunk_info_.start_time)) chunk_info_.start_time = time;
  if (first_in_chunk || EarlierTime(chunk_info_.end_time, time)) chunk_info_.end_time = time;
  ++chunk_info_.message_counts[topic];
  chunk_index_[topic].push_back(IndexEntry{time, CheckedU32(chunk_.size(), "a chunk")});

  HeaderBuilder header;
  header.AddOp(Op::kMessageData).AddU32("conn", topic).AddU64("time", time);
  rosbag1::AppendRecord(chunk_, header, data);
  if (chunk_.size() >= chunk_bytes_) FlushChunk();
}

void Rosbag1Writer::FlushChunk() {
  if (chunk_.empty()) return;
  chunk_info_.chunk_pos = position_;
  HeaderBuilder header;
  header.AddOp(Op::kChunk)
      .AddString("compression", CompressionName(compression_))
      .AddU32("size", CheckedU32(chunk_.size(), "a chunk"));
  if (compression_ == Compression::kNone) {
    WriteRecord(header.Bytes(), chunk_);
  } else {
    WriteRecord(header.Bytes(), Compress(compression_, chunk_));
  }
  // Index data version 1 (spec, "Index data"): per connection, (time, offset in the chunk) of each message.
  for (const auto& [connection, entries] : chunk_index_) {
    HeaderBuilder index_header;
    index_header.AddOp(Op::kIndexData)
        .AddU32("ver", 1)
        .AddU32("conn", connection)
        .AddU32("count", static_cast<std::uint32_t>(entries.size()));
    std::vector<std::uint8_t> data;
    data.reserve(entries.size() * 12);
    for (const IndexEntry& entry : entries) {
      rosbag1::AppendU64(data, entry.time);
      rosbag1::AppendU32(data, entry.offset);
    }
    WriteRecord(index_header.Bytes(), data);
  }
  chunk_infos_.push_back(std::move(chunk_info_));
  chunk_info_ = ChunkInfo{};
  chunk_.clear();
  chunk_index_.clear();
}

void Rosbag1Writer::WriteChunkInfo(const ChunkInfo& info) {
  HeaderBuilder header;
  header.AddOp(Op::kChunkInfo)
      .AddU32("ver", 1)
      .AddU64("chunk_pos", info.chunk_pos)
      .AddU64("start_time", info.start_time)
      .AddU64("end_time", info.end_time)
      .AddU32("count", static_cast<std::uint32_t>(info.message_counts.size()));
  std::vector<std::uint8_t> data;
  for (const auto& [connection, count] : info.message_counts) {
    rosbag1::AppendU32(data, connection);
    rosbag1::AppendU32(data, count);
  }
  WriteRecord(header.Bytes(), data);
}

void Rosbag1Writer::Close() {
  if (closed_) return;
  closed_ = true;
  FlushChunk();
  const std::uint64_t index_pos = position_;
  std::vector<std::uint8_t> connections;
  for (std::uint32_t id = 0; id < topics_.size(); ++id) AppendConnection(connections, id);
  out_.write(reinterpret_cast<const char*>(connections.data()),
             static_cast<std::streamsize>(connections.size()));
  position_ += connections.size();
  for (const ChunkInfo& info : chunk_infos_) WriteChunkInfo(info);
  out_.seekp(static_cast<std::streamoff>(rosbag1::kMagic.size()));
  WriteBagHeader(index_pos);
  out_.close();
  if (!out_) throw RuntimeError(fmt::format("{}: writing the bag failed", path_.string()));
}

}  // namespace pgff::loaders
