#include "bag/mcap_records.h"

#include <fmt/format.h>

namespace pgff::loaders::mcap {
namespace {

// A Map or Array: uint32 byte length, then entries until those bytes are used up.
ByteCursor TakeSized(ByteCursor& content, std::string_view field) {
  const auto size = content.Read<std::uint32_t>(field);
  const std::size_t start = content.Position();
  return ByteCursor(content.Take(size, field),
                    fmt::format("{} ({} at byte {})", content.What(), field, start));
}

std::map<std::uint16_t, std::uint64_t> ReadIdCountMap(ByteCursor& content, std::string_view field) {
  ByteCursor entries = TakeSized(content, field);
  std::map<std::uint16_t, std::uint64_t> out;
  while (!entries.AtEnd()) {
    const auto key = entries.Read<std::uint16_t>("key");
    out[key] = entries.Read<std::uint64_t>("value");
  }
  return out;
}

}  // namespace

std::string ReadString(ByteCursor& content, std::string_view field) {
  const auto length = content.Read<std::uint32_t>(field);
  const ByteSpan bytes = content.Take(length, field);
  return std::string(bytes.begin(), bytes.end());
}

Header ParseHeader(ByteCursor& content) {
  Header header;
  header.profile = ReadString(content, "header.profile");
  header.library = ReadString(content, "header.library");
  return header;
}

Footer ParseFooter(ByteCursor& content) {
  Footer footer;
  footer.summary_start = content.Read<std::uint64_t>("footer.summary_start");
  footer.summary_offset_start = content.Read<std::uint64_t>("footer.summary_offset_start");
  footer.summary_crc = content.Read<std::uint32_t>("footer.summary_crc");
  return footer;
}

Schema ParseSchema(ByteCursor& content) {
  Schema schema;
  schema.id = content.Read<std::uint16_t>("schema.id");
  schema.name = ReadString(content, "schema.name");
  schema.encoding = ReadString(content, "schema.encoding");
  const auto size = content.Read<std::uint32_t>("schema.data");
  const ByteSpan data = content.Take(size, "schema.data");
  schema.data.assign(data.begin(), data.end());
  return schema;
}

Channel ParseChannel(ByteCursor& content) {
  Channel channel;
  channel.id = content.Read<std::uint16_t>("channel.id");
  channel.schema_id = content.Read<std::uint16_t>("channel.schema_id");
  channel.topic = ReadString(content, "channel.topic");
  channel.message_encoding = ReadString(content, "channel.message_encoding");
  ByteCursor entries = TakeSized(content, "channel.metadata");
  while (!entries.AtEnd()) {
    std::string key = ReadString(entries, "key");
    channel.metadata[key] = ReadString(entries, "value");
  }
  return channel;
}

MessageHeader ParseMessageHeader(ByteCursor& content) {
  MessageHeader header;
  header.channel_id = content.Read<std::uint16_t>("message.channel_id");
  header.sequence = content.Read<std::uint32_t>("message.sequence");
  header.log_time_ns = content.Read<std::uint64_t>("message.log_time");
  header.publish_time_ns = content.Read<std::uint64_t>("message.publish_time");
  return header;
}

ChunkHeader ParseChunkHeader(ByteCursor& content) {
  ChunkHeader header;
  header.message_start_time_ns = content.Read<std::uint64_t>("chunk.message_start_time");
  header.message_end_time_ns = content.Read<std::uint64_t>("chunk.message_end_time");
  header.uncompressed_size = content.Read<std::uint64_t>("chunk.uncompressed_size");
  header.uncompressed_crc = content.Read<std::uint32_t>("chunk.uncompressed_crc");
  header.compression = ReadString(content, "chunk.compression");
  header.records_size = content.Read<std::uint64_t>("chunk.records");
  return header;
}

ChunkIndex ParseChunkIndex(ByteCursor& content) {
  ChunkIndex index;
  index.message_start_time_ns = content.Read<std::uint64_t>("chunk_index.message_start_time");
  index.message_end_time_ns = content.Read<std::uint64_t>("chunk_index.message_end_time");
  index.chunk_start_offset = content.Read<std::uint64_t>("chunk_index.chunk_start_offset");
  index.chunk_length = content.Read<std::uint64_t>("chunk_index.chunk_length");
  index.message_index_offsets = ReadIdCountMap(content, "chunk_index.message_index_offsets");
  index.message_index_length = content.Read<std::uint64_t>("chunk_index.message_index_length");
  index.compression = ReadString(content, "chunk_index.compression");
  index.compressed_size = content.Read<std::uint64_t>("chunk_index.compressed_size");
  index.uncompressed_size = content.Read<std::uint64_t>("chunk_index.uncompressed_size");
  return index;
}

Statistics ParseStatistics(ByteCursor& content) {
  Statistics s;
  s.message_count = content.Read<std::uint64_t>("statistics.message_count");
  s.schema_count = content.Read<std::uint16_t>("statistics.schema_count");
  s.channel_count = content.Read<std::uint32_t>("statistics.channel_count");
  s.attachment_count = content.Read<std::uint32_t>("statistics.attachment_count");
  s.metadata_count = content.Read<std::uint32_t>("statistics.metadata_count");
  s.chunk_count = content.Read<std::uint32_t>("statistics.chunk_count");
  s.message_start_time_ns = content.Read<std::uint64_t>("statistics.message_start_time");
  s.message_end_time_ns = content.Read<std::uint64_t>("statistics.message_end_time");
  s.channel_message_counts = ReadIdCountMap(content, "statistics.channel_message_counts");
  return s;
}

// --- writing ---

void RecordWriter::Begin(Opcode opcode) {
  record_start_ = out_.size();
  out_.push_back(static_cast<std::uint8_t>(opcode));
  Put<std::uint64_t>(0);
}

void RecordWriter::End() {
  const std::uint64_t length = out_.size() - record_start_ - kRecordPrefixBytes;
  std::memcpy(out_.data() + record_start_ + 1, &length, sizeof length);
}

template <typename T>
void RecordWriter::Put(T value) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
  out_.insert(out_.end(), bytes, bytes + sizeof(T));
}

