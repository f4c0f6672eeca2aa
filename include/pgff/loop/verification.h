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
#include "pgff/loop/registration_cloud.h"

namespace pgff {

struct VerificationResult {
  bool passed = false;
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
  double fitness = 0.0;        ///< share of query points with a submap point within max_correspondence_m
  double inlier_rmse_m = 0.0;  ///< RMSE of those correspondences
  /// Information of T_match_query for the right perturbation T_match_query * Exp(delta) (lie::BoxplusSE3),
  /// delta = [rho; phi] in the query body frame: GICP's Hessian J^T M J at the solution (GicpInformation).
  lie::Matrix6d information = lie::Matrix6d::Zero();
  /// Mean r^T M r per residual component at the solution, with M from the unit plane covariances: the
  /// residual scale the information was divided by.
  double reduced_chi2 = 0.0;
  std::string reason;  ///< why it was rejected ("fitness 0.12 < 0.3"), empty when passed
};

/// Registers the query keyframe's cached cloud (query body frame) to the submap's (match body frame) from
/// T_match_query_guess: a coarse stage (coarse_correspondence_m, coarse levels) then a fine stage
/// (max_correspondence_m, fine levels) whose fitness and RMSE decide.
VerificationResult VerifyPrepared(const RegistrationCloud& query_query, const RegistrationCloud& submap_match,
                                  const Eigen::Isometry3d& T_match_query_guess,
                                  const LoopVerificationParams& params);

/// VerifyPrepared's fine stage alone, from T_match_query_init: for a transform already within the fine
/// stage's reach (the merge's loop refinement, cross_session.h).
VerificationResult RefinePrepared(const RegistrationCloud& query_query, const RegistrationCloud& submap_match,
                                  const Eigen::Isometry3d& T_match_query_init,
                                  const LoopVerificationParams& params);

/// VerifyPrepared on clouds prepared here (PrepareRegistrationCloud of each point set).
VerificationResult VerifyCandidate(const std::vector<Eigen::Vector3f>& query_points_query,
                                   const std::vector<Eigen::Vector3f>& submap_points_match,
                                   const Eigen::Isometry3d& T_match_query_guess,
                                   const LoopVerificationParams& params);

/// GICP's information of T_match_query (issue 21: the registration's own Hessian, not a fixed sigma):
///   H = sum_i J_i^T M_i J_i,  M_i = (C_q + R C_p R^T)^-1,  r_i = q_i - T Exp(delta) p_i,  J_i = dr_i/ddelta
/// over the correspondences pairs (source index, target index) at the solution, with the unit plane
/// covariances C of the clouds (registration_cloud.h). Their absolute scale is unknown, so H is divided by
/// the reduced chi-square s = sum r^T M r / (3 N) (the residuals calibrate it: a fit with loose residuals
/// is less informative), and multiplied by information_scale, which accounts for correlated residuals
/// (LoopVerificationParams); the rotation block is further scaled by rotation_information_scale (cross
/// terms by its square root, so the result stays SPD). reduced_chi2 (may be null) receives s.
lie::Matrix6d GicpInformation(const std::vector<Eigen::Vector3d>& source_query,
                              const std::vector<Eigen::Matrix3d>& source_covariances,
                              const std::vector<Eigen::Vector3d>& target_match,
                              const std::vector<Eigen::Matrix3d>& target_covariances,
                              const std::vector<Eigen::Vector2i>& pairs, const Eigen::Isometry3d& T_match_query,
                              double information_scale, double* reduced_chi2 = nullptr,
                              double rotation_information_scale = 1.0);

}  // namespace pgff
