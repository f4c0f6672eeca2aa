#include "pgff/app/run_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/eval/metrics.h"
#include "pgff/eval/nees.h"

namespace pgff {

namespace {

nlohmann::json StatsJson(const eval::Statistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std}, {"min", s.min},
          {"max", s.max},   {"n", s.n}};
}

}  // namespace

MatchedPoses MatchByStamp(const Trajectory& gt, const Trajectory& est,
                          const std::vector<eval::PoseCovariance6>& covariances) {
  MatchedPoses out;
  const eval::Association association = eval::AssociateByStamps(gt, est, 1'000'000);  // 1 ms
  if (!association.Ok()) {
    out.failure = association.failure;
    return out;
  }
  out.gt = eval::Subset(gt, association.ref_indices);
  out.est = eval::Subset(est, association.est_indices);
  if (!covariances.empty()) {
    for (std::size_t i : association.est_indices) out.covariances.push_back(covariances.at(i));
  }
  return out;
}

nlohmann::json ComputeRunMetrics(const Trajectory& gt_all, const Trajectory& est_all,
                                 const std::vector<eval::PoseCovariance6>& covariances,
                                 const eval::DriftModelParams& drift) {
  nlohmann::json m;
  const MatchedPoses matched = MatchByStamp(gt_all, est_all, covariances);
  if (!matched.failure.empty() || matched.est.Size() < 3) {
    m["failure"] = matched.failure.empty() ? "fewer than 3 poses matched the ground truth" : matched.failure;
    return m;
  }
  const Trajectory& gt = matched.gt;
  const Trajectory& est = matched.est;
  const eval::AteResult ate = eval::ComputeAte(gt, est, eval::Alignment::kSe3);
  m["poses_matched"] = est.Size();
  m["path_length_m"] = gt.PathLengthM();
  if (!ate.failure.empty()) {
    m["failure"] = ate.failure;
    return m;
  }
  m["ate_se3_m"] = StatsJson(ate.statistics);
  const double delta_m = std::clamp(std::floor(gt.PathLengthM() / 4.0), 1.0, 100.0);
  eval::RpeOptions rpe_options;
  rpe_options.delta = delta_m;
  rpe_options.delta_unit = eval::DeltaUnit::kMeters;
  rpe_options.pairs_from_reference = true;  // the estimate may wander while static; walk the truth
  const eval::RpeResult rpe = eval::ComputeRpe(gt, est, rpe_options);
  if (!rpe.pairs.empty()) {
    m["rpe_delta_m"] = delta_m;
    m["rpe_translation_m"] = StatsJson(rpe.translation);
    m["rpe_rotation_deg"] = StatsJson(rpe.rotation);
    m["drift_percent"] = 100.0 * rpe.translation.mean / delta_m;
  }
  if (!matched.covariances.empty()) {
    // Anchored at the first matched pose by the filter's gauge (eval/nees.h): the filter's world is
    // gravity-aligned with yaw 0 and the origin at its start (imu/initializer.h).
    const std::vector<eval::PoseCovariance6>& pose_covariances = matched.covariances;
    const eval::NeesResult nees = eval::ComputeAnchoredPoseNees(gt, est, pose_covariances);
    m["nees_pose_mean"] = nees.mean;  // 6 for a consistent filter (chi-square with 6 degrees of freedom)
    m["nees_pose_median"] = nees.median;
    // The drift of the map the filter registers against (eval/drift_covariance.h), accumulated along est.
    const eval::NeesResult world =
        eval::ComputeAnchoredPoseNees(gt, est, eval::WorldCovariances(est, pose_covariances, drift));
    m["nees_world_mean"] = world.mean;
    m["nees_world_median"] = world.median;
    m["drift_model"] = {{"rot_sigma_deg_per_sqrt_m", drift.rot_sigma_deg_per_sqrt_m},
                        {"pos_sigma_m_per_sqrt_m", drift.pos_sigma_m_per_sqrt_m}};
    // Frame to frame (eval/nees.h): whether P describes the per-frame error, which drift hides from NEES.
    const eval::IncrementSigmaRatios inc = eval::ComputeIncrementSigmaRatios(gt, est, pose_covariances);
    m["increment_sigma_ratio"] = {{"position", inc.position}, {"rotation", inc.rotation}, {"pairs", inc.n}};
  }
  return m;
}

}  // namespace pgff
