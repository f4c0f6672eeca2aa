// Writes a sequence in the KITTI odometry layout (DESIGN.md section 5) so other tools run on the same data:
//   velodyne/NNNNNN.bin        float32 x y z reflectance per point (LiDAR frame; reflectance = intensity/255)
//   velodyne_times/NNNNNN.bin  float32 per-point time offset from the scan start (s), same order
//   times.txt                  scan start times in s from the first scan's start
//   poses.txt                  KITTI 3x4 LiDAR poses at scan END, in the LiDAR frame of scan 0's end
//   calib.txt                  P0..P3 = [I | 0] and Tr = identity (there is no camera: camera = LiDAR)
//   imu.txt                    "t wx wy wz ax ay az" (s from the same origin, rad/s, m/s^2, IMU frame)
//   T_imu_lidar.txt            the 4x4 extrinsic, row-major, 4 lines
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "pgff/common/imu.h"
#include "pgff/common/scan.h"
#include "pgff/common/trajectory.h"

namespace pgff::loaders {

class KittiExportWriter {
 public:
  KittiExportWriter(const std::filesystem::path& dir, const Eigen::Isometry3d& T_imu_lidar);
  /// Writes frame `index` (consecutive from 0) with the true IMU pose at the scan end.
  void WriteFrame(std::size_t index, const Scan& scan, const Eigen::Isometry3d& T_world_imu_end);
  void WriteImu(const ImuSamples& samples);
  /// Writes poses.txt, calib.txt and T_imu_lidar.txt.
  void Finish();

 private:
  std::filesystem::path dir_;
  Eigen::Isometry3d T_imu_lidar_;
  std::ofstream times_;
  TimeNs origin_ns_ = 0;
  bool have_origin_ = false;
  Trajectory poses_lidar0_;
  Eigen::Isometry3d T_lidar0_world_ = Eigen::Isometry3d::Identity();
};

}  // namespace pgff::loaders
