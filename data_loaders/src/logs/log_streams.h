// Which topics of a log are mapped: the LiDAR stream (PointCloud2, VelodyneScan packets or Ouster packets),
// the IMU stream (sensor_msgs/Imu or Ouster IMU packets) and the Ouster metadata topic. Automatic when
// there is one candidate of each kind; --lidar-topic / --imu-topic choose otherwise.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "bag/log_reader.h"

namespace pgff::loaders {

enum class LidarStreamKind { kPointCloud2, kVelodyneScan, kOusterPackets };
enum class ImuStreamKind { kImu, kOusterPackets };

struct LogStreams {
  std::size_t lidar_topic = 0;
  LidarStreamKind lidar = LidarStreamKind::kPointCloud2;
  std::optional<std::size_t> imu_topic;
  ImuStreamKind imu = ImuStreamKind::kImu;
  std::optional<std::size_t> metadata_topic;  ///< Ouster: std_msgs/String with the sensor's JSON
  std::vector<std::string> notes;             ///< why each topic was chosen, for inspect and run.json
};

/// Chooses the streams. `lidar_topic` / `imu_topic` empty = automatic; imu_topic "none" = LiDAR only.
/// Throws InputError naming `what` and listing the candidates when a choice is needed or a named topic is
/// absent or of a type pgff cannot map.
LogStreams ChooseStreams(const std::vector<LogTopic>& topics, const std::string& lidar_topic,
                         const std::string& imu_topic, const std::string& what);

}  // namespace pgff::loaders