void RecordWriter::PutString(std::string_view text) {
  Put(static_cast<std::uint32_t>(text.size()));
  out_.insert(out_.end(), text.begin(), text.end());
}

void RecordWriter::PutBytes(ByteSpan bytes) {
  out_.insert(out_.end(), bytes.begin(), bytes.end());
}

void RecordWriter::Header(const mcap::Header& header) {
  Begin(Opcode::kHeader);
  PutString(header.profile);
  PutString(header.library);
  End();
}

void RecordWriter::Footer(const mcap::Footer& footer) {
  Begin(Opcode::kFooter);
  Put(footer.summary_start);
  Put(footer.summary_offset_start);
  Put(footer.summary_crc);
  End();
}

void RecordWriter::Schema(const mcap::Schema& schema) {
  Begin(Opcode::kSchema);
  Put(schema.id);
  PutString(schema.name);
  PutString(schema.encoding);
  Put(static_cast<std::uint32_t>(schema.data.size()));
  PutBytes(schema.data);
  End();
}

void RecordWriter::Channel(const mcap::Channel& channel) {
  Begin(Opcode::kChannel);
  Put(channel.id);
  Put(channel.schema_id);
  PutString(channel.topic);
  PutString(channel.message_encoding);
  std::uint32_t map_bytes = 0;
  for (const auto& [key, value] : channel.metadata) map_bytes += 8 + key.size() + value.size();
  Put(map_bytes);
  for (const auto& [key, value] : channel.metadata) {
    PutString(key);
    PutString(value);
  }
  End();
}

void RecordWriter::Message(const MessageHeader& header, ByteSpan data) {
  Begin(Opcode::kMessage);
  Put(header.channel_id);
  Put(header.sequence);
  Put(header.log_time_ns);
  Put(header.publish_time_ns);
  PutBytes(data);
  End();
}

void RecordWriter::Chunk(const ChunkHeader& header, ByteSpan compressed_records) {
  Begin(Opcode::kChunk);
  Put(header.message_start_time_ns);
  Put(header.message_end_time_ns);
  Put(header.uncompressed_size);
  Put(header.uncompressed_crc);
  PutString(header.compression);
  Put(static_cast<std::uint64_t>(compressed_records.size()));
  PutBytes(compressed_records);
  End();
}

void RecordWriter::MessageIndex(std::uint16_t channel_id,
                                const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  Begin(Opcode::kMessageIndex);
  Put(channel_id);
  Put(static_cast<std::uint32_t>(entries.size() * 16));
  for (const auto& [log_time_ns, offset] : entries) {
    Put(log_time_ns);
    Put(offset);
  }
  End();
}

void RecordWriter::ChunkIndex(const mcap::ChunkIndex& index) {
  Begin(Opcode::kChunkIndex);
  Put(index.message_start_time_ns);
  Put(index.message_end_time_ns);
  Put(index.chunk_start_offset);
  Put(index.chunk_length);
  Put(static_cast<std::uint32_t>(index.message_index_offsets.size() * 10));
  for (const auto& [channel_id, offset] : index.message_index_offsets) {
    Put(channel_id);
    Put(offset);
  }
  Put(index.message_index_length);
  PutString(index.compression);
  Put(index.compressed_size);
  Put(index.uncompressed_size);
  End();
}

void RecordWriter::Statistics(const mcap::Statistics& s) {
  Begin(Opcode::kStatistics);
  Put(s.message_count);
  Put(s.schema_count);
  Put(s.channel_count);
  Put(s.attachment_count);
  Put(s.metadata_count);
  Put(s.chunk_count);
  Put(s.message_start_time_ns);
  Put(s.message_end_time_ns);
  Put(static_cast<std::uint32_t>(s.channel_message_counts.size() * 10));
  for (const auto& [channel_id, count] : s.channel_message_counts) {
    Put(channel_id);
    Put(count);
  }
  End();
}

void RecordWriter::SummaryOffset(Opcode group, std::uint64_t group_start, std::uint64_t group_length) {
  Begin(Opcode::kSummaryOffset);
  Put(static_cast<std::uint8_t>(group));
  Put(group_start);
  Put(group_length);
  End();
}

void RecordWriter::DataEnd(std::uint32_t data_section_crc) {
  Begin(Opcode::kDataEnd);
  Put(data_section_crc);
  End();
}

}  // namespace pgff::loaders::mcap
