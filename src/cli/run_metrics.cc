#include "run_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/eval/metrics.h"
#include "pgff/lie/so3.h"

namespace pgff::cli {

namespace {

nlohmann::json StatsJson(const eval::Statistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"n", s.n}};
}

// NEES of the pose: e = [Log(R_gt^T R_est); p_est - p_gt] after aligning the estimate, with the pose block
// of P (body-frame rotation, world position; the alignment rotation carries the position block along).
double MeanPoseNees(const Trajectory& gt, const Trajectory& est_aligned, const Eigen::Matrix3d& R_align,
                    const std::vector<state::Cov>& covariances, const std::vector<std::size_t>& est_indices) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < gt.Size(); ++k) {
    const state::Cov& P = covariances[est_indices[k]];
    Eigen::Matrix<double, 6, 6> S = P.topLeftCorner<6, 6>();
    S.block<3, 3>(3, 3) = R_align * S.block<3, 3>(3, 3) * R_align.transpose();
    S.block<3, 3>(0, 3) = S.block<3, 3>(0, 3) * R_align.transpose();
    S.block<3, 3>(3, 0) = S.block<3, 3>(0, 3).transpose();
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = lie::LogSO3(gt.poses[k].linear().transpose() * est_aligned.poses[k].linear());
    e.tail<3>() = est_aligned.poses[k].translation() - gt.poses[k].translation();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) continue;
    sum += e.dot(ldlt.solve(e));
    ++n;
  }
  return n > 0 ? sum / n : std::nan("");
}

}  // namespace

nlohmann::json ComputeRunMetrics(const Trajectory& gt_all, const Trajectory& est_all,
                                 const std::vector<state::Cov>& covariances) {
  nlohmann::json m;
  const eval::Association association = eval::AssociateByStamps(gt_all, est_all, 1'000'000);  // 1 ms
  if (!association.Ok() || association.Size() < 3) {
    m["failure"] = association.Ok() ? "fewer than 3 poses matched the ground truth" : association.failure;
    return m;
  }
  const Trajectory gt = eval::Subset(gt_all, association.ref_indices);
  const Trajectory est = eval::Subset(est_all, association.est_indices);
  const eval::AteResult ate = eval::ComputeAte(gt, est, eval::Alignment::kSe3);
  m["poses_matched"] = association.Size();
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
  const auto alignment = eval::ComputeAlignment(gt, est, eval::Alignment::kSe3);
  if (alignment && !covariances.empty()) {
    const Trajectory aligned = eval::Transformed(est, *alignment);
    m["nees_pose_mean"] = MeanPoseNees(gt, aligned, alignment->rotation, covariances, association.est_indices);
  }
  return m;
}

}  // namespace pgff::cli
