// MCAP records (mcap.dev/spec, major version 0): the opcodes, the records the reader and writer use, and
// their (de)serialization. All integers little-endian; String = uint32 length + bytes; Bytes in Schema =
// uint32 length + bytes; Map and Array = uint32 byte length + entries. A record = opcode (uint8) + content
// length (uint64) + content.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bag/byte_span.h"

namespace pgff::loaders::mcap {

inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr std::size_t kRecordPrefixBytes = 1 + 8;  // opcode + content length
inline constexpr std::size_t kFooterContentBytes = 8 + 8 + 4;
inline constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + kFooterContentBytes;

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F
};

struct Header {
  std::string profile, library;
};
struct Footer {
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding;
  std::vector<std::uint8_t> data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
/// The fixed part of a Message record; the data is the rest of the content.
struct MessageHeader {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
};
inline constexpr std::size_t kMessageHeaderBytes = 2 + 4 + 8 + 8;
/// A Chunk record without its records bytes (which follow, uint64 length-prefixed).
struct ChunkHeader {
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0, uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;  ///< 0 = not computed
  std::string compression;             ///< "", "lz4", "zstd"
  std::uint64_t records_size = 0;      ///< compressed size
};
struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0, chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// Parsers read one record's content; errors name the cursor's context and the field.
Header ParseHeader(ByteCursor& content);
Footer ParseFooter(ByteCursor& content);
Schema ParseSchema(ByteCursor& content);
Channel ParseChannel(ByteCursor& content);
MessageHeader ParseMessageHeader(ByteCursor& content);
ChunkHeader ParseChunkHeader(ByteCursor& content);
ChunkIndex ParseChunkIndex(ByteCursor& content);
Statistics ParseStatistics(ByteCursor& content);
std::string ReadString(ByteCursor& content, std::string_view field);

/// Appends whole records (opcode + length + content) to `out`.
class RecordWriter {
 public:
  explicit RecordWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void Header(const mcap::Header& header);
  void Footer(const mcap::Footer& footer);
  void Schema(const mcap::Schema& schema);
  void Channel(const mcap::Channel& channel);
  void Message(const MessageHeader& header, ByteSpan data);
  void Chunk(const ChunkHeader& header, ByteSpan compressed_records);
  void MessageIndex(std::uint16_t channel_id,
                    const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
  void ChunkIndex(const mcap::ChunkIndex& index);
  void Statistics(const mcap::Statistics& statistics);
  void SummaryOffset(Opcode group, std::uint64_t group_start, std::uint64_t group_length);
  void DataEnd(std::uint32_t data_section_crc);

 private:
  void Begin(Opcode opcode);
  void End();  // patches the content length of the record Begin started
  template <typename T>
  void Put(T value);
  void PutString(std::string_view text);
  void PutBytes(ByteSpan bytes);

  std::vector<std::uint8_t>& out_;
  std::size_t record_start_ = 0;
};

}  // namespace pgff::loaders::mcap
