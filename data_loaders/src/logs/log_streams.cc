// Topic choice (log_streams.h).
#include "logs/log_streams.h"

#include <fmt/format.h>

#include "msgs/decode.h"
#include "pgff/common/error.h"

namespace pgff::loaders {

namespace {

using msgs::MessageKind;

bool NameHas(const LogTopic& topic, std::string_view word) {
  return topic.name.find(word) != std::string::npos;
}

// Ouster drivers publish lidar and IMU packets as the same message type; the topic name tells them apart.
bool IsOusterImuPackets(const LogTopic& topic) {
  return msgs::KindOfType(topic.type) == MessageKind::kOusterPacket && NameHas(topic, "imu");
}
bool IsOusterLidarPackets(const LogTopic& topic) {
  return msgs::KindOfType(topic.type) == MessageKind::kOusterPacket && !NameHas(topic, "imu");
}
bool IsLidarCandidate(const LogTopic& topic) {
  const MessageKind kind = msgs::KindOfType(topic.type);
  return kind == MessageKind::kPointCloud2 || kind == MessageKind::kVelodyneScan ||
         IsOusterLidarPackets(topic);
}
bool IsImuCandidate(const LogTopic& topic) {
  return msgs::KindOfType(topic.type) == MessageKind::kImu || IsOusterImuPackets(topic);
}

std::string Describe(const std::vector<LogTopic>& topics, const std::vector<std::size_t>& indices) {
  std::vector<std::string> names;
  for (std::size_t i : indices) names.push_back(fmt::format("{} ({})", topics[i].name, topics[i].type));
  return names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
}

// The index of the topic named `wanted`, or of the only candidate; `kind` names the flag in errors.
std::optional<std::size_t> Choose(const std::vector<LogTopic>& topics, const std::string& wanted,
                                  bool (*candidate)(const LogTopic&), const char* kind,
                                  const std::string& what, std::vector<std::string>& notes) {
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    if (candidate(topics[i])) candidates.push_back(i);
  }
  if (!wanted.empty()) {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (topics[i].name != wanted) continue;
      if (!candidate(topics[i])) {
        throw InputError(
            fmt::format("{}: --{}-topic {} has type {}, which pgff cannot map as {}; candidates: {}", what,
                        kind, wanted, topics[i].type, kind, Describe(topics, candidates)));
      }
      notes.push_back(fmt::format("{}: {} ({}, chosen with --{}-topic)", kind, wanted, topics[i].type, kind));
      return i;
    }
    throw InputError(fmt::format("{}: --{}-topic {}: no such topic; candidates: {}", what, kind, wanted,
                                 Describe(topics, candidates)));
  }
  if (candidates.size() > 1) {
    throw InputError(fmt::format("{}: {} {} topics: {}; choose one with --{}-topic", what, candidates.size(),
                                 kind, Describe(topics, candidates), kind));
  }
  if (candidates.empty()) return std::nullopt;
  notes.push_back(fmt::format("{}: {} ({}, the only {} topic)", kind, topics[candidates[0]].name,
                              topics[candidates[0]].type, kind));
  return candidates[0];
}

}  // namespace

LogStreams ChooseStreams(const std::vector<LogTopic>& topics, const std::string& lidar_topic,
                         const std::string& imu_topic, const std::string& what) {
  LogStreams streams;
  const std::optional<std::size_t> lidar =
      Choose(topics, lidar_topic, IsLidarCandidate, "lidar", what, streams.notes);
  if (!lidar) {
    std::vector<std::size_t> all(topics.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    throw InputError(
        fmt::format("{}: no LiDAR topic (expected sensor_msgs/PointCloud2, velodyne_msgs/VelodyneScan "
                    "or ouster_ros/PacketMsg); topics: {}",
                    what, Describe(topics, all)));
  }
  streams.lidar_topic = *lidar;
  const MessageKind lidar_kind = msgs::KindOfType(topics[*lidar].type);
  streams.lidar = lidar_kind == MessageKind::kPointCloud2    ? LidarStreamKind::kPointCloud2
                  : lidar_kind == MessageKind::kVelodyneScan ? LidarStreamKind::kVelodyneScan
                                                             : LidarStreamKind::kOusterPackets;
  if (imu_topic != "none") {
    streams.imu_topic = Choose(topics, imu_topic, IsImuCandidate, "imu", what, streams.notes);
    if (streams.imu_topic && IsOusterImuPackets(topics[*streams.imu_topic]))
      streams.imu = ImuStreamKind::kOusterPackets;
    if (!streams.imu_topic) streams.notes.push_back("imu: none in the log (LiDAR-only)");
  } else {
    streams.notes.push_back("imu: none (--imu-topic none)");
  }
  const bool ouster = streams.lidar == LidarStreamKind::kOusterPackets ||
                      (streams.imu_topic && streams.imu == ImuStreamKind::kOusterPackets);
  if (ouster) {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (msgs::KindOfType(topics[i].type) == MessageKind::kString && NameHas(topics[i], "metadata")) {
        streams.metadata_topic = i;
        streams.notes.push_back(fmt::format("metadata: {} (Ouster sensor JSON)", topics[i].name));
        break;
      }
    }
  }
  return streams;
}

}  // namespace pgff::loaders
