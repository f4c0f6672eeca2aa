#include "pgff/loop/verification.h"

#include <fmt/format.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/GeneralizedICP.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>

#include "open3d_threads.h"
#include "pgff/lie/so3.h"

namespace pgff {

namespace reg = open3d::pipelines::registration;
using open3d::geometry::PointCloud;

namespace {

/// An Open3D cloud of one level: points and GICP covariances, and for point-to-plane ICP the normals (the
/// covariances' least eigenvector).
PointCloud ToCloud(const RegistrationLevel& level, const LoopVerificationParams& params) {
  PointCloud cloud;
  cloud.points_.reserve(level.Size());
  cloud.covariances_.reserve(level.Size());
  for (std::size_t i = 0; i < level.Size(); ++i) {
    cloud.points_.push_back(level.points[i].cast<double>());
    cloud.covariances_.push_back(level.covariances[i].cast<double>());
  }
  if (params.method == RegistrationMethod::kIcp) {
    for (const Eigen::Matrix3d& C : cloud.covariances_) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
      cloud.normals_.push_back(eig.eigenvectors().col(0));
    }
  }
  return cloud;
}

reg::RegistrationResult Register(const PointCloud& source, const PointCloud& target, double max_distance_m,
                                 const Eigen::Matrix4d& init, int iterations,
                                 const LoopVerificationParams& params) {
  // Stops when fitness and RMSE change by less than 1e-5 between iterations (Open3D's criteria).
  const reg::ICPConvergenceCriteria criteria(1e-5, 1e-5, iterations);
  if (params.method == RegistrationMethod::kGicp) {
    return reg::RegistrationGeneralizedICP(source, target, max_distance_m, init,
                                           reg::TransformationEstimationForGeneralizedICP(), criteria);
  }
  return reg::RegistrationICP(source, target, max_distance_m, init,
                              reg::TransformationEstimationPointToPlane(), criteria);
}

std::string RejectionReason(const reg::RegistrationResult& r, const LoopVerificationParams& params) {
  if (r.correspondence_set_.empty()) return "no correspondences";
  if (r.fitness_ < params.min_fitness)
    return fmt::format("fitness {:.3f} < {}", r.fitness_, params.min_fitness);
  if (r.inlier_rmse_ > params.max_rmse_m) {
    return fmt::format("rmse {:.3f} m > {} m", r.inlier_rmse_, params.max_rmse_m);
  }
  return "";
}

}  // namespace

lie::Matrix6d GicpInformation(const std::vector<Eigen::Vector3d>& source_query,
                              const std::vector<Eigen::Matrix3d>& source_covariances,
                              const std::vector<Eigen::Vector3d>& target_match,
                              const std::vector<Eigen::Matrix3d>& target_covariances,
                              const std::vector<Eigen::Vector2i>& pairs, const Eigen::Isometry3d& T_match_query,
                              double information_scale, double* reduced_chi2,
                              double rotation_information_scale) {
  const Eigen::Matrix3d R = T_match_query.rotation();
  lie::Matrix6d H = lie::Matrix6d::Zero();
  double chi2 = 0.0;
  for (const Eigen::Vector2i& pair : pairs) {
    const Eigen::Vector3d& p = source_query[static_cast<std::size_t>(pair[0])];
    const Eigen::Vector3d& q = target_match[static_cast<std::size_t>(pair[1])];
    const Eigen::Matrix3d M =
        (target_covariances[static_cast<std::size_t>(pair[1])] +
         R * source_covariances[static_cast<std::size_t>(pair[0])] * R.transpose())
            .inverse();
    // r = q - T Exp(delta) p, T Exp(delta) p ~ T p + R rho - R [p]x phi.
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = -R;
    J.rightCols<3>() = R * lie::Hat(p);
    const Eigen::Vector3d r = q - T_match_query * p;
    H += J.transpose() * M * J;
    chi2 += r.dot(M * r);
  }
  const double dof = 3.0 * static_cast<double>(pairs.size());
  const double s = pairs.empty() ? 1.0 : std::max(chi2 / dof, 1e-12);
  if (reduced_chi2 != nullptr) *reduced_chi2 = s;
  // D H D with D = diag(1, sqrt(rotation scale)): the rotation block scaled, the cross terms by its root.
  lie::Vector6d d = lie::Vector6d::Ones();
  d.tail<3>().setConstant(std::sqrt(rotation_information_scale));
  const lie::Matrix6d info = information_scale * d.asDiagonal() * H * d.asDiagonal() / s;
  return 0.5 * (info + info.transpose());
}

