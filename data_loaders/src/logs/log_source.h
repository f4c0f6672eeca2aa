// A recorded log (ROS 1 bag, ROS 2 bag in sqlite3 or MCAP storage, MCAP file) as a SequenceSource: the
// chosen LiDAR topic (PointCloud2, VelodyneScan or Ouster packets) becomes sweeps, the IMU topic
// (sensor_msgs/Imu or Ouster IMU packets) the IMU stream, the Ouster metadata topic the extrinsic.
// Streamed: one message (one decompressed chunk) at a time.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "pgff/loaders/open_sequence.h"
#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

/// format: "rosbag1", "ros2" or "mcap" (the container is detected from the content; the name is what
/// SequenceInfo::format reports). Throws InputError naming the log for a log without a LiDAR topic, an
/// ambiguous topic choice, or a first LiDAR message that cannot be decoded.
std::unique_ptr<SequenceSource> OpenLogSequence(const std::filesystem::path& path, const std::string& format,
                                                const LoaderOptions& options);

/// The pcap sources (packets/velodyne_pcap_source.h, packets/ouster_pcap_source.h) with LoaderOptions.
std::unique_ptr<SequenceSource> OpenVelodynePcapSequence(const std::filesystem::path& path,
                                                         const LoaderOptions& options);
std::unique_ptr<SequenceSource> OpenOusterPcapSequence(const std::filesystem::path& path,
                                                       const LoaderOptions& options);

}  // namespace pgff::loaders
