#include "pgff/eval/nees.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <utility>

#include "pgff/common/error.h"
#include "pgff/eval/metrics.h"

namespace pgff::eval {

AnchoredPoseErrors ComputeAnchoredPoseErrors(const Trajectory& ref, const Trajectory& est) {
  PGFF_CHECK(ref.Size() == est.Size(),
             "anchored errors need aligned inputs: {} reference poses, {} estimates", ref.Size(), est.Size());
  AnchoredPoseErrors out;
  if (ref.Size() == 0) return out;
  // Anchor: the yaw of R_ref0 R_est0^T about world z, and the translation that puts est 0 on ref 0.
  const Eigen::Matrix3d dR = ref.poses[0].linear() * est.poses[0].linear().transpose();
  const double yaw = std::atan2(dR(1, 0) - dR(0, 1), dR(0, 0) + dR(1, 1));
  out.R_align = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t_align = ref.poses[0].translation() - out.R_align * est.poses[0].translation();
  out.errors.reserve(ref.Size());
  for (std::size_t k = 0; k < ref.Size(); ++k) {
    // The rotation error is in the body frame, so the anchor leaves it as it is.
    const Eigen::AngleAxisd rotation_error(ref.poses[k].linear().transpose() *
                                           (out.R_align * est.poses[k].linear()));
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = rotation_error.angle() * rotation_error.axis();
    e.tail<3>() = out.R_align * est.poses[k].translation() + t_align - ref.poses[k].translation();
    out.errors.push_back(e);
  }
  return out;
}

PoseCovariance6 AnchorCovariance(const PoseCovariance6& P, const Eigen::Matrix3d& R_align) {
  PoseCovariance6 S = P;
  S.block<3, 3>(3, 3) = R_align * P.block<3, 3>(3, 3) * R_align.transpose();
  S.block<3, 3>(0, 3) = P.block<3, 3>(0, 3) * R_align.transpose();
  S.block<3, 3>(3, 0) = S.block<3, 3>(0, 3).transpose();
  return S;
}

NeesResult ComputeAnchoredPoseNees(const Trajectory& ref, const Trajectory& est,
                                   const std::vector<PoseCovariance6>& covariances) {
  PGFF_CHECK(ref.Size() == est.Size() && est.Size() == covariances.size(),
             "NEES needs aligned inputs: {} reference poses, {} estimates, {} covariances", ref.Size(),
             est.Size(), covariances.size());
  NeesResult r;
  r.mean = r.median = std::numeric_limits<double>::quiet_NaN();
  const AnchoredPoseErrors anchored = ComputeAnchoredPoseErrors(ref, est);
  std::vector<double> values;
  for (std::size_t k = 0; k < anchored.errors.size(); ++k) {
    const Eigen::LDLT<PoseCovariance6> ldlt(AnchorCovariance(covariances[k], anchored.R_align));
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) {
      ++r.skipped;
      continue;
    }
    values.push_back(anchored.errors[k].dot(ldlt.solve(anchored.errors[k])));
  }
  r.n = values.size();
  if (values.empty()) return r;
  const Statistics stats = ComputeStatistics(std::move(values));
  r.mean = stats.mean;
  r.median = stats.median;
  return r;
}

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
    position.push_back(E.translation().norm() / std::sqrt(3.0) / sigma_pos);
    rotation.push_back(RotationAngleRad(E.linear()) / std::sqrt(3.0) / sigma_rot);
  }
  IncrementSigmaRatios r;
  r.n = position.size();
  if (r.n == 0) {
    r.position = r.rotation = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.position = ComputeStatistics(std::move(position)).median;
  r.rotation = ComputeStatistics(std::move(rotation)).median;
  return r;
}

}  // namespace pgff::eval
