// Accuracy of a run against ground truth, for run.json and the console: ATE after SE(3) alignment, drift
// (RPE translation over a distance, in % of it) and the 6-DoF pose NEES of the filter covariance.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/eval/drift_covariance.h"
#include "pgff/eval/nees.h"

namespace pgff::cli {

/// est and gt: T_world_imu at the same stamps (associated by stamp); covariances (the filter's, may be
/// empty: no NEES) index-aligned with est. NEES twice: of the filter covariance alone (nees_pose_*) and of
/// the world-frame covariance P + D with the drift model (nees_world_*, eval/drift_covariance.h).
nlohmann::json ComputeRunMetrics(const Trajectory& gt, const Trajectory& est,
                                 const std::vector<eval::PoseCovariance6>& covariances,
                                 const eval::DriftModelParams& drift = {});

}  // namespace pgff::cli
