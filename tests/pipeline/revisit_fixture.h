// Routes with known true poses through synthetic box worlds (tests/loop/synthetic_scene.h) for the
// loop-closure path of MappingSession: the odometry handed to the session drifts (a yaw and scale error per
// metre travelled), the scans are taken at the true poses, so a correct loop closure must pull the drifted
// trajectory back towards the truth.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "../loop/synthetic_scene.h"
#include "pgff/common/trajectory.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff::pipeline_test {

/// Odometry error per metre travelled: the heading turns by yaw_deg_per_m and steps are scale times
/// longer than true (a wheel/IMU-like drift that grows with distance).
struct DriftModel {
  double yaw_deg_per_m = 0.04;
  double scale = 1.01;
};

struct Route {
  std::vector<Eigen::Isometry3d> T_world_body_true;
  std::vector<Eigen::Isometry3d> T_world_body_odom;  ///< starts at the true pose 0, then drifts
  double frame_period_s = 0.1;
  double scan_range_m = 30.0;

  std::size_t Size() const { return T_world_body_true.size(); }
  Trajectory Truth() const;  ///< stamps as the session's (frame f at f * frame_period_s)
};

/// Integrates the true relative motions with the drift (T_odom_0 = T_true_0).
std::vector<Eigen::Isometry3d> DriftedOdometry(const std::vector<Eigen::Isometry3d>& T_world_body_true,
                                               const DriftModel& drift);

// --- Circuit: a ring road of radius kCircuitRadiusM through a field of boxes, driven counter-clockwise
// one lap plus `overlap_m`, 1 m per frame, starting at (R, 0) heading +y.
inline constexpr double kCircuitRadiusM = 20.0;
loop_test::Scene CircuitWorld();
Route CircuitRoute(double overlap_m, const DriftModel& drift);

// --- Aliased street: a straight road along +x, 1 m per frame, through place A (around x = 0), distinct
// boxes, then place B (around x = kAliasOffsetXM) whose first part repeats A's boxes at x < kSharedMaxXM
// (the alias: Scan Context and registration match B there to A) and whose rest differs. Never revisits.
inline constexpr double kAliasOffsetXM = 200.0;
inline constexpr double kSharedMaxXM = -12.0;  ///< in A's coordinates
loop_test::Scene AliasedStreetWorld();
Route AliasedStreetRoute(double start_x_m, double end_x_m, const DriftModel& drift);

/// Where the LiDAR sits on the body: off-centre and turned, so the session's extrinsic handling is used.
Eigen::Isometry3d TestBodyLidar();

/// The odometry output of frame f as LioOdometry would give it: pose = route odometry, deskewed scan =
/// the scene seen from the true LiDAR pose (within scan_range_m, half the points, 2 cm noise), every point
/// used for registration, no PGFF weights.
LioFrameOutput MakeFrameOutput(const loop_test::Scene& scene, const Route& route, std::size_t f,
                               const Eigen::Isometry3d& T_body_lidar, Rng& rng);

/// Feeds every frame of the route to the session (built with the same T_body_lidar), then Finish().
void Drive(MappingSession& session, const loop_test::Scene& scene, const Route& route,
           const Eigen::Isometry3d& T_body_lidar, std::uint64_t seed);

}  // namespace pgff::pipeline_test
