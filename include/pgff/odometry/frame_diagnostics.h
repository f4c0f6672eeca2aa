// What the estimator did on one frame (DESIGN.md 1.5): one row of frames.csv.
#pragma once

#include <cstddef>
#include <limits>

#include "pgff/common/time.h"
#include "pgff/features/weighting_diagnostics.h"

namespace pgff {

struct ModuleTimesMs {
  double imu = 0.0;         ///< propagation + deskew
  double preprocess = 0.0;  ///< range filter + downsampling
  double weights = 0.0;     ///< PGFF surprise + consensus (0 for uniform / gnc)
  double update = 0.0;      ///< IEKF iterations
  double map = 0.0;         ///< map insertion + removal
  double total = 0.0;
};

struct FrameDiagnostics {
  static constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

  std::size_t index = 0;
  TimeNs stamp_ns = 0;              ///< scan end: the pose's stamp
  std::size_t points_in = 0;        ///< raw points of the scan
  std::size_t points_used = 0;      ///< points given to the update (after filtering and downsampling)
  int correspondences = 0;          ///< points with a plane in the last iteration
  int iterations = 0;
  bool converged = false;
  double condition_number = kNotApplicable;
  bool degenerate = false;          ///< update skipped or badly conditioned
  bool deskewed = false;
  /// PGFF (NaN when the method has no particles / surprise), filled by the weighting itself.
  WeightingDiagnostics weighting;
  // The filter's own pose uncertainty: sqrt(trace / 3) of the position (m) and rotation (deg) blocks of
  // the IEKF prior (the IMU prediction, what the PGFF particles are drawn from) and posterior covariance.
  double prior_sigma_pos_m = kNotApplicable;
  double prior_sigma_rot_deg = kNotApplicable;
  double sigma_pos_m = kNotApplicable;
  double sigma_rot_deg = kNotApplicable;
  ModuleTimesMs ms;
  /// Why a frame produced no update (e.g. "imu initialisation"), empty otherwise.
  const char* note = "";
};

}  // namespace pgff
