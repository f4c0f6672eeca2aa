// The inter-session alignment error of a merged map against ground truth at the sessions' common places
// (issue 24's target: 5 cm and 0.2 deg), split into what the merge can and cannot fix.
//
// At a pair of frames (i of session a, j of session b) that the truth puts within a radius, the error is
// E = (G_a_i^-1 G_b_j)^-1 (T_a_i^-1 T_b_j). Its rotation is, to first order, the angle between the two
// sessions' world-frame rotation errors D_s = R_T_s R_G_s^T at those frames. The mean of D_a^T D_b over the
// places is the merge's own (rigid) part; how far each session's D_s strays from its mean over its frames
// at the common places is that session's odometry error, which no rigid alignment removes.
//
// Frames: the poses are compared in the LiDAR frame (estimate: T_world_imu T_imu_lidar as the run assumed
// it; truth: with the true extrinsic of the manifest's platform_errors), because the map is made of LiDAR
// points: each simulated session has its own unknown extrinsic error (0.2-1 deg), which offsets its IMU
// frame but not its map.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>

#include "pgff/common/trajectory.h"

namespace pgff::test {

struct AlignmentError {
  int places = 0;
  double rms_m = 0.0, max_m = 0.0, max_deg = 0.0;
  double rms_deg = 0.0;    ///< RMS of the rotation errors' angles
  double rigid_deg = 0.0;  ///< angle of the mean D_a^T D_b: the merge's rotation offset
  double spread_a_deg = 0.0, spread_b_deg = 0.0;  ///< max angle of D_s from its mean at the places
};

/// The poses of est (every frame with a stamp in gt) and gt moved into the LiDAR frame: est by the
/// manifest's nominal T_imu_lidar, gt by platform_errors.T_imu_lidar_true (nominal when absent).
struct SessionPoses {
  Trajectory est, gt;  ///< index-aligned
};
SessionPoses LidarFramePoses(const Trajectory& est, const Trajectory& gt, const std::filesystem::path& sim_dir);

/// The error at every pair of frames (every 10th of each) the truth puts within radius_m of each other.
AlignmentError CommonPlaceError(const SessionPoses& a, const SessionPoses& b, double radius_m);

/// Max angle (deg) of each session's world-frame rotation error from its mean, at session a's frames of
/// the common places with b (the odometry-only spread, for est = the run's own trajectory).
double RotationErrorSpreadDeg(const SessionPoses& a, const SessionPoses& b, double radius_m);

}  // namespace pgff::test
