// The LiDAR topic of a log, message by message, into sweeps: PointCloud2 clouds (through the cloud
// assembler, which merges packet-sized clouds and splits multi-revolution ones), VelodyneScan packets or
// Ouster packets (through the same packet decoders as the pcaps, so a bag and the pcap of a recording give
// the same points). Ouster IMU packets go through the Ouster decoder too.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bag/log_reader.h"
#include "logs/log_streams.h"
#include "pgff/common/imu.h"
#include "pgff/common/scan.h"
#include "pgff/loaders/open_sequence.h"

namespace pgff::loaders {

class LidarMessages {
 public:
  virtual ~LidarMessages() = default;
  /// A message of the LiDAR topic; appends completed sweeps (and IMU samples packets carried).
  virtual void AddLidar(const LogTopic& topic, const LogMessage& message, const std::string& what,
                        std::vector<Scan>& sweeps, ImuSamples& imu) = 0;
  /// A message of an IMU packet topic (Ouster); sensor_msgs/Imu is decoded by the source itself.
  virtual void AddImuPacket(const LogTopic& topic, const LogMessage& message, const std::string& what,
                            ImuSamples& imu);
  /// The last sweep, after the last message.
  virtual void Finish(std::vector<Scan>& sweeps) = 0;

  virtual std::string Model() const { return ""; }
  /// The header frame_id of the LiDAR messages ("" for packet topics).
  virtual std::string FrameId() const { return ""; }
  virtual std::optional<Eigen::Isometry3d> ExtrinsicImuLidar() const { return std::nullopt; }
  virtual std::string PointTimeNote() const = 0;
  virtual std::vector<std::string> Warnings() const { return {}; }
};

/// The decoder for the chosen LiDAR stream. `metadata_json`: the Ouster sensor JSON (from the log's
/// metadata topic or --metadata); required for Ouster packets (InputError naming the log otherwise).
std::unique_ptr<LidarMessages> MakeLidarMessages(const LogStreams& streams, const LoaderOptions& options,
                                                 const std::string& metadata_json,
                                                 const std::string& log_name);

}  // namespace pgff::loaders