namespace {

bool TooFewPoints(const RegistrationCloud& query, const RegistrationCloud& submap, VerificationResult& out) {
  if (query.fine.Size() >= 10 && submap.fine.Size() >= 10) return false;
  out.reason = fmt::format("too few points (query {} / submap {})", query.fine.Size(), submap.fine.Size());
  return true;
}

// The fine stage (fine levels, max_correspondence_m) from T_match_query_init, judged and with its
// information.
VerificationResult FineStage(const RegistrationCloud& query_query, const RegistrationCloud& submap_match,
                             const Eigen::Matrix4d& T_match_query_init,
                             const LoopVerificationParams& params) {
  VerificationResult out;
  const PointCloud source = ToCloud(query_query.fine, params), target = ToCloud(submap_match.fine, params);
  const reg::RegistrationResult fine = Register(source, target, params.max_correspondence_m,
                                                T_match_query_init, params.max_iterations, params);
  out.T_match_query.matrix() = fine.transformation_;
  out.T_match_query.linear() =
      Eigen::Quaterniond(out.T_match_query.rotation()).normalized().toRotationMatrix();
  out.fitness = fine.fitness_;
  out.inlier_rmse_m = fine.inlier_rmse_;
  out.reason = RejectionReason(fine, params);
  out.passed = out.reason.empty();
  if (out.passed) {
    out.information = GicpInformation(source.points_, source.covariances_, target.points_, target.covariances_,
                                      fine.correspondence_set_, out.T_match_query, params.information_scale,
                                      &out.reduced_chi2, params.rotation_information_scale);
  }
  return out;
}

}  // namespace

VerificationResult VerifyPrepared(const RegistrationCloud& query_query, const RegistrationCloud& submap_match,
                                  const Eigen::Isometry3d& T_match_query_guess,
                                  const LoopVerificationParams& params) {
  const loop_internal::SingleOpenMpThread one_thread;
  VerificationResult out;
  out.T_match_query = T_match_query_guess;
  if (TooFewPoints(query_query, submap_match, out)) return out;
  const PointCloud coarse_source = ToCloud(query_query.coarse, params);
  const PointCloud coarse_target = ToCloud(submap_match.coarse, params);
  // A third of the iterations suffices to bring the coarse stage within the fine stage's reach.
  const reg::RegistrationResult coarse =
      Register(coarse_source, coarse_target, params.coarse_correspondence_m, T_match_query_guess.matrix(),
               std::max(5, params.max_iterations / 3), params);
  return FineStage(query_query, submap_match, coarse.transformation_, params);
}

VerificationResult RefinePrepared(const RegistrationCloud& query_query, const RegistrationCloud& submap_match,
                                  const Eigen::Isometry3d& T_match_query_init,
                                  const LoopVerificationParams& params) {
  const loop_internal::SingleOpenMpThread one_thread;
  VerificationResult out;
  out.T_match_query = T_match_query_init;
  if (TooFewPoints(query_query, submap_match, out)) return out;
  return FineStage(query_query, submap_match, T_match_query_init.matrix(), params);
}

VerificationResult VerifyCandidate(const std::vector<Eigen::Vector3f>& query_points_query,
                                   const std::vector<Eigen::Vector3f>& submap_points_match,
                                   const Eigen::Isometry3d& T_match_query_guess,
                                   const LoopVerificationParams& params) {
  return VerifyPrepared(PrepareRegistrationCloud(query_points_query, params),
                        PrepareRegistrationCloud(submap_points_match, params), T_match_query_guess, params);
}

}  // namespace pgff
