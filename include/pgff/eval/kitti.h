// The KITTI odometry benchmark's segment drift (devkit evaluate_odometry.cpp, and the Python port that
// accepts "index + 12" estimates with missing frames and adds alignment and ATE): for every 10th frame of
// the ground truth and every segment length 100, 200, ..., 800 m measured along the GROUND TRUTH path,
// the error of the estimate's relative pose over the segment, divided by the length.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/eval/align.h"

namespace pgff::eval {

struct KittiOptions {
  std::vector<double> segment_lengths_m = {100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0};
  std::size_t step_frames = 10;            ///< a segment starts at every step_frames-th ground-truth frame
  Alignment alignment = Alignment::kSim3;  ///< applied to the estimate first (the golden case: 7 DoF)

  /// Empty when the options are usable, else what is wrong, in words.
  std::string Validate() const;
};

struct KittiSegmentError {
  long first_frame = 0;
  long last_frame = 0;
  double length_m = 0.0;
  double translation_error = 0.0;         ///< |t(E)| / length, m/m
  double rotation_error_rad_per_m = 0.0;  ///< angle(R(E)) / length
};

struct KittiResult {
  double t_err_percent = 0.0;       ///< mean translation_error * 100
  double r_err_deg_per_100m = 0.0;  ///< mean rotation_error_rad_per_m in deg per 100 m
  double ate_rmse_m = 0.0;          ///< RMSE of position errors over the common frames, after alignment
  std::vector<KittiSegmentError> segments;
  Sim3Transform alignment;           ///< estimate (re-based to its first frame) -> ground truth (re-based)
  std::size_t frames = 0;            ///< estimate frames that have a ground-truth frame
  std::size_t unmatched_frames = 0;  ///< estimate frames without one (left out, counted here)
  std::string failure;               ///< empty on success, else why there is no result
  bool Ok() const { return failure.empty(); }
};

/// Frames are identified by frame id (Trajectory::frame_ids, else the line index; a plain ground-truth
/// file holds frames 0..n-1). Both trajectories are first re-based on the estimate's first frame
/// (T_first^-1 T_i, as the Python devkit does: this is the whole alignment for Alignment::kNone), then the
/// estimate is aligned on the common positions. The relative poses use general matrix inverses and the
/// rotation angle acos(clamp((tr - 1) / 2)), as the devkit does, so results match it to the last digits.
/// Segments whose first or last frame is missing from the estimate are skipped (devkit rule). Averages are
/// over all segments of all lengths.
KittiResult EvaluateKitti(const Trajectory& gt, const Trajectory& est, const KittiOptions& options = {});

}  // namespace pgff::eval
