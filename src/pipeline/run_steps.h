// MapSequence's steps shared between its source files (private to the pipeline module).
#pragma once

#include <Eigen/Geometry>

#include "pgff/mapping/attributed_cloud.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/config.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff::pipeline {

MappingSessionParams MakeSessionParams(const PgffConfig& config);

/// The registration points of a frame in the world frame with their intensity and S, C, w (method pgff).
AttributedCloud SnapshotCloud(const LioFrameOutput& out, const Eigen::Isometry3d& T_imu_lidar);

}  // namespace pgff::pipeline
