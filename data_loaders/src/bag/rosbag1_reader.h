// Streaming reader of ROS 1 bag v2.0 files (http://wiki.ros.org/Bags/Format/2.0): messages in file order,
// chunk by chunk, one decompressed chunk in memory at a time. Topics and message counts come from the
// index at the end (connection and chunk info records); a bag without a usable index (not closed, or cut
// short) is scanned from the start instead, with a warning.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "bag/decompress.h"
#include "bag/log_reader.h"
#include "bag/rosbag1_file.h"

namespace pgff::loaders {

class Rosbag1Reader final : public LogReader {
 public:
  /// Reads the bag header and the index (or scans the bag for its connections). Throws InputError naming
  /// the file, the record and its byte offset.
  explicit Rosbag1Reader(std::filesystem::path path);

  const std::filesystem::path& Path() const override { return path_; }
  std::string FormatName() const override { return "ROS 1 bag v2.0"; }
  const std::vector<LogTopic>& Topics() const override { return topics_; }
  void SelectTopics(const std::vector<std::size_t>& topics) override;
  /// LogMessage::index counts every message record of the bag in file order, selected or not.
  std::optional<LogMessage> Next() override;
  std::vector<std::string> Warnings() const override { return warnings_; }

 private:
  struct BagHeader {
    std::uint64_t index_pos = 0;
    std::uint32_t conn_count = 0, chunk_count = 0;
  };
  /// The decompressed chunk being read.
  struct Chunk {
    std::vector<std::uint8_t> bytes;
    std::size_t position = 0;
    std::uint64_t record_offset = 0;
    std::optional<std::uint64_t> data_offset;  ///< file offset of bytes[0] when stored uncompressed
  };

  void ReadBagHeader();
  bool ReadIndex();
  void ScanForConnections();
  void RegisterConnection(const rosbag1::RecordHeader& header, ByteSpan data);
  void LoadChunk(const rosbag1::FileRecord& record, const rosbag1::RecordHeader& header);
  std::string LocationInChunk(std::size_t position) const;
  /// Walks records until the next selected message (deliver) or the end of the bag (counting messages
  /// per connection into `counts`).
  std::optional<LogMessage> Advance(bool deliver, std::unordered_map<std::uint32_t, std::size_t>* counts);
  std::optional<LogMessage> NextInChunk(bool deliver, std::unordered_map<std::uint32_t, std::size_t>* counts);
  void Rewind();
  bool IsSelected(std::size_t topic) const;

  std::filesystem::path path_;
  rosbag1::BagFile file_;
  BagHeader header_;
  std::uint64_t first_record_ = 0;  ///< after the bag header
  std::uint64_t data_end_ = 0;      ///< index_pos, or the file size when the bag is scanned
  std::vector<LogTopic> topics_;
  std::unordered_map<std::uint32_t, std::size_t> topic_of_connection_;
  bool select_all_ = true;
  std::vector<bool> selected_;
  std::uint64_t next_record_ = 0;
  Chunk chunk_;
  std::vector<std::uint8_t> read_buffer_;
  std::size_t message_index_ = 0;
  std::optional<std::string> failure_;  ///< the error Next() threw; thrown again on later calls
  std::vector<std::string> warnings_;
};

std::unique_ptr<LogReader> OpenRosbag1(const std::filesystem::path& path);

}  // namespace pgff::loaders
