// Which pose of the estimate belongs to which pose of the reference, before any metric is computed.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pgff/common/time.h"
#include "pgff/common/trajectory.h"

namespace pgff::eval {

enum class AssociationMethod { kStamps, kFrameIds, kIndex };

/// "timestamps", "frame ids", "index".
std::string_view AssociationMethodName(AssociationMethod method);

struct AssociationOptions {
  double t_max_diff_s = 0.01;  ///< largest |t_ref - t_est| of a stamp pair, seconds (evo's default)
  /// Empty when the options are usable, else what is wrong, in words.
  std::string Validate() const;
};

/// Index-aligned pairs: pose ref_indices[k] of the reference and est_indices[k] of the estimate.
struct Association {
  AssociationMethod method = AssociationMethod::kIndex;
  std::vector<std::size_t> ref_indices;
  std::vector<std::size_t> est_indices;
  /// Poses without a partner: of the shorter trajectory (stamps) or of the estimate (frame ids).
  std::size_t unmatched = 0;
  /// Empty when the association is usable; else why not, in words (no pairs, different lengths, ...).
  std::string failure;

  std::size_t Size() const { return ref_indices.size(); }
  bool Ok() const { return failure.empty(); }
};

/// evo's timestamp association: every stamp of the shorter trajectory (the estimate when both have the same
/// length) is matched to the nearest stamp of the other (the earlier one on a tie) and the pair is kept
/// when |dt| <= t_max_diff_ns. A stamp of the longer trajectory may be matched more than once, as in evo.
/// Both stamp lists must be sorted (the readers guarantee it); O(n log m).
Association AssociateByStamps(const Trajectory& ref, const Trajectory& est, TimeNs t_max_diff_ns);

/// Pairs of equal KITTI frame id. A trajectory without frame_ids has id = line index (a plain KITTI file
/// holds every frame from 0).
Association AssociateByFrameIds(const Trajectory& ref, const Trajectory& est);

/// Pose k with pose k; fails unless both have the same number of poses.
Association AssociateByIndex(const Trajectory& ref, const Trajectory& est);

/// Stamps when both trajectories have them, else frame ids when either has them, else index.
Association Associate(const Trajectory& ref, const Trajectory& est, const AssociationOptions& options = {});

/// The poses (and stamps, frame ids when present) at `indices`, in that order.
Trajectory Subset(const Trajectory& trajectory, const std::vector<std::size_t>& indices);

/// Frame id of pose i: frame_ids[i] when present, else i.
long FrameId(const Trajectory& trajectory, std::size_t i);

}  // namespace pgff::eval
