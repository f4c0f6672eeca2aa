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
//  * Per-point likelihood (evidence_model). Both compare eq 21's Gaussian (Omega = 1 / sigma_r^2, as a
//    half-normal density on the residual's magnitude) with the null's uniform density 1 / R on [0, R],
//    R = evidence_outlier_range_m:
//      paper:   log HalfNormal(r; sigma_r) - log(1 / R), the literal eq 21 against a uniform h_0. One point
//               at the outlier range costs (R / sigma_r)^2 / 2 nats (312 at the defaults), so a true
//               hypothesis with a few per cent of points on changed or unseen surfaces loses to h_0.
//      mixture: L(r; w) = w * HalfNormal(r; sigma_r) + (1 - w) / R, with w = evidence_inlier_fraction under
//               h_j and w = evidence_chance_fraction under h_0 (a wrong placement fits ground and generic
//               walls by chance). This departs from the paper: the robust mixture, and a null that fits
//               by chance instead of a flat uniform, are what let the ratio depend on how well the scan
//               fits rather than on its worst points. It is the exact likelihood ratio of a joint model in
//               which each hypothesis' residuals are "true fit" under that hypothesis and "chance" under
//               every other one, so P(z|h_k) / P(z|h_0) depends only on h_k's own residuals and the
//               null's log-likelihood can be fixed at 0.
//    Calibration (params.h): sigma_r and both shares are maximum-likelihood fits to the residuals of true
//    and false hypotheses on training runs, labelled against ground truth.
//  * What the residuals cannot tell apart (measured, campus seeds 1-3, gate off): hypotheses that place
//    the robot one block of the identical-block grid away (0 deg, 43.5 m) have the residual distribution of
//    the true loop (86-87 % inliers for both, the same share of seen-empty footprint points), frame after
//    frame, because the scenery past the block repeats too: +0.044 nats per point on average against
//    +0.062 for true hypotheses, with a frame-to-frame spread of 0.07-0.08. Hypotheses rotated by 90 or
//    180 deg fit worse and lose (-0.23 and -0.07). Only the odometry separates the one-block aliases:
//    HypothesisParams::prior_odometry_drift_fraction.
//  * Tempering: the points of one scan share one pose error and are far from independent, so the sum of
//    per-point log ratios is divided by the number of points used and multiplied by evidence_weight (the
//    effective number of independent observations per frame, measured: params.h). At the defaults a
//    point that fits gains about +0.20 nats and an outlier loses about -0.84, so a hypothesis gains only
//    when more than about 80 % of its covered points fit.
//  * Neutral frames: points farther than R from the old map and outside the footprint add 0, and a frame
//    with fewer than evidence_min_covered_points covered points gives exactly 0: a frame that sees nothing
//    of the old region neither confirms nor penalises.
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
