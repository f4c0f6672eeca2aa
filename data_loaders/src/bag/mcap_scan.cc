#include "bag/mcap_scan.h"

#include <fmt/format.h>

#include "bag/crc32.h"
#include "pgff/common/error.h"

namespace pgff::loaders::mcap {

McapFile::McapFile(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
  std::error_code error;
  size_ = std::filesystem::file_size(path, error);
  if (!in_ || error) throw InputError(fmt::format("{}: cannot be opened", path.string()));
}

void McapFile::ReadAt(std::uint64_t offset, std::uint64_t n, std::vector<std::uint8_t>& out,
                      std::string_view what) {
  if (offset > size_ || n > size_ - offset)
    throw InputError(fmt::format("{}: {} at byte {} needs {} bytes but the file ends at byte {} (truncated?)",
                                 path_.string(), what, offset, n, size_));
  out.resize(n);
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
  if (!in_) throw InputError(fmt::format("{}: read error at byte {}", path_.string(), offset));
}

std::string DataWalker::Where(std::uint64_t offset) const {
  return fmt::format("{}: record at byte {}", file_.Path().string(), offset);
}

bool DataWalker::Next(RecordView& out) {
  while (true) {
    if (chunk_pos_ < chunk_records_.size()) {
      if (NextInChunk(out)) return true;
      continue;
    }
    if (pos_ >= options_.end || pos_ == file_.Size()) {
      ended_at_eof_ = pos_ == file_.Size();
      return false;
    }
    const std::uint64_t offset = pos_;
    std::vector<std::uint8_t> prefix;
    file_.ReadAt(offset, kRecordPrefixBytes, prefix, "record opcode and length");
    ByteCursor cursor(prefix, Where(offset));
    const auto opcode = static_cast<Opcode>(cursor.Read<std::uint8_t>("opcode"));
    const auto length = cursor.Read<std::uint64_t>("length");
    if (length > file_.Size() - offset - kRecordPrefixBytes)
      throw InputError(
          fmt::format("{} (opcode 0x{:02x}) declares {} content bytes but the file ends at byte {} "
                      "(truncated?)",
                      Where(offset), static_cast<int>(opcode), length, file_.Size()));
    pos_ = offset + kRecordPrefixBytes + length;
    if (opcode == Opcode::kDataEnd || opcode == Opcode::kFooter) {
      pos_ = options_.end;
      return false;
    }
    if (opcode == Opcode::kChunk) {
      if (options_.skip_chunk && options_.skip_chunk(offset)) continue;
      // lz4 and zstd expand incompressible data by well under 1/16, so a larger record cannot hold a chunk
      // within the ceiling: rejected before its bytes are allocated.
      if (length > options_.max_chunk_bytes + options_.max_chunk_bytes / 16 + 65536)
        throw InputError(fmt::format("{}: chunk of {} bytes exceeds the limit of {} bytes", Where(offset),
                                     length, options_.max_chunk_bytes));
      file_.ReadAt(offset + kRecordPrefixBytes, length, record_, "chunk");
      OpenChunk(offset);
      continue;
    }
    if (opcode != Opcode::kSchema && opcode != Opcode::kChannel && opcode != Opcode::kMessage) continue;
    file_.ReadAt(offset + kRecordPrefixBytes, length, record_, "record");
    out = RecordView{opcode, record_, offset, false, 0};
    return true;
  }
}

void DataWalker::OpenChunk(std::uint64_t chunk_offset) {
  const std::string what = fmt::format("{}: chunk at byte {}", file_.Path().string(), chunk_offset);
  ByteCursor cursor(record_, what);
  const ChunkHeader header = ParseChunkHeader(cursor);
  const ByteSpan compressed = cursor.Take(header.records_size, "chunk.records");
  const Compression compression =
      header.compression.empty() ? Compression::kNone : ParseCompression(header.compression, what);
  if (compression == Compression::kBz2)
    throw InputError(
        fmt::format("{}: compression \"bz2\" is not an MCAP chunk compression (\"\", lz4, zstd)", what));
  if (header.uncompressed_size > options_.max_chunk_bytes)
    throw InputError(fmt::format("{}: uncompressed size {} bytes exceeds the limit of {} bytes", what,
                                 header.uncompressed_size, options_.max_chunk_bytes));
  if (compression == Compression::kNone) {
    if (header.uncompressed_size != compressed.size())
      throw InputError(fmt::format("{}: uncompressed chunk holds {} bytes, its header says {}", what,
                                   compressed.size(), header.uncompressed_size));
    chunk_records_ = compressed;
  } else {
    decompressed_ = Decompress(compression, compressed, header.uncompressed_size, what);
    chunk_records_ = decompressed_;
  }
  if (header.uncompressed_crc != 0) {
    const std::uint32_t crc = Crc32(chunk_records_);
    if (crc != header.uncompressed_crc)
      throw InputError(fmt::format("{}: CRC mismatch (records 0x{:08x}, header 0x{:08x})", what, crc,
                                   header.uncompressed_crc));
  }
  chunk_pos_ = 0;
  chunk_offset_ = chunk_offset;
}

bool DataWalker::NextInChunk(RecordView& out) {
  const std::size_t offset = chunk_pos_;
  ByteCursor cursor(chunk_records_.subspan(offset),
                    fmt::format("{}: chunk at byte {}, record at byte {} of its records",
                                file_.Path().string(), chunk_offset_, offset));
  const auto opcode = static_cast<Opcode>(cursor.Read<std::uint8_t>("opcode"));
  const auto length = cursor.Read<std::uint64_t>("length");
  const ByteSpan content = cursor.Take(length, "record content");
  chunk_pos_ = offset + kRecordPrefixBytes + length;
  if (opcode != Opcode::kSchema && opcode != Opcode::kChannel && opcode != Opcode::kMessage) return false;
  out = RecordView{opcode, content, chunk_offset_, true, offset};
  return true;
}

}  // namespace pgff::loaders::mcap
