// KITTI raw data, synced+rectified drives (the devkit's readme, raw_data):
//   <date>/calib_imu_to_velo.txt                "R: 9 numbers" "T: 3 numbers" = T_velo_imu
//   <date>/<date>_drive_NNNN_sync/velodyne_points/data/NNNNNNNNNN.bin   float32 x y z reflectance
//   .../velodyne_points/timestamps{,_start,_end}.txt   "2011-09-26 13:02:25.964389445" per scan (UTC)
//   .../oxts/data/NNNNNNNNNN.txt                 30 numbers: lat lon alt roll pitch yaw vn ve vf vl vu
//                                                ax ay az af al au wx wy wz wf wl wu pos_accuracy ...
//   .../oxts/timestamps.txt                      one date stamp per packet
// What pgff delivers:
//   - scans: sweep from timestamps_start to timestamps_end (the scans are not motion-compensated);
//     per-point time only with LoaderOptions::synthesize_point_time (AzimuthTimeOffsets over that sweep);
//   - IMU (the OXTS unit; body = IMU): accelerations (specific force, m/s^2) and angular rates (rad/s).
//     The devkit documents ax ay az / wx wy wz as the vehicle-body axes (x forward, y left, z up) and
//     af al au / wf wl wu as axes kept parallel to the earth surface. The body axes are what an IMU
//     measures in the frame whose pose the ground truth is, so "xyz" is the default; "flu" is what
//     kitti2bag publishes. 10 Hz in the synced data;
//   - ground truth T_world_imu from GPS/INS as the devkit's convertOxtsToPose: Mercator projection with
//     the scale of the first latitude, R = Rz(yaw) Ry(pitch) Rx(roll), relative to the first packet;
//     interpolated (linear + slerp) to each sweep end;
//   - T_imu_lidar = T_velo_imu^-1 from calib_imu_to_velo.txt one level up.
// The unsynced "extract" layout (text scans, 100 Hz OXTS) is not read.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

#include "pgff/common/time.h"
#include "pgff/loaders/open_sequence.h"

namespace pgff::loaders {

/// "YYYY-MM-DD HH:MM:SS[.fraction]" (UTC, up to 9 decimals) -> ns since the UNIX epoch, exactly; nullopt
/// when the text is not of that form.
std::optional<TimeNs> ParseKittiRawStamp(std::string_view text);

inline constexpr std::size_t kOxtsFields = 30;

struct OxtsPacket {
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  ///< yaw 0 = east, counter-clockwise positive
  Eigen::Vector3d accel_xyz = Eigen::Vector3d::Zero();    ///< ax ay az, vehicle-body axes, m/s^2
  Eigen::Vector3d accel_flu = Eigen::Vector3d::Zero();    ///< af al au, m/s^2
  Eigen::Vector3d gyro_xyz = Eigen::Vector3d::Zero();     ///< wx wy wz, rad/s
  Eigen::Vector3d gyro_flu = Eigen::Vector3d::Zero();     ///< wf wl wu, rad/s
};

/// One OXTS packet file (one line of 30 numbers); throws InputError naming the file and the field.
OxtsPacket ReadOxtsFile(const std::filesystem::path& path);

/// The devkit's latToScale: cos(lat0).
double MercatorScale(double lat0_deg);

/// The devkit's pose of one packet before it is made relative to the first: translation (Mercator x, y
/// with earth radius 6378137 m and `scale`; altitude), rotation Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d OxtsPoseMercator(const OxtsPacket& packet, double scale);

/// T_velo_imu of calib_imu_to_velo.txt ("R:" 9 numbers row-major, "T:" 3 numbers).
Eigen::Isometry3d ReadKittiRigidCalib(const std::filesystem::path& path);

/// Opens a <drive>_sync folder.
std::unique_ptr<SequenceSource> OpenKittiRaw(const std::filesystem::path& path, const LoaderOptions& options);

}  // namespace pgff::loaders
