// Geometric verification of a Scan Context candidate (section 3.4.1): the query keyframe's scan is
// registered to the candidate's local submap with Open3D (GICP or point-to-plane ICP), starting from the
// Scan Context yaw, giving T_rel = T_match_query and a fitness. Open3D stays inside verification.cc.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pgff/lie/se3.h"
#include "pgff/loop/params.h"

namespace pgff {

struct VerificationResult {
  bool passed = false;
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
  double fitness = 0.0;        ///< share of query points with a submap point within max_correspondence_m
  double inlier_rmse_m = 0.0;  ///< RMSE of those correspondences
  /// Information of T_match_query for the right perturbation T_match_query * Exp(delta) (lie::BoxplusSE3),
  /// delta = [rho; phi] in the query body frame. Open3D's GetInformationMatrixFromPointClouds (order
  /// [phi; rho], left perturbation in the match frame) converted with the adjoint; unit weight per
  /// correspondence (1 / m^2), so scale it to the residual noise you believe.
  lie::Matrix6d information = lie::Matrix6d::Zero();
  std::string reason;  ///< why it was rejected ("fitness 0.12 < 0.3"), empty when passed
};

/// Registers query_points_query (query keyframe body frame) to submap_points_match (match keyframe body
/// frame) from T_match_query_guess: a coarse stage (coarse_correspondence_m) then a fine stage
/// (max_correspondence_m) whose fitness and RMSE decide. Both clouds are voxel downsampled first.
VerificationResult VerifyCandidate(const std::vector<Eigen::Vector3f>& query_points_query,
                                   const std::vector<Eigen::Vector3f>& submap_points_match,
                                   const Eigen::Isometry3d& T_match_query_guess,
                                   const LoopVerificationParams& params);

/// Open3D's information order [phi; rho] with left perturbation in the match frame, to ours (see above).
lie::Matrix6d InformationFromOpen3d(const lie::Matrix6d& information_open3d,
                                    const Eigen::Isometry3d& T_match_query);

}  // namespace pgff
