// Evidence of eq 21 for a loop hypothesis, from the frames that follow its creation.
//
// The paper gives P(z_t | h_j) = exp(-1/2 r^T Omega r) with r "obtained by projecting current observations
// through the hypothesized loop closure", and a null h_0 of "uniform likelihood". Our decisions:
//  * Projection: under h_j the current body pose in the match keyframe's frame is
//      T_match_cur = T_match_query * T_world_query^-1 * T_world_cur
//    (odometry poses of the query keyframe and of the current frame); the current scan is placed with it
//    into the old region map (the match submap, in the match body frame; built once per hypothesis).
//  * Residual r_i: distance of point i to its nearest map point, point-to-plane (map normal) when that point
//    is within evidence_plane_max_distance_m, point-to-point otherwise. A point with no map point within
//    evidence_outlier_range_m is an outlier (residual = the outlier range) when it lies within
//    evidence_footprint_m (horizontally) of an old keyframe origin: the old scans would have seen that
//    surface, so "nothing there" contradicts the hypothesis (without this, an alias whose differing
//    structures land in the old map's empty space would only ever gain). Farther out it says nothing.
//  * Per-point likelihood: a robust mixture, the inlier term being eq 21 with Omega = 1 / sigma_r^2:
//      L(r; w) = w * HalfNormal(r; sigma_r) + (1 - w) / R,   R = evidence_outlier_range_m.
//    Under h_j the inlier share is w = evidence_inlier_fraction; under the null the same residuals come
//    from a wrong placement and fit only by chance (ground, generic walls): w = evidence_chance_fraction.
//    With chance share 0 this is the plain "uniform outlier level for every point" null.
//    This is the exact likelihood ratio of a joint model in which each hypothesis' residuals are "true
//    fit" under that hypothesis and "chance" under every other one, so P(z|h_k) / P(z|h_0) depends only
//    on h_k's own residuals and the null's log-likelihood can be fixed at 0.
//  * Tempering: the points of one scan share one pose error and are far from independent, so the sum of
//    per-point log ratios is divided by the number of points used and multiplied by evidence_weight (the
//    effective number of independent observations per frame). A point that fits gains about +0.55 nats,
//    an outlier about -1.1 (defaults), so a hypothesis gains only when most covered points fit.
//  * Locality: no evidence (log ratio 0) when the hypothesised pose is farther than
//    evidence_region_radius_m from the match keyframe, or fewer than evidence_min_covered_points points
//    are covered.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "pgff/loop/params.h"

namespace pgff {

/// The old region of a hypothesis: submap points in the match keyframe body frame, with normals and a
/// KD-tree (Open3D, hidden in evidence.cc).
class RegionMap {
 public:
  /// points_match are voxel downsampled at voxel_size_m; normals use neighbours within normal_radius_m.
  /// origins_match: positions of the keyframes the points came from (the footprint), match frame.
  RegionMap(const std::vector<Eigen::Vector3f>& points_match,
            const std::vector<Eigen::Vector3d>& origins_match, double voxel_size_m, double normal_radius_m);
  ~RegionMap();
  RegionMap(const RegionMap&) = delete;
  RegionMap& operator=(const RegionMap&) = delete;

  struct Nearest {
    bool found = false;
    double point_distance_m = 0.0;
    double plane_distance_m = 0.0;  ///< |n . (p - q)|, or the point distance when q has no normal
  };
  /// Nearest map point within max_distance_m of p_match.
  Nearest Query(const Eigen::Vector3d& p_match, double max_distance_m) const;
  std::size_t Size() const;
  /// Whether p_match is within footprint_m (horizontal distance) of one of the origins.
  bool InFootprint(const Eigen::Vector3d& p_match, double footprint_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct EvidenceResult {
  bool applied = false;               ///< false: no evidence this frame (log ratio 0)
  double log_likelihood_ratio = 0.0;  ///< log P(z_t | h_j) - log P(z_t | h_0), tempered
  int num_used = 0;                   ///< subsampled points
  int num_covered = 0;                ///< of those, near a map point or inside the footprint
  int num_inliers = 0;                ///< of those, residual below 2 sigma_r
};

/// Log-likelihood ratio of one hypothesis for one frame (see the header comment). points_cur are in the
/// current body frame; T_match_cur places them in the region map's frame.
EvidenceResult ComputeEvidence(const RegionMap& region, const std::vector<Eigen::Vector3f>& points_cur,
                               const Eigen::Isometry3d& T_match_cur, const HypothesisParams& params);

/// Per-point log L(r; w_true) - log L(r; w_chance) for a covered point with residual r (header comment).
double PointLogLikelihoodRatio(double residual_m, const HypothesisParams& params);

}  // namespace pgff
