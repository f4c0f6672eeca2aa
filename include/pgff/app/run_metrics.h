// Accuracy of a run against ground truth, for run.json and the console: ATE after SE(3) alignment, drift
// (RPE translation over a distance, in % of it) and the 6-DoF pose NEES of the filter covariance.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/eval/drift_covariance.h"
#include "pgff/eval/nees.h"

namespace pgff {

/// gt and est reduced to their poses matched by stamp (within 1 ms), with est's covariances (may be
/// empty) reduced alike. failure is non-empty when the stamps cannot be associated.
struct MatchedPoses {
  Trajectory gt, est;
  std::vector<eval::PoseCovariance6> covariances;
  std::string failure;
};
MatchedPoses MatchByStamp(const Trajectory& gt, const Trajectory& est,
                          const std::vector<eval::PoseCovariance6>& covariances);

/// est and gt: T_world_imu at the same stamps (associated by stamp); covariances (the filter's, may be
/// empty: no NEES) index-aligned with est. NEES twice: of the filter covariance alone (nees_pose_*) and of
/// the world-frame covariance P + D with the drift model (nees_world_*, eval/drift_covariance.h).
nlohmann::json ComputeRunMetrics(const Trajectory& gt, const Trajectory& est,
                                 const std::vector<eval::PoseCovariance6>& covariances,
                                 const eval::DriftModelParams& drift = {});

}  // namespace pgff
