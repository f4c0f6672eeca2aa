// The sequential side of the MCAP reader: a bounds-checked file (every read checked against the file size
// before allocating) and a walker over the data section that yields records in file order, opening each
// Chunk (one decompressed chunk in memory at a time) and yielding its inner records.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bag/decompress.h"
#include "bag/mcap_records.h"

namespace pgff::loaders::mcap {

class McapFile {
 public:
  explicit McapFile(const std::filesystem::path& path);
  const std::filesystem::path& Path() const { return path_; }
  std::uint64_t Size() const { return size_; }
  /// Reads [offset, offset + n) into `out` (resized); throws InputError naming `what` when the file is
  /// shorter, before allocating.
  void ReadAt(std::uint64_t offset, std::uint64_t n, std::vector<std::uint8_t>& out, std::string_view what);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

struct RecordView {
  Opcode opcode = Opcode::kHeader;
  ByteSpan content;               ///< valid until the next call of Next()
  std::uint64_t file_offset = 0;  ///< of the record, or of the chunk holding it
  bool in_chunk = false;
  std::uint64_t offset_in_chunk = 0;  ///< of the record in the chunk's uncompressed records
};

struct WalkOptions {
  std::uint64_t start = 0;            ///< first record (after the header)
  std::uint64_t end = 0;              ///< the data section ends here at the latest
  std::uint64_t max_chunk_bytes = 0;  ///< ceiling of a chunk's uncompressed size
  /// True for chunks (by file offset) that hold none of the wanted messages: passed over unread.
  std::function<bool(std::uint64_t)> skip_chunk;
};

class DataWalker {
 public:
  DataWalker(McapFile& file, WalkOptions options)
      : file_(file), options_(std::move(options)), pos_(options_.start) {}
  /// The next Schema, Channel or Message record (others are passed over); false at the Data End record,
  /// the footer, options.end or a clean end of the file. Throws InputError at a truncated or corrupt record.
  bool Next(RecordView& out);
  /// True when the walk ended at the end of the file rather than at a Data End record or the footer.
  bool EndedAtEndOfFile() const { return ended_at_eof_; }

 private:
  bool NextInChunk(RecordView& out);
  void OpenChunk(std::uint64_t chunk_offset);
  std::string Where(std::uint64_t offset) const;

  McapFile& file_;
  WalkOptions options_;
  std::uint64_t pos_;
  bool ended_at_eof_ = false;
  std::vector<std::uint8_t> record_;        // the current top-level record's content
  std::vector<std::uint8_t> decompressed_;  // the current chunk's records, when compressed
  ByteSpan chunk_records_;
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_offset_ = 0;
};

}  // namespace pgff::loaders::mcap
