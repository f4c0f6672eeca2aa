#include "pgff/eval/association.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "pgff/common/error.h"

namespace pgff::eval {

namespace {

/// Index of the stamp in `sorted` nearest to `stamp`, the earlier one on a tie (numpy's argmin).
std::size_t NearestIndex(const std::vector<TimeNs>& sorted, TimeNs stamp) {
  const auto upper = std::lower_bound(sorted.begin(), sorted.end(), stamp);
  if (upper == sorted.begin()) return 0;
  if (upper == sorted.end()) return sorted.size() - 1;
  const auto lower = upper - 1;
  return static_cast<std::size_t>((stamp - *lower <= *upper - stamp ? lower : upper) - sorted.begin());
}

}  // namespace

std::string_view AssociationMethodName(AssociationMethod method) {
  switch (method) {
    case AssociationMethod::kStamps:
      return "timestamps";
    case AssociationMethod::kFrameIds:
      return "frame ids";
    case AssociationMethod::kIndex:
      return "index";
  }
  return "?";
}

std::string AssociationOptions::Validate() const {
  if (!(t_max_diff_s >= 0.0) || !std::isfinite(t_max_diff_s)) {
    return fmt::format("t_max_diff_s must be a finite number >= 0, found {}", t_max_diff_s);
  }
  return {};
}

Association AssociateByStamps(const Trajectory& ref, const Trajectory& est, TimeNs t_max_diff_ns) {
  PGFF_CHECK(ref.stamps_ns.size() == ref.Size() && est.stamps_ns.size() == est.Size(),
             "stamp association needs one stamp per pose");
  Association association;
  association.method = AssociationMethod::kStamps;
  const bool ref_is_shorter = ref.Size() < est.Size();
  const std::vector<TimeNs>& shorter = ref_is_shorter ? ref.stamps_ns : est.stamps_ns;
  const std::vector<TimeNs>& longer = ref_is_shorter ? est.stamps_ns : ref.stamps_ns;
  std::vector<std::size_t>& shorter_indices =
      ref_is_shorter ? association.ref_indices : association.est_indices;
  std::vector<std::size_t>& longer_indices =
      ref_is_shorter ? association.est_indices : association.ref_indices;
  for (std::size_t i = 0; i < shorter.size() && !longer.empty(); ++i) {
    const std::size_t j = NearestIndex(longer, shorter[i]);
    if (std::abs(longer[j] - shorter[i]) > t_max_diff_ns) continue;
    shorter_indices.push_back(i);
    longer_indices.push_back(j);
  }
  association.unmatched = shorter.size() - association.Size();
  if (association.Size() == 0) {
    association.failure = fmt::format("no pair of stamps within {} s (reference {} poses, estimate {} poses)",
                                      NsToSeconds(t_max_diff_ns), ref.Size(), est.Size());
  }
  return association;
}

Association AssociateByFrameIds(const Trajectory& ref, const Trajectory& est) {
  Association association;
  association.method = AssociationMethod::kFrameIds;
  std::unordered_map<long, std::size_t> ref_index_of_id;
  ref_index_of_id.reserve(ref.Size());
  for (std::size_t i = 0; i < ref.Size(); ++i) ref_index_of_id.emplace(FrameId(ref, i), i);
  for (std::size_t j = 0; j < est.Size(); ++j) {
    const auto found = ref_index_of_id.find(FrameId(est, j));
    if (found == ref_index_of_id.end()) continue;
    association.ref_indices.push_back(found->second);
    association.est_indices.push_back(j);
  }
  association.unmatched = est.Size() - association.Size();
  if (association.Size() == 0) {
    association.failure = fmt::format("no frame id of the estimate ({} poses) is in the reference ({} poses)",
                                      est.Size(), ref.Size());
  }
  return association;
}

Association AssociateByIndex(const Trajectory& ref, const Trajectory& est) {
  Association association;
  association.method = AssociationMethod::kIndex;
  if (ref.Size() != est.Size() || ref.Empty()) {
    association.failure = fmt::format(
        "association by index needs the same number of poses, found {} in the reference and {} in the "
        "estimate (give stamps or frame ids to match them)",
        ref.Size(), est.Size());
    return association;
  }
  association.ref_indices.resize(ref.Size());
  for (std::size_t i = 0; i < ref.Size(); ++i) association.ref_indices[i] = i;
  association.est_indices = association.ref_indices;
  return association;
}

Association Associate(const Trajectory& ref, const Trajectory& est, const AssociationOptions& options) {
  if (ref.HasStamps() && est.HasStamps()) {
    // Rounded to the nanosecond: stamps are exact integers, so "0.01" means exactly 10 ms.
    return AssociateByStamps(ref, est, SecondsToNs(options.t_max_diff_s));
  }
  if (!ref.frame_ids.empty() || !est.frame_ids.empty()) return AssociateByFrameIds(ref, est);
  return AssociateByIndex(ref, est);
}

Trajectory Subset(const Trajectory& trajectory, const std::vector<std::size_t>& indices) {
  Trajectory subset;
  subset.poses.reserve(indices.size());
  for (const std::size_t i : indices) {
    subset.poses.push_back(trajectory.poses[i]);
    if (trajectory.HasStamps()) subset.stamps_ns.push_back(trajectory.stamps_ns[i]);
    if (!trajectory.frame_ids.empty()) subset.frame_ids.push_back(trajectory.frame_ids[i]);
  }
  return subset;
}

long FrameId(const Trajectory& trajectory, std::size_t i) {
  return trajectory.frame_ids.empty() ? static_cast<long>(i) : trajectory.frame_ids[i];
}

}  // namespace pgff::eval
