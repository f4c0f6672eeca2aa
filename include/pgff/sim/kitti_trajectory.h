// KITTI odometry ground truth as a simulator trajectory source. KITTI poses are T_cam0(0)_cam0(k): the left
// camera at frame k in the left camera frame at frame 0 (x right, y down, z forward). The simulator's world
// is z up and gravity-aligned, so the conversion is
//   T_world_body(k) = [R_level R_zup_cam, t0] * T_k * Tr * T_velo_body
// with Tr = T_cam0_velo (calib.txt), the fixed axis permutation
//   R_zup_cam = [0 0 1; -1 0 0; 0 -1 0]   (x_world = z_cam forward, y_world = -x_cam left, z_world = -y_cam
//   up),
// R_level the smallest rotation taking the mean of the body z axes over the sequence to +z (identity when
// options.level is false), and t0 putting the first body position at the origin. Relative motion is
// untouched: T_world_body(0)^-1 T_world_body(k) = T_velo_body^-1 Tr^-1 T_k Tr T_velo_body (the README's
// LiDAR pose Tr^-1 T_k Tr for T_velo_body = I).
//
// Why levelling: the camera at frame 0 is not level. On sequence 00 the mean LiDAR up axis is 2.6 deg off
// the camera's -y, and the trajectory climbs 25 m over a flat 500 m suburb; levelled, its z range is 3.4 m
// and the best-fit plane of the positions is within 0.3 deg of horizontal. A car's up axis averaged over a
// drive is vertical to within the average road slope, so the mean is a sound gravity estimate.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>

#include "pgff/common/time.h"
#include "pgff/common/trajectory.h"

namespace pgff::sim {

/// Tr = T_cam0_velo of KITTI odometry sequences 00, 01 and 02 (their calib.txt).
Eigen::Isometry3d KittiVeloToCam0Seq00To02();

/// R_zup_cam above.
Eigen::Matrix3d KittiZUpFromCamera();

struct KittiGroundTruthOptions {
  Eigen::Isometry3d T_cam0_velo = KittiVeloToCam0Seq00To02();     ///< Tr of the sequence
  Eigen::Isometry3d T_velo_body = Eigen::Isometry3d::Identity();  ///< body (IMU) frame in the LiDAR frame
  TimeNs start_stamp_ns = 0;                                      ///< stamp of frame 0
  double rate_hz = 10.0;                                          ///< frame k at start + k / rate
  bool level = true;                                              ///< apply R_level (see above)
};

/// R_level above: the smallest rotation taking the mean z axis of the poses' bodies to +z.
Eigen::Matrix3d LevellingRotation(const Trajectory& poses);

/// Converts KITTI poses (T_cam0(0)_cam0(k)) to T_world_body in the z-up world, stamped at the given rate.
Trajectory KittiPosesToZUpWorld(const Trajectory& kitti_poses, const KittiGroundTruthOptions& options = {});

/// Reads a KITTI ground-truth file (12 numbers per line; pgff::InputError on a malformed file) and converts
/// it with KittiPosesToZUpWorld.
Trajectory ReadKittiGroundTruth(const std::filesystem::path& path,
                                const KittiGroundTruthOptions& options = {});

}  // namespace pgff::sim
