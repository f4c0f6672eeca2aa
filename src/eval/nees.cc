#include "pgff/eval/nees.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"

namespace pgff::eval {

NeesResult ComputeAnchoredPoseNees(const Trajectory& ref, const Trajectory& est,
                                   const std::vector<PoseCovariance6>& covariances) {
  PGFF_CHECK(ref.Size() == est.Size() && est.Size() == covariances.size(),
             "NEES needs aligned inputs: {} reference poses, {} estimates, {} covariances", ref.Size(),
             est.Size(), covariances.size());
  NeesResult r;
  r.mean = r.median = std::numeric_limits<double>::quiet_NaN();
  if (ref.Size() == 0) return r;
  // Anchor: the yaw of R_ref0 R_est0^T about world z, and the translation that puts est 0 on ref 0.
  const Eigen::Matrix3d dR = ref.poses[0].linear() * est.poses[0].linear().transpose();
  const double yaw = std::atan2(dR(1, 0) - dR(0, 1), dR(0, 0) + dR(1, 1));
  const Eigen::Matrix3d R_align = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t_align = ref.poses[0].translation() - R_align * est.poses[0].translation();
  std::vector<double> values;
  for (std::size_t k = 0; k < ref.Size(); ++k) {
    // The rotation error is in the body frame (unchanged by the anchor); the position block turns with it.
    PoseCovariance6 S = covariances[k];
    S.block<3, 3>(3, 3) = R_align * S.block<3, 3>(3, 3) * R_align.transpose();
    S.block<3, 3>(0, 3) = S.block<3, 3>(0, 3) * R_align.transpose();
    S.block<3, 3>(3, 0) = S.block<3, 3>(0, 3).transpose();
    const Eigen::AngleAxisd rotation_error(ref.poses[k].linear().transpose() *
                                           (R_align * est.poses[k].linear()));
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = rotation_error.angle() * rotation_error.axis();
    e.tail<3>() = R_align * est.poses[k].translation() + t_align - ref.poses[k].translation();
    const Eigen::LDLT<PoseCovariance6> ldlt(S);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) {
      ++r.skipped;
      continue;
    }
    values.push_back(e.dot(ldlt.solve(e)));
  }
  r.n = values.size();
  if (values.empty()) return r;
  double sum = 0.0;
  for (double v : values) sum += v;
  r.mean = sum / static_cast<double>(values.size());
  std::sort(values.begin(), values.end());
  const std::size_t h = values.size() / 2;
  r.median = values.size() % 2 == 1 ? values[h] : 0.5 * (values[h - 1] + values[h]);
  return r;
}

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 == 1 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace

IncrementSigmaRatios ComputeIncrementSigmaRatios(const Trajectory& ref, const Trajectory& est,
                                                 const std::vector<PoseCovariance6>& covariances) {
  PGFF_CHECK(ref.Size() == est.Size() && est.Size() == covariances.size(),
             "increment ratios need aligned inputs: {} reference poses, {} estimates, {} covariances",
             ref.Size(), est.Size(), covariances.size());
  std::vector<double> position, rotation;
  for (std::size_t k = 1; k < ref.Size(); ++k) {
    const double sigma_rot = std::sqrt(covariances[k].block<3, 3>(0, 0).trace() / 3.0);
    const double sigma_pos = std::sqrt(covariances[k].block<3, 3>(3, 3).trace() / 3.0);
    if (!(sigma_rot > 0.0) || !(sigma_pos > 0.0)) continue;
    const Eigen::Isometry3d d_ref = ref.poses[k - 1].inverse(Eigen::Isometry) * ref.poses[k];
    const Eigen::Isometry3d d_est = est.poses[k - 1].inverse(Eigen::Isometry) * est.poses[k];
    const Eigen::Isometry3d E = d_ref.inverse(Eigen::Isometry) * d_est;
    const double angle = Eigen::AngleAxisd(E.linear()).angle();
    position.push_back(E.translation().norm() / std::sqrt(3.0) / sigma_pos);
    rotation.push_back(angle / std::sqrt(3.0) / sigma_rot);
  }
  IncrementSigmaRatios r;
  r.n = position.size();
  r.position = Median(position);
  r.rotation = Median(rotation);
  return r;
}

}  // namespace pgff::eval
