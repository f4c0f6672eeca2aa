// Writes a sequence in the NCLT layout, the exact inverse of the NCLT reader (nclt.h), so that a
// simulated sequence can be run through the NCLT path:
//   velodyne_sync/<utime>.bin  one file per sweep named by the sweep start (us); points p_velodyne =
//                              F p_lidar quantised to 5 mm (uint16 x y z, uint8 intensity, uint8 laser id)
//   ms25.csv                   utime, mag 0 0 0, accel F a, rot F omega (no header)
//   groundtruth.csv            utime, x, y, z, roll, pitch, heading of T_world_body =
//                              F T_world_imu F T_body_ms25^-1 (no header)
// The reader applies NCLT's fixed extrinsics, so the sequence must have T_imu_lidar = NcltImuLidar().
// Stamps are rounded to microseconds; points outside [-100, 227.675] m or not finite cannot be encoded
// and are dropped (counted in dropped_points()).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "pgff/common/imu.h"
#include "pgff/common/scan.h"
#include "pgff/common/trajectory.h"

namespace pgff::loaders {

class NcltExportWriter {
 public:
  /// Throws InputError when T_imu_lidar is not NcltImuLidar() (within 1e-6).
  NcltExportWriter(const std::filesystem::path& dir, const Eigen::Isometry3d& T_imu_lidar);
  void WriteFrame(const Scan& scan);
  void WriteImu(const ImuSamples& samples);
  /// T_world_imu with stamps (any rate; the reader interpolates to the sweep ends).
  void WriteGroundTruth(const Trajectory& T_world_imu);
  std::size_t dropped_points() const { return dropped_points_; }

 private:
  std::filesystem::path dir_;
  std::size_t dropped_points_ = 0;
};

}  // namespace pgff::loaders
