// The message level of every recorded log (ROS 1 bag, ROS 2 sqlite3 bag, MCAP): topics with their types,
// and serialized messages streamed one at a time in the order they are stored (never the whole log in
// memory). Decoding the bytes into messages is msgs/'s job; turning messages into frames is logs/'.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/time.h"

namespace pgff::loaders {

/// How a topic's messages are serialized: ROS 1 (little-endian, no alignment) or CDR (ROS 2, XCDR1
/// little- or big-endian with the 4-byte encapsulation header).
enum class Serialization { kRos1, kCdr };

struct LogTopic {
  std::string name;    ///< "/os_node0/lidar_packets"
  std::string type;    ///< as the log writes it: "sensor_msgs/PointCloud2" or "sensor_msgs/msg/PointCloud2"
  std::string md5sum;  ///< ROS 1 connection md5sum ("" for ROS 2)
  std::string definition;  ///< the message definition text when the log stores it ("" otherwise)
  Serialization serialization = Serialization::kRos1;
  std::optional<std::size_t> message_count;  ///< from the index / summary / database when known up front
};

struct LogMessage {
  std::size_t topic = 0;           ///< index into LogReader::Topics()
  TimeNs log_stamp_ns = 0;         ///< the time the log recorded the message (not the header stamp)
  std::vector<std::uint8_t> data;  ///< the serialized message
  std::size_t index = 0;           ///< position in the log (0, 1, ... in the order Next() returns them)
  std::uint64_t file_offset = 0;   ///< byte offset of the record holding it (for error messages; 0 if n/a)
};

class LogReader {
 public:
  virtual ~LogReader() = default;
  virtual const std::filesystem::path& Path() const = 0;
  /// "ROS 1 bag v2.0", "ROS 2 bag (sqlite3)", "MCAP".
  virtual std::string FormatName() const = 0;
  virtual const std::vector<LogTopic>& Topics() const = 0;
  /// Only messages of these topics are returned (others are passed over without copying); all by default.
  virtual void SelectTopics(const std::vector<std::size_t>& topics) = 0;
  /// The next message, or nullopt after the last. Throws InputError naming the file, the byte offset or
  /// message index and what was expected; messages returned before stay valid.
  virtual std::optional<LogMessage> Next() = 0;
  /// What the reader assumed or repaired (a bag without index read by scanning, ...).
  virtual std::vector<std::string> Warnings() const { return {}; }
};

/// The container format of `path` by its content: "ros1" (a file starting "#ROSBAG V2.0"), "mcap" (a file
/// starting with the MCAP magic), "ros2-sqlite" (a folder with metadata.yaml and *.db3, or a .db3 file);
/// "" when it is none of them.
std::string DetectLogFormat(const std::filesystem::path& path);

/// Opens a log of any of those formats. Throws InputError naming the file when it is none of them or its
/// header is broken.
std::unique_ptr<LogReader> OpenLogReader(const std::filesystem::path& path);

}  // namespace pgff::loaders
