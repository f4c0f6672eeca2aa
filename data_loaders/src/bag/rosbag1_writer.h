// Writer of ROS 1 bag v2.0 files (http://wiki.ros.org/Bags/Format/2.0), laid out as rosbag writes them:
// the bag header padded to 4096 bytes, chunks of message records (each connection record in the chunk
// before the connection's first message), index data after each chunk, and at the end the index: every
// connection record and one chunk info per chunk, with the bag header rewritten to point at it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bag/byte_span.h"
#include "bag/decompress.h"
#include "pgff/common/time.h"

namespace pgff::loaders {

class Rosbag1Writer {
 public:
  /// rosbag's default chunk threshold.
  static constexpr std::size_t kDefaultChunkBytes = 768 * 1024;

  /// Creates (truncates) `path`. `compression` is none, bz2 or lz4 (the ones ROS 1 reads); a chunk is
  /// closed once its uncompressed records reach `chunk_bytes`. Throws InputError otherwise.
  Rosbag1Writer(std::filesystem::path path, Compression compression = Compression::kNone,
                std::size_t chunk_bytes = kDefaultChunkBytes);
  /// Closes the bag when Close() was not called (errors are lost then: call Close()).
  ~Rosbag1Writer();
  Rosbag1Writer(const Rosbag1Writer&) = delete;
  Rosbag1Writer& operator=(const Rosbag1Writer&) = delete;

  /// A connection (ROS 1: one per topic here); returns its id for Write().
  std::uint32_t AddTopic(const std::string& name, const std::string& type, const std::string& md5sum,
                         const std::string& definition);
  /// Appends one serialized message, stamped with the time the log records it.
  void Write(std::uint32_t topic, TimeNs log_stamp_ns, ByteSpan data);
  /// Writes the last chunk and the index, and rewrites the bag header. Throws RuntimeError when the file
  /// cannot be written.
  void Close();

 private:
  struct Topic {
    std::string name, type, md5sum, definition;
    bool in_a_chunk = false;  ///< its connection record was written into a chunk already
  };
  struct IndexEntry {
    std::uint64_t time = 0;    ///< ROS time (sec | nsec << 32)
    std::uint32_t offset = 0;  ///< of the message record in the uncompressed chunk
  };
  struct ChunkInfo {
    std::uint64_t chunk_pos = 0, start_time = 0, end_time = 0;
    std::map<std::uint32_t, std::uint32_t> message_counts;
  };

  void WriteRecord(const std::vector<std::uint8_t>& header, ByteSpan data);
  void WriteBagHeader(std::uint64_t index_pos);
  void AppendConnection(std::vector<std::uint8_t>& out, std::uint32_t id) const;
  void FlushChunk();
  void WriteChunkInfo(const ChunkInfo& info);

  std::filesystem::path path_;
  std::ofstream out_;
  Compression compression_;
  std::size_t chunk_bytes_;
  std::vector<Topic> topics_;
  std::uint64_t position_ = 0;
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint32_t, std::vector<IndexEntry>> chunk_index_;
  ChunkInfo chunk_info_;
  std::vector<ChunkInfo> chunk_infos_;
  bool closed_ = false;
};

}  // namespace pgff::loaders
