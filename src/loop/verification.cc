#include "pgff/loop/verification.h"

#include <fmt/format.h>
#include <omp.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/GeneralizedICP.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <algorithm>
#include <memory>

namespace pgff {

namespace reg = open3d::pipelines::registration;
using open3d::geometry::PointCloud;

namespace {

// Open3D's registration collects correspondences from its OpenMP threads in whatever order the threads
// finish (a critical section), and sums over them in that order: two identical runs gave loop poses that
// differ in the 12th digit, which the pose graph carries into the corrected trajectory. Verification
// therefore runs Open3D on one OpenMP thread (determinism, DESIGN.md 1.4); the thread count is restored
// afterwards. Measured cost: see bench_loop BM_VerifyCandidate.
class SingleOpenMpThread {
 public:
  SingleOpenMpThread() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleOpenMpThread() { omp_set_num_threads(previous_); }
  SingleOpenMpThread(const SingleOpenMpThread&) = delete;
  SingleOpenMpThread& operator=(const SingleOpenMpThread&) = delete;

 private:
  int previous_;
};

std::shared_ptr<PointCloud> ToCloud(const std::vector<Eigen::Vector3f>& points, double voxel_m) {
  PointCloud cloud;
  cloud.points_.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud.points_.push_back(p.cast<double>());
  return cloud.VoxelDownSample(voxel_m);
}

void PrepareForMethod(PointCloud& cloud, const LoopVerificationParams& params) {
  // Normals for both methods: GICP then builds its plane covariances R diag(eps, 1, 1) R^T from them, which
  // stay well conditioned (raw neighbourhood covariances of planar patches are near singular and make
  // Open3D's matrix square root in the GICP step fail).
  cloud.EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(params.normal_radius_m, 20));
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

lie::Matrix6d InformationFromOpen3d(const lie::Matrix6d& information_open3d,
                                    const Eigen::Isometry3d& T_match_query) {
  // Reorder [phi; rho] -> [rho; phi]; for small delta the left perturbation's rho is the translation that
  // Open3D's rows (omega x p + t) use.
  Eigen::PermutationMatrix<6> swap;
  swap.indices() << 3, 4, 5, 0, 1, 2;
  const lie::Matrix6d left = swap.transpose() * information_open3d * swap;
  // Exp(delta_left) T = T Exp(delta_right) with delta_left = Ad(T) delta_right.
  const lie::Matrix6d adjoint = lie::Adjoint(T_match_query);
  return adjoint.transpose() * left * adjoint;
}

VerificationResult VerifyCandidate(const std::vector<Eigen::Vector3f>& query_points_query,
                                   const std::vector<Eigen::Vector3f>& submap_points_match,
                                   const Eigen::Isometry3d& T_match_query_guess,
                                   const LoopVerificationParams& params) {
  const SingleOpenMpThread one_thread;
  VerificationResult out;
  out.T_match_query = T_match_query_guess;
  const auto source = ToCloud(query_points_query, params.voxel_size_m);
  const auto target = ToCloud(submap_points_match, params.voxel_size_m);
  if (source->points_.size() < 10 || target->points_.size() < 10) {
    out.reason =
        fmt::format("too few points (query {} / submap {})", source->points_.size(), target->points_.size());
    return out;
  }
  // The coarse stage runs on clouds twice as sparse: its wide correspondence radius makes every search slow.
  const auto coarse_source = source->VoxelDownSample(2.0 * params.voxel_size_m);
  const auto coarse_target = target->VoxelDownSample(2.0 * params.voxel_size_m);
  for (PointCloud* cloud : {source.get(), target.get(), coarse_source.get(), coarse_target.get()}) {
    PrepareForMethod(*cloud, params);
  }
  // A third of the iterations suffices to bring the coarse stage within the fine stage's reach.
  const reg::RegistrationResult coarse =
      Register(*coarse_source, *coarse_target, params.coarse_correspondence_m, T_match_query_guess.matrix(),
               std::max(5, params.max_iterations / 3), params);
  const reg::RegistrationResult fine = Register(*source, *target, params.max_correspondence_m,
                                                coarse.transformation_, params.max_iterations, params);
  out.T_match_query.matrix() = fine.transformation_;
  out.T_match_query.linear() =
      Eigen::Quaterniond(out.T_match_query.rotation()).normalized().toRotationMatrix();
  out.fitness = fine.fitness_;
  out.inlier_rmse_m = fine.inlier_rmse_;
  out.reason = RejectionReason(fine, params);
  out.passed = out.reason.empty();
  if (out.passed) {
    const lie::Matrix6d info = reg::GetInformationMatrixFromPointClouds(
        *source, *target, params.max_correspondence_m, fine.transformation_);
    out.information = InformationFromOpen3d(info, out.T_match_query);
  }
  return out;
}

}  // namespace pgff
