// odometry_covariance.csv of a results folder: the filter's 6x6 pose covariance per odometry pose, so that
// NEES and the drift fit (eval/drift_covariance.h) can be computed after the run.
//
//   stamp_ns,c_0_0,c_0_1,...,c_5_5   (the 21 upper-triangular entries, row by row)
//
// Order of the state: [dtheta_x, dtheta_y, dtheta_z (body frame, rad), dp_x, dp_y, dp_z (world frame, m)],
// the layout of the IEKF's error state (odometry/iekf.h); entries in rad^2, rad m and m^2.
#pragma once

#include <filesystem>
#include <vector>

#include "pgff/common/time.h"
#include "pgff/eval/nees.h"

namespace pgff::results {

struct StampedPoseCovariances {
  std::vector<TimeNs> stamps_ns;
  std::vector<eval::PoseCovariance6> covariances;
};

/// Writes atomically (atomic_file.h); throws RuntimeError naming the file when it cannot.
void WritePoseCovariancesCsv(const std::filesystem::path& path, const StampedPoseCovariances& c);
/// Throws InputError naming the file and line for a missing file, a short row or a non-number.
StampedPoseCovariances ReadPoseCovariancesCsv(const std::filesystem::path& path);

}  // namespace pgff::results
