#include "bag/mcap_writer.h"

#include <fmt/format.h>

#include <algorithm>

#include "bag/crc32.h"
#include "msgs/cdr.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

std::string CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
    case Compression::kBz2:
      break;
  }
  PGFF_CHECK(false, "MCAP chunks are not compressed with bz2");
  return "";
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)), out_(path, std::ios::binary | std::ios::trunc) {
  CompressionName(options_.compression);
  if (!out_) throw RuntimeError(fmt::format("{}: cannot be opened for writing", path_.string()));
  std::vector<std::uint8_t> start(mcap::kMagic.begin(), mcap::kMagic.end());
  mcap::RecordWriter(start).Header({options_.profile, options_.library});
  Emit(start, true);
}

McapWriter::~McapWriter() {
  if (closed_) return;
  try {
    Close();
  } catch (const std::exception&) {  // a destructor must not throw; Close() reports the error
  }
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  PGFF_CHECK(schemas_.size() < 0xFFFE, "too many MCAP schemas");
  mcap::Schema schema{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding,
                      std::vector<std::uint8_t>(data.begin(), data.end())};  // id 0 means "no schema"
  std::vector<std::uint8_t> record;
  mcap::RecordWriter(record).Schema(schema);
  Emit(record, true);
  schemas_.push_back(std::move(schema));
  return schemas_.back().id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding) {
  PGFF_CHECK(schema_id <= schemas_.size(), "unknown MCAP schema id {}", schema_id);
  PGFF_CHECK(channels_.size() < 0xFFFF, "too many MCAP channels");
  mcap::Channel channel{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, {}};
  std::vector<std::uint8_t> record;
  mcap::RecordWriter(record).Channel(channel);
  Emit(record, true);
  channels_.push_back(std::move(channel));
  return channels_.back().id;
}

std::uint16_t McapWriter::AddRos2Topic(const std::string& topic, const std::string& type) {
  return AddChannel(AddSchema(type, "ros2msg", msgs::cdr::Definition(type)), topic, "cdr");
}

void McapWriter::Write(std::uint16_t channel_id, TimeNs log_time_ns, ByteSpan data) {
  Write(channel_id, log_time_ns, log_time_ns, data);
}

void McapWriter::Write(std::uint16_t channel_id, TimeNs log_time_ns, TimeNs publish_time_ns, ByteSpan data) {
  PGFF_CHECK(channel_id < channels_.size(), "unknown MCAP channel id {}", channel_id);
  PGFF_CHECK(log_time_ns >= 0 && publish_time_ns >= 0, "MCAP times are unsigned");
  const auto log_time = static_cast<std::uint64_t>(log_time_ns);
  const std::uint64_t sequence = statistics_.channel_message_counts[channel_id]++;
  if (chunk_records_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time);
  chunk_message_index_[channel_id].emplace_back(log_time, chunk_records_.size());
  mcap::RecordWriter(chunk_records_)
      .Message({channel_id, static_cast<std::uint32_t>(sequence), log_time,
                static_cast<std::uint64_t>(publish_time_ns)},
               data);
  if (statistics_.message_count == 0)
    statistics_.message_start_time_ns = statistics_.message_end_time_ns = log_time;
  statistics_.message_start_time_ns = std::min(statistics_.message_start_time_ns, log_time);
  statistics_.message_end_time_ns = std::max(statistics_.message_end_time_ns, log_time);
  ++statistics_.message_count;
  if (chunk_records_.size() >= options_.chunk_size_bytes) FlushChunk();
}

void McapWriter::Emit(ByteSpan bytes, bool data_section) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw RuntimeError(fmt::format("{}: write failed at byte {}", path_.string(), position_));
  if (data_section) data_crc_ = Crc32(bytes, data_crc_);
  position_ += bytes.size();
}

void McapWriter::FlushChunk() {
  if (chunk_records_.empty()) return;
  mcap::ChunkHeader header{chunk_start_ns_,
                           chunk_end_ns_,
                           chunk_records_.size(),
                           Crc32(chunk_records_),
                           CompressionName(options_.compression),
                           0};
  const std::vector<std::uint8_t> compressed = Compress(options_.compression, chunk_records_);
  mcap::ChunkIndex index{chunk_start_ns_,   chunk_end_ns_,        position_, 0, {}, 0, header.compression,
                         compressed.size(), chunk_records_.size()};
  std::vector<std::uint8_t> records;
  mcap::RecordWriter writer(records);
  writer.Chunk(header, compressed);
  index.chunk_length = records.size();
  for (const auto& [channel_id, entries] : chunk_message_index_) {
    index.message_index_offsets[channel_id] = position_ + records.size();
    writer.MessageIndex(channel_id, entries);
  }
  index.message_index_length = records.size() - index.chunk_length;
  Emit(records, true);
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
  chunk_records_.clear();
  chunk_message_index_.clear();
}

std::vector<std::uint8_t> McapWriter::SummarySection(std::uint64_t summary_start) {
  std::vector<std::uint8_t> summary;
  mcap::RecordWriter writer(summary);
  // (group opcode, start in `summary`, length) for the Summary Offset records.
  std::vector<std::tuple<mcap::Opcode, std::size_t, std::size_t>> groups;
  auto group = [&](mcap::Opcode opcode, auto write_all) {
    const std::size_t start = summary.size();
    write_all();
    if (summary.size() > start) groups.emplace_back(opcode, start, summary.size() - start);
  };
  group(mcap::Opcode::kSchema, [&] {
    for (const auto& s : schemas_) writer.Schema(s);
  });
  group(mcap::Opcode::kChannel, [&] {
    for (const auto& c : channels_) writer.Channel(c);
  });
  group(mcap::Opcode::kStatistics, [&] { writer.Statistics(statistics_); });
  group(mcap::Opcode::kChunkIndex, [&] {
    for (const auto& i : chunk_indexes_) writer.ChunkIndex(i);
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [opcode, start, length] : groups)
    writer.SummaryOffset(opcode, summary_start + start, length);
  writer.Footer({summary_start, summary_offset_start, 0});
  // The summary CRC covers the summary up to and including the footer's summary_offset_start field.
  const std::size_t crc_end = summary.size() - 4;
  const std::uint32_t crc = Crc32(ByteSpan(summary.data(), crc_end));
  std::memcpy(summary.data() + crc_end, &crc, sizeof crc);
  return summary;
}

void McapWriter::Close() {
  if (closed_) return;
  closed_ = true;
  FlushChunk();
  statistics_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  std::vector<std::uint8_t> end;
  mcap::RecordWriter(end).DataEnd(data_crc_);
  Emit(end, false);
  std::vector<std::uint8_t> tail;
  if (options_.write_summary) {
    tail = SummarySection(position_);
  } else {
    mcap::RecordWriter(tail).Footer({0, 0, 0});
  }
  tail.insert(tail.end(), mcap::kMagic.begin(), mcap::kMagic.end());
  Emit(tail, false);
  out_.close();
  if (!out_) throw RuntimeError(fmt::format("{}: closing failed", path_.string()));
}

}  // namespace pgff::loaders
