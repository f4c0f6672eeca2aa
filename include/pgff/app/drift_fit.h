// `pgff eval drift-fit` as a library function: fits the odometry drift model (eval/drift_covariance.h) to
// results folders with ground truth and reports, per folder, the pose NEES with the filter covariance
// alone, with the fitted rates and with the rates of the run's own config, and the last pose's error
// against the fitted sigma.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pgff/eval/drift_covariance.h"

namespace pgff {

struct DriftFitFolders {
  std::vector<std::string> train, test;  ///< results folders of `pgff run`
  /// Empty, or one per folder (the training folders first, then the test folders): as `pgff eval run
  /// --gt` (a TUM or KITTI file or a simulator folder); empty: each run's input.
  std::vector<std::string> gt;
};

struct DriftFitFolderResult {
  std::string dir;
  double nees_filter = 0.0;  ///< against the filter P alone
  double nees_fitted = 0.0;  ///< against P + the drift with the fitted rates
  double nees_config = 0.0;  ///< against P + the drift with the rates of the run's config_resolved.yaml
  /// The last pose: error (rotation body frame rad, position world frame m) and the fitted model's sigma.
  Eigen::Matrix<double, 6, 1> last_error = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> last_sigma = Eigen::Matrix<double, 6, 1>::Zero();
};

struct DriftFitReport {
  eval::DriftFit fit;
  std::vector<DriftFitFolderResult> train, test;
};

/// Throws InputError naming the folder for a folder without covariances or ground truth, and for a --gt
/// count that is neither 0 nor one per folder.
DriftFitReport FitDriftModelToFolders(const DriftFitFolders& folders);

}  // namespace pgff
