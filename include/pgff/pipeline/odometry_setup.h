// From the resolved configuration to the odometry's objects: what MapSequence, `pgff bench` and the
// benchmarks construct the same way.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "pgff/features/point_weighting.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/config.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff {

/// The LIO parameters of config (use_gnc from the method; lidar_only is left false for the caller).
LioParams MakeLioParams(const PgffConfig& config);

/// T_imu_lidar from the sensor section (rpy in degrees, translation in m).
Eigen::Isometry3d ConfigExtrinsic(const SensorParams& sensor);

/// PGFF weighting for methods pgff and pgff-gnc, nullptr (uniform weights) otherwise. The particles'
/// random stream is derived from run.seed, independent of any other stream.
std::unique_ptr<PointWeighting> MakeWeighting(const PgffConfig& config);

/// Keyframes, loop closure, pose graph and global map parameters of config (what a run's MappingSession and
/// `pgff merge` use).
MappingSessionParams MakeSessionParams(const PgffConfig& config);

}  // namespace pgff
