// KITTI odometry (the layout the benchmark distributes, and the simulator's export, kitti_export.h):
//   sequences/NN/velodyne/NNNNNN.bin   float32 x y z reflectance per point (Velodyne frame, x forward,
//                                      y left, z up); reflectance in [0, 1] goes to Scan::intensity as is
//   sequences/NN/times.txt             one stamp in s per scan (line k = scan k; required)
//   sequences/NN/calib.txt             "Tr: 12 numbers" = T_cam0_velo (needed for the ground truth)
//   poses/NN.txt                       KITTI 3x4 T_cam0start_cam0 per scan (sequences 00-10 only)
// What pgff delivers:
//   - ground truth in the LiDAR frame: T_lidar0_lidar = Tr^-1 T Tr (semantic-kitti-api#133), at the scan
//     stamp (the scan's end stamp equals its start: duration 0, since KITTI gives no sweep times);
//   - no per-point time unless LoaderOptions::synthesize_point_time (AzimuthTimeOffsets): then the sweep
//     is centred on the times.txt stamp (KITTI triggers the cameras when the laser faces forward, the
//     middle of the sweep) and the ground truth is interpolated to the sweep end;
//   - no IMU.
// The simulator's export is recognised by velodyne_times/ or imu.txt beside velodyne/. There times.txt is
// the sweep start, poses.txt holds LiDAR poses at the sweep end, velodyne_times/NNNNNN.bin the float32
// per-point time (s from the sweep start), imu.txt "t wx wy wz ax ay az" (s on the times.txt clock, rad/s,
// m/s^2, IMU frame) and T_imu_lidar.txt the extrinsic; the ground truth is then T_world_imu (world =
// the LiDAR frame at the end of scan 0).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <vector>

#include "pgff/common/scan.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

inline constexpr std::size_t kKittiPointBytes = 16;

/// Reads a KITTI velodyne .bin (throws InputError naming the file and the truncated record when the size
/// is not a multiple of 16 bytes). `buffer`, when given, is reused for the file's bytes: a stream of
/// 2 MB scans otherwise pays fresh-page faults for a new buffer every frame (most of the read time on a VM).
Scan ReadKittiBin(const std::filesystem::path& path, std::vector<float>* buffer = nullptr);

/// Per-point time offsets in s for a LiDAR spinning clockwise seen from above (Velodyne HDL/VLP: the
/// azimuth atan2(y, x) decreases with time) whose sweep starts and ends behind it (azimuth +-pi):
///   t = sweep_s * 0.5 * (1 - atan2(y, x) / pi)
/// i.e. KISS-ICP's 0.5 * (yaw / pi + 1) with yaw = -atan2(y, x), scaled by the sweep. A point straight
/// ahead gets sweep_s / 2, one behind on the left 0, one behind on the right sweep_s.
std::vector<float> AzimuthTimeOffsets(const std::vector<Eigen::Vector3f>& points, double sweep_s);

/// Tr = T_cam0_velo of a KITTI odometry calib.txt ("Tr: 12 numbers", row-major 3x4).
Eigen::Isometry3d ReadKittiCalibTr(const std::filesystem::path& path);

/// A 4x4 row-major matrix on four lines (the simulator's T_imu_lidar.txt); must be rigid.
Eigen::Isometry3d ReadMatrix4(const std::filesystem::path& path);

/// Opens a KITTI odometry sequence folder (the one holding velodyne/) or a dataset root whose sequences/
/// holds exactly one sequence.
std::unique_ptr<SequenceSource> OpenKittiOdometry(const std::filesystem::path& path,
                                                  const LoaderOptions& options);

}  // namespace pgff::loaders
