// What `pgff eval run` and `pgff eval drift-fit` share: where a folder's ground truth comes from, and the
// drift model it was run with. Private to the app module.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pgff/common/time.h"
#include "pgff/common/trajectory.h"
#include "pgff/eval/drift_covariance.h"

namespace pgff::detail {

struct GroundTruth {
  Trajectory poses;                ///< stamped
  std::filesystem::path loops_gt;  ///< empty: compute revisits
  std::string description;
};

/// gt: a TUM or KITTI file or a simulator folder; empty: the run's input when it is a simulator folder.
/// loops_gt: overrides the simulator folder's loops_gt.csv. KITTI poses get the stamps of frame_stamps.
GroundTruth ResolveGroundTruth(const std::filesystem::path& dir, const std::string& gt,
                               const std::string& loops_gt, const std::vector<TimeNs>& frame_stamps);

/// The drift model the run was made with (its config_resolved.yaml), else the defaults.
eval::DriftModelParams RunDriftModel(const std::filesystem::path& dir);

}  // namespace pgff::detail
