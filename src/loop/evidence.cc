#include "pgff/loop/evidence.h"

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pgff {

struct RegionMap::Impl {
  std::shared_ptr<open3d::geometry::PointCloud> cloud;
  open3d::geometry::KDTreeFlann tree;
  std::vector<Eigen::Vector3d> origins;
};

RegionMap::RegionMap(const std::vector<Eigen::Vector3f>& points_match,
                     const std::vector<Eigen::Vector3d>& origins_match, double voxel_size_m,
                     double normal_radius_m)
    : impl_(std::make_unique<Impl>()) {
  impl_->origins = origins_match;
  open3d::geometry::PointCloud raw;
  raw.points_.reserve(points_match.size());
  for (const Eigen::Vector3f& p : points_match) raw.points_.push_back(p.cast<double>());
  impl_->cloud = raw.VoxelDownSample(voxel_size_m);
  if (impl_->cloud->points_.size() >= 3) {
    impl_->cloud->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(normal_radius_m, 20));
  }
  impl_->tree.SetGeometry(*impl_->cloud);
}

RegionMap::~RegionMap() = default;

std::size_t RegionMap::Size() const {
  return impl_->cloud->points_.size();
}

bool RegionMap::InFootprint(const Eigen::Vector3d& p_match, double footprint_m) const {
  for (const Eigen::Vector3d& o : impl_->origins) {
    if ((o.head<2>() - p_match.head<2>()).squaredNorm() <= footprint_m * footprint_m) return true;
  }
  return false;
}

RegionMap::Nearest RegionMap::Query(const Eigen::Vector3d& p_match, double max_distance_m) const {
  Nearest out;
  if (impl_->cloud->points_.empty()) return out;
  thread_local std::vector<int> index(1);  // reused: one query per evidence point
  thread_local std::vector<double> distance2(1);
  if (impl_->tree.SearchKNN(p_match, 1, index, distance2) < 1) return out;
  out.point_distance_m = std::sqrt(distance2[0]);
  if (out.point_distance_m > max_distance_m) return out;
  out.found = true;
  out.plane_distance_m = out.point_distance_m;
  if (impl_->cloud->HasNormals()) {
    const Eigen::Vector3d& n = impl_->cloud->normals_[index[0]];
    if (n.squaredNorm() > 0.25)
      out.plane_distance_m = std::abs(n.dot(p_match - impl_->cloud->points_[index[0]]));
  }
  return out;
}

double PointLogLikelihoodRatio(double residual_m, const HypothesisParams& params) {
  // Both models compare a half-normal on the residual (eq 21, Omega = 1 / sigma^2) with a uniform on
  // [0, R]; the mixture keeps an outlier share under h_j and a chance-inlier share under h_0.
  const double sigma = params.evidence_sigma_m;
  const double z = std::min(residual_m, params.evidence_outlier_range_m) / sigma;
  const double log_half_normal = 0.5 * std::log(2.0 / std::numbers::pi) - std::log(sigma) - 0.5 * z * z;
  const double log_uniform = -std::log(params.evidence_outlier_range_m);
  if (params.evidence_model == EvidenceModel::kPaper) return log_half_normal - log_uniform;
  const double half_normal = std::exp(log_half_normal), uniform = std::exp(log_uniform);
  const double w_true = params.evidence_inlier_fraction;
  const double w_chance = params.evidence_chance_fraction;
  return std::log(w_true * half_normal + (1.0 - w_true) * uniform) -
         std::log(w_chance * half_normal + (1.0 - w_chance) * uniform);
}

EvidenceResult ComputeEvidence(const RegionMap& region, const std::vector<Eigen::Vector3f>& points_cur,
                               const Eigen::Isometry3d& T_match_cur, const HypothesisParams& params) {
  EvidenceResult out;
  if (T_match_cur.translation().norm() > params.evidence_region_radius_m || points_cur.empty()) return out;
  const std::size_t stride = std::max<std::size_t>(1, points_cur.size() / params.evidence_points);
  double sum = 0.0;
  for (std::size_t i = 0; i < points_cur.size() && out.num_used < params.evidence_points; i += stride) {
    ++out.num_used;
    const Eigen::Vector3d p_match = T_match_cur * points_cur[i].cast<double>();
    const RegionMap::Nearest nearest = region.Query(p_match, params.evidence_outlier_range_m);
    double residual = params.evidence_outlier_range_m;  // seen-empty space of the old map: an outlier
    if (nearest.found) {
      residual = nearest.point_distance_m <= params.evidence_plane_max_distance_m ? nearest.plane_distance_m
                                                                                  : nearest.point_distance_m;
    } else if (!region.InFootprint(p_match, params.evidence_footprint_m)) {
      continue;  // beyond what the old scans covered: says nothing
    }
    ++out.num_covered;
    if (residual < 2.0 * params.evidence_sigma_m) ++out.num_inliers;
    sum += PointLogLikelihoodRatio(residual, params);
  }
  if (out.num_covered < params.evidence_min_covered_points) return out;
  out.applied = true;
  out.log_likelihood_ratio = params.evidence_weight * sum / out.num_used;
  return out;
}

}  // namespace pgff
