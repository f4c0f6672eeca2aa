// Trajectory error metrics with evo's definitions (evo 1.36): absolute pose error (APE/ATE) of the
// translation part and relative pose error (RPE) of the translation (m) and rotation (deg) parts.
// All functions take index-aligned (associated) trajectories: pose i of `ref` belongs to pose i of `est`.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/eval/align.h"

namespace pgff::eval {

/// Summary of a list of errors. std is the population standard deviation (numpy's default), median the
/// mean of the two middle values for an even count. All zero when n == 0.
struct Statistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::size_t n = 0;
};

Statistics ComputeStatistics(std::vector<double> errors);

/// Rotation angle of R in radians, in [0, pi]: atan2(|axis * sin|, cos) rather than acos((tr R - 1) / 2)
/// clamped, so that small angles keep their precision (evo computes |log R| the same way).
double RotationAngleRad(const Eigen::Matrix3d& R);

/// ||p_est_i - p_ref_i|| per pose, metres (est already aligned).
std::vector<double> TranslationErrors(const Trajectory& ref, const Trajectory& est);

struct AteResult {
  Sim3Transform alignment;     ///< applied to the estimate before the errors were taken
  std::vector<double> errors;  ///< metres, one per pose
  Statistics statistics;
  std::string failure;  ///< empty on success, else why there is no result (degenerate alignment)
  bool Ok() const { return failure.empty(); }
};

/// APE of the translation part after aligning the estimate to the reference (evo_ape ... -a / -as).
AteResult ComputeAte(const Trajectory& ref, const Trajectory& est, Alignment alignment);

enum class DeltaUnit { kFrames, kMeters };

struct RpeOptions {
  double delta = 1.0;  ///< pair distance: frames (an integer >= 1) or metres (> 0)
  DeltaUnit delta_unit = DeltaUnit::kFrames;
  bool all_pairs = false;                     ///< every pose starts a pair, not only the previous pair's end
  double all_pairs_relative_tolerance = 0.1;  ///< metres with all_pairs: |path - delta| <= tol * delta
  /// Pairs chosen along the reference's path instead of the estimate's (evo's --pairs_from_reference);
  /// only matters for metre deltas.
  bool pairs_from_reference = false;

  /// Empty when the options are usable, else what is wrong, in words.
  std::string Validate() const;
};

using IndexPair = std::pair<std::size_t, std::size_t>;

/// The pose pairs (i, j), i < j, of a trajectory for a delta, as evo's filters choose them:
///  frames, consecutive: (0, d), (d, 2d), ...; frames, all pairs: (i, i + d) for every i;
///  metres, consecutive: walk the path, index k becomes an id when the length accumulated since the last
///    id reaches delta (index 0 is never an id), then consecutive ids are paired;
///  metres, all pairs: for every i the j > i whose path length from i is nearest delta (the first one on a
///    tie), kept when within the tolerance. O(n log n) (binary search on the accumulated path length).
std::vector<IndexPair> SelectPairs(const Trajectory& trajectory, const RpeOptions& options);

struct RpeResult {
  std::vector<IndexPair> pairs;
  std::vector<double> translation_errors_m;  ///< one per pair
  std::vector<double> rotation_errors_deg;   ///< one per pair
  Statistics translation;
  Statistics rotation;
};

/// Relative error of pair (i, j): E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), Q = reference, P = estimate, rigid
/// inverses; translation error = |t(E)| in metres (not divided by delta), rotation error = angle(R(E)) in
/// degrees. No alignment is applied here (RPE is invariant to a rigid one; align before for Sim(3)).
RpeResult ComputeRpe(const Trajectory& ref, const Trajectory& est, const RpeOptions& options);

}  // namespace pgff::eval
