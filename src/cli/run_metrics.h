// Accuracy of a run against ground truth, for run.json and the console: ATE after SE(3) alignment, drift
// (RPE translation over a distance, in % of it) and the 6-DoF pose NEES of the filter covariance.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/imu/state_layout.h"

namespace pgff::cli {

/// est and gt: T_world_imu at the same stamps (associated by stamp); covariances index-aligned with est.
nlohmann::json ComputeRunMetrics(const Trajectory& gt, const Trajectory& est, const std::vector<state::Cov>& covariances);

}  // namespace pgff::cli
