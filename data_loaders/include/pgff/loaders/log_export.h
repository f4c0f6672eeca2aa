// Writes a sequence as a log, so that long logs exist for tests and benchmarks and a simulated sequence can
// be mapped through the same path as a robot's recording (`pgff simulate --export mcap|rosbag1`):
//   /points        sensor_msgs/PointCloud2, frame "lidar", velodyne_pointcloud layout (x y z intensity
//                  ring time; time = float32 s from the header stamp = sweep start), recorded at the sweep
//                  end
//   /imu           sensor_msgs/Imu, frame "imu", recorded at its stamp (interleaved with the clouds in time)
//   /tf_static     tf2_msgs/TFMessage: imu -> lidar = T_imu_lidar (the extrinsic the reader takes from it)
//   /ground_truth  geometry_msgs/PoseStamped, frame "world": T_world_imu (the reader's --gt-topic)
// MCAP: ROS 2 (CDR, ros2msg schemas, zstd chunks); ROS 1 bag v2.0 (lz4 chunks).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>

#include "pgff/common/imu.h"
#include "pgff/common/scan.h"
#include "pgff/common/trajectory.h"

namespace pgff::loaders {

enum class LogExportFormat { kMcap, kRosbag1 };

class LogExportWriter {
 public:
  /// Creates the log at `path` (a file). Throws RuntimeError when it cannot be written.
  LogExportWriter(const std::filesystem::path& path, LogExportFormat format,
                  const Eigen::Isometry3d& T_imu_lidar);
  ~LogExportWriter();
  LogExportWriter(const LogExportWriter&) = delete;
  LogExportWriter& operator=(const LogExportWriter&) = delete;

  /// The whole IMU stream (kept and written interleaved with the frames, in time order).
  void SetImu(ImuSamples samples);
  /// One sweep; the IMU samples up to its end are written before it.
  void WriteFrame(const Scan& scan);
  /// T_world_imu at any rate.
  void WriteGroundTruth(const Trajectory& T_world_imu);
  /// Writes the remaining IMU samples and closes the log; throws RuntimeError on a write failure.
  void Close();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgff::loaders
