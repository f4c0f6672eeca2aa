// Top-level record access of a ROS 1 bag file: reads a record's header and the length of its data at a
// byte offset, checking both against the file size before reading or allocating.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "bag/rosbag1_records.h"
#include "pgff/common/error.h"

namespace pgff::loaders::rosbag1 {

/// A record that runs past the end of the file (a bag cut short). An InputError like any other; the
/// reader tells it apart to read what comes before the cut.
class TruncatedBag : public InputError {
 public:
  using InputError::InputError;
};

/// One top-level record: its header bytes (owned) and where its data is.
struct FileRecord {
  std::uint64_t offset = 0;  ///< of the record's first byte (the header length)
  std::vector<std::uint8_t> header_bytes;
  std::uint64_t data_offset = 0;
  std::uint32_t data_size = 0;
  std::uint64_t End() const { return data_offset + data_size; }
};

class BagFile {
 public:
  /// Opens `path` and checks the "#ROSBAG V2.0" line. Throws InputError naming the file.
  explicit BagFile(const std::filesystem::path& path);

  const std::string& Name() const { return name_; }
  std::uint64_t Size() const { return size_; }

  /// The record at `offset`, or nullopt when `offset` is the end of the file. Throws TruncatedBag when
  /// the record runs past the end.
  std::optional<FileRecord> ReadRecord(std::uint64_t offset);
  /// Reads `record`'s data into `out` (resized).
  void ReadData(const FileRecord& record, std::vector<std::uint8_t>& out);

 private:
  void ReadAt(std::uint64_t offset, std::uint8_t* out, std::size_t size);
  std::uint32_t ReadU32At(std::uint64_t offset);

  std::string name_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

}  // namespace pgff::loaders::rosbag1
