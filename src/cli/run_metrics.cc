#include "run_metrics.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/eval/metrics.h"
#include "pgff/lie/so3.h"

namespace pgff::cli {

namespace {

nlohmann::json StatsJson(const eval::Statistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std}, {"min", s.min},
          {"max", s.max},   {"n", s.n}};
}

// NEES of the pose (6-DoF): e = [Log(R_gt^T R_est); p_est - p_gt] against the pose block of P (body-frame
// rotation, world position), with the estimate anchored to the truth at the first matched pose by the
// filter's gauge: a rotation about gravity and a translation (4-DoF). The filter's world is gravity-aligned
// with yaw 0 and the origin at the start (imu/initializer.h), so its P says how far the pose can have moved
// from that anchor; a whole-trajectory least-squares alignment (the first version) moves the start pose too,
// where P is tiny, and gave NEES in the 1e5 for millimetre errors. Returns the mean and the median.
std::pair<double, double> PoseNees(const Trajectory& gt, const Trajectory& est,
                                   const std::vector<state::Cov>& covariances,
                                   const std::vector<std::size_t>& est_indices) {
  if (gt.Size() == 0) return {std::nan(""), std::nan("")};
  // Anchor: yaw of R_gt0 R_est0^T (about world z) and the translation that puts est 0 on gt 0.
  const Eigen::Matrix3d dR = gt.poses[0].linear() * est.poses[0].linear().transpose();
  const double yaw = std::atan2(dR(1, 0) - dR(0, 1), dR(0, 0) + dR(1, 1));
  const Eigen::Matrix3d R_align = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t_align = gt.poses[0].translation() - R_align * est.poses[0].translation();
  std::vector<double> values;
  for (std::size_t k = 0; k < gt.Size(); ++k) {
    const state::Cov& P = covariances[est_indices[k]];
    Eigen::Matrix<double, 6, 6> S = P.topLeftCorner<6, 6>();
    S.block<3, 3>(3, 3) = R_align * S.block<3, 3>(3, 3) * R_align.transpose();
    S.block<3, 3>(0, 3) = S.block<3, 3>(0, 3) * R_align.transpose();
    S.block<3, 3>(3, 0) = S.block<3, 3>(0, 3).transpose();
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = lie::LogSO3(gt.poses[k].linear().transpose() * (R_align * est.poses[k].linear()));
    e.tail<3>() = R_align * est.poses[k].translation() + t_align - gt.poses[k].translation();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) continue;
    values.push_back(e.dot(ldlt.solve(e)));
  }
  if (values.empty()) return {std::nan(""), std::nan("")};
  double sum = 0.0;
  for (double v : values) sum += v;
  std::vector<double> sorted = values;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  return {sum / values.size(), sorted[sorted.size() / 2]};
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
  if (!covariances.empty()) {
    const auto [mean, median] = PoseNees(gt, est, covariances, association.est_indices);
    m["nees_pose_mean"] = mean;  // 6 for a consistent filter (chi-square with 6 degrees of freedom)
    m["nees_pose_median"] = median;
  }
  return m;
}

}  // namespace pgff::cli
