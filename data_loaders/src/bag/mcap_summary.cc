#include "bag/mcap_summary.h"

#include <fmt/format.h>

#include <algorithm>

#include "bag/crc32.h"
#include "pgff/common/error.h"

namespace pgff::loaders::mcap {
namespace {

bool IsMagic(ByteSpan bytes) {
  return std::equal(kMagic.begin(), kMagic.end(), bytes.begin(), bytes.end());
}

void AddChannel(FileIndex& index, Channel channel) {
  const bool known = std::any_of(index.channels.begin(), index.channels.end(),
                                 [&](const Channel& c) { return c.id == channel.id; });
  if (!known) index.channels.push_back(std::move(channel));
}

void ParseSummaryRecords(ByteSpan records, const std::string& what, FileIndex& index) {
  ByteCursor cursor(records, what);
  while (!cursor.AtEnd()) {
    const std::size_t offset = cursor.Position();
    const auto opcode = static_cast<Opcode>(cursor.Read<std::uint8_t>("summary record opcode"));
    const auto length = cursor.Read<std::uint64_t>("summary record length");
    ByteCursor content(cursor.Take(length, "summary record content"),
                       fmt::format("{}, record at byte {} of the summary", what, offset));
    if (opcode == Opcode::kSchema) {
      Schema schema = ParseSchema(content);
      index.schemas[schema.id] = std::move(schema);
    } else if (opcode == Opcode::kChannel) {
      AddChannel(index, ParseChannel(content));
    } else if (opcode == Opcode::kStatistics) {
      index.message_counts = ParseStatistics(content).channel_message_counts;
      index.counts_known = true;
    } else if (opcode == Opcode::kChunkIndex) {
      const ChunkIndex chunk = ParseChunkIndex(content);
      if (chunk.message_index_offsets.empty()) continue;  // no message indexes: the chunk is never skipped
      auto& channels = index.chunk_channels[chunk.chunk_start_offset];
      for (const auto& entry : chunk.message_index_offsets) channels.push_back(entry.first);
    }
  }
}

}  // namespace

std::uint64_t ReadStart(McapFile& file, Header& header) {
  std::vector<std::uint8_t> start;
  if (file.Size() < kMagic.size() + kRecordPrefixBytes)
    throw InputError(
        fmt::format("{}: {} bytes is too short for an MCAP file", file.Path().string(), file.Size()));
  file.ReadAt(0, kMagic.size() + kRecordPrefixBytes, start, "magic and header");
  if (!IsMagic(ByteSpan(start).first(kMagic.size())))
    throw InputError(fmt::format(
        "{}: not an MCAP file (expected the magic 89 4D 43 41 50 30 0D 0A at byte 0)", file.Path().string()));
  ByteCursor prefix(ByteSpan(start).subspan(kMagic.size()),
                    file.Path().string() + ": header record at byte 8");
  const auto opcode = prefix.Read<std::uint8_t>("opcode");
  const auto length = prefix.Read<std::uint64_t>("length");
  if (opcode != static_cast<std::uint8_t>(Opcode::kHeader))
    throw InputError(fmt::format("{}: byte 8 holds opcode 0x{:02x}, expected the header record (0x01)",
                                 file.Path().string(), opcode));
  std::vector<std::uint8_t> content;
  file.ReadAt(start.size(), length, content, "header record");
  ByteCursor cursor(content, file.Path().string() + ": header record at byte 8");
  header = ParseHeader(cursor);
  return start.size() + length;
}

std::optional<FileIndex> ReadSummary(McapFile& file, std::uint64_t data_start, std::string& why_not) {
  const std::string name = file.Path().string();
  if (file.Size() < data_start + kFooterRecordBytes + kMagic.size()) {
    why_not = "the file is too short for a footer (truncated?)";
    return std::nullopt;
  }
  const std::uint64_t footer_offset = file.Size() - kMagic.size() - kFooterRecordBytes;
  std::vector<std::uint8_t> tail;
  file.ReadAt(footer_offset, kFooterRecordBytes + kMagic.size(), tail, "footer");
  ByteCursor cursor(tail, fmt::format("{}: footer at byte {}", name, footer_offset));
  const auto opcode = cursor.Read<std::uint8_t>("opcode");
  const auto length = cursor.Read<std::uint64_t>("length");
  const Footer footer = ParseFooter(cursor);
  if (!IsMagic(cursor.Take(kMagic.size(), "magic")) || opcode != static_cast<std::uint8_t>(Opcode::kFooter) ||
      length != kFooterContentBytes) {
    why_not = "it has no footer and trailing magic (truncated?)";
    return std::nullopt;
  }
  if (footer.summary_start == 0) {
    why_not = "its footer says it has no summary section";
    return std::nullopt;
  }
  const std::uint64_t summary_end =
      footer.summary_offset_start != 0 ? footer.summary_offset_start : footer_offset;
  if (footer.summary_start < data_start || summary_end < footer.summary_start || summary_end > footer_offset)
    throw InputError(
        fmt::format("{}: footer at byte {}: summary [{}, {}) lies outside the file's records [{}, {})", name,
                    footer_offset, footer.summary_start, summary_end, data_start, footer_offset));
  // The summary CRC covers the summary up to and including the footer's summary_offset_start field.
  std::vector<std::uint8_t> summary;
  const std::uint64_t crc_end = footer_offset + kRecordPrefixBytes + 16;
  file.ReadAt(footer.summary_start, crc_end - footer.summary_start, summary, "summary section");
  if (footer.summary_crc != 0 && Crc32(summary) != footer.summary_crc)
    throw InputError(
        fmt::format("{}: summary section at byte {}: CRC mismatch (0x{:08x}, footer says 0x{:08x})", name,
                    footer.summary_start, Crc32(summary), footer.summary_crc));
  FileIndex index;
  index.data_end = footer.summary_start;
  ParseSummaryRecords(ByteSpan(summary).first(summary_end - footer.summary_start),
                      fmt::format("{}: summary at byte {}", name, footer.summary_start), index);
  return index;
}

FileIndex ScanIndex(McapFile& file, std::uint64_t data_start, std::uint64_t max_chunk_bytes) {
  FileIndex index;
  index.data_end = file.Size();
  index.counts_known = true;
  DataWalker walker(file, {data_start, file.Size(), max_chunk_bytes, {}});
  RecordView record;
  try {
    while (walker.Next(record)) {
      ByteCursor content(record.content,
                         fmt::format("{}: record in/at byte {}", file.Path().string(), record.file_offset));
      if (record.opcode == Opcode::kSchema) {
        Schema schema = ParseSchema(content);
        index.schemas[schema.id] = std::move(schema);
      } else if (record.opcode == Opcode::kChannel) {
        AddChannel(index, ParseChannel(content));
      } else if (record.opcode == Opcode::kMessage) {
        ++index.message_counts[ParseMessageHeader(content).channel_id];
      }
    }
  } catch (const InputError& error) {
    index.warnings.push_back(fmt::format("the scan stopped early: {}", error.what()));
    index.counts_known = false;  // the counts of the part before the cut only
  }
  return index;
}

}  // namespace pgff::loaders::mcap
