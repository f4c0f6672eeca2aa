// MapSequence's steps shared between its source files (private to the pipeline module).
#pragma once

#include <Eigen/Geometry>

#include "pgff/mapping/attributed_cloud.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/config.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff::pipeline {

/// The registration points of a frame in the world frame with their intensity and S, C, w (method pgff).
AttributedCloud SnapshotCloud(const LioFrameOutput& out, const Eigen::Isometry3d& T_imu_lidar);

}  // namespace pgff::pipeline

namespace pgff::pipeline {

/// The largest IMU readings a run accepts: 200 g of specific force and 100 rad/s (5700 deg/s), beyond
/// every IMU's range. A reading past them (1e300 from a corrupt log) or not finite would make the filter's
/// covariance infinite; it is dropped and counted (run.json counts.imu_samples_dropped).
inline constexpr double kMaxPlausibleAccelMps2 = 2000.0;
inline constexpr double kMaxPlausibleGyroRadS = 100.0;

/// Removes the samples beyond those limits or not finite; returns how many.
std::size_t DropImplausibleImuSamples(ImuSamples& samples);

}  // namespace pgff::pipeline
