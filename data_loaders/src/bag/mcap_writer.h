// MCAP writer (mcap.dev/spec) for the simulator's ROS 2 export and the tests: header (profile "ros2"),
// schemas and channels in the data section, messages in chunks (none / lz4 / zstd) each followed by its
// message indexes, data end, and a summary (schemas, channels, statistics, chunk indexes) with summary
// offsets and the footer, so that `mcap info` and the ROS 2 tools read it with their indexes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bag/decompress.h"
#include "bag/mcap_records.h"
#include "pgff/common/time.h"

namespace pgff::loaders {

struct McapWriterOptions {
  Compression compression = Compression::kZstd;  ///< kNone, kLz4 or kZstd (MCAP has no bz2)
  std::size_t chunk_size_bytes = 4 << 20;        ///< a chunk is closed once its records reach this size
  bool write_summary = true;                     ///< false: footer with summary_start 0 (readers scan)
  std::string profile = "ros2";
  std::string library = "pgff";
};

class McapWriter {
 public:
  /// Creates (truncates) `path`; throws RuntimeError when it cannot be written.
  explicit McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  /// Closes the file if Close() was not called; errors there are lost, so call Close().
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  std::uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding = "cdr");
  /// A ROS 2 topic of one of the types msgs/cdr.h encodes: ros2msg schema (cdr::Definition) + cdr channel.
  std::uint16_t AddRos2Topic(const std::string& topic, const std::string& type);
  void Write(std::uint16_t channel_id, TimeNs log_time_ns, ByteSpan data);
  void Write(std::uint16_t channel_id, TimeNs log_time_ns, TimeNs publish_time_ns, ByteSpan data);
  /// Flushes the last chunk and writes the summary and footer; throws RuntimeError on a write failure.
  void Close();

 private:
  void Emit(ByteSpan bytes, bool data_section);
  void FlushChunk();
  std::vector<std::uint8_t> SummarySection(std::uint64_t summary_start);

  std::filesystem::path path_;
  McapWriterOptions options_;
  std::ofstream out_;
  bool closed_ = false;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;

  std::vector<mcap::Schema> schemas_;
  std::vector<mcap::Channel> channels_;
  std::vector<mcap::ChunkIndex> chunk_indexes_;
  mcap::Statistics statistics_;

  // The chunk being filled: its records and, per channel, (log time, offset in the records) pairs.
  std::vector<std::uint8_t> chunk_records_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
};

}  // namespace pgff::loaders
