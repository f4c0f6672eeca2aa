// Normalised estimation error squared of a filter's 6-DoF pose (issue 4: ideal 6, the dimension).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/common/trajectory.h"

namespace pgff::eval {

using PoseCovariance6 = Eigen::Matrix<double, 6, 6>;  ///< [dtheta (body), dp (world)], rad and m

struct NeesResult {
  double mean = 0.0;
  double median = 0.0;
  std::size_t n = 0;        ///< poses used
  std::size_t skipped = 0;  ///< poses whose covariance is not positive definite
};

/// NEES of index-aligned poses (est[i] belongs to ref[i], covariances[i] to est[i]):
/// e = [Log(R_ref^T R_est); p_est - p_ref], NEES = e^T P^-1 e, with the estimate first anchored to the
/// reference at pose 0 by a filter's gauge: a rotation about the world z axis (gravity) and a translation.
/// A gravity-aligned filter that starts at yaw 0 and the origin knows its pose relative to that start, so
/// its covariance is to be compared with the error from the same anchor, not after a least-squares
/// alignment of the whole trajectory (which moves the start, where the covariance is tiny).
/// Empty input or no usable pose: n = 0 and mean = median = NaN.
NeesResult ComputeAnchoredPoseNees(const Trajectory& ref, const Trajectory& est,
                                   const std::vector<PoseCovariance6>& covariances);

/// The errors behind ComputeAnchoredPoseNees: e_k = [Log(R_ref^T R_align R_est); R_align p_est + t_align -
/// p_ref] for every pose, and the anchor rotation R_align (about world z) that AnchorCovariance() applies.
struct AnchoredPoseErrors {
  std::vector<Eigen::Matrix<double, 6, 1>> errors;
  Eigen::Matrix3d R_align = Eigen::Matrix3d::Identity();
};
AnchoredPoseErrors ComputeAnchoredPoseErrors(const Trajectory& ref, const Trajectory& est);

/// A covariance of the estimate, [dtheta body; dp world], in the anchored world: the position block turns.
PoseCovariance6 AnchorCovariance(const PoseCovariance6& P, const Eigen::Matrix3d& R_align);

struct IncrementSigmaRatios {
  double position = 0.0;  ///< median over frames of position error per axis / sigma_pos
  double rotation = 0.0;  ///< median over frames of rotation error per axis / sigma_rot
  std::size_t n = 0;      ///< frame pairs used
};

/// How well a filter's covariance describes its frame-to-frame error, which the anchored NEES cannot show
/// once the filter drifts with its own map: for consecutive index-aligned poses k-1, k, the increment
/// error E = (T_ref,k-1^-1 T_ref,k)^-1 (T_est,k-1^-1 T_est,k); its position error per axis |t_E| / sqrt 3
/// over sigma_pos = sqrt(tr P_pp / 3) of pose k, and its rotation angle per axis angle(E) / sqrt 3 over
/// sigma_rot = sqrt(tr P_rr / 3). If each increment error were N(0, P_k) the medians would be about 0.89
/// (the median of a chi with 3 degrees of freedom over sqrt 3); far above 1 is overconfident. Pairs whose
/// sigma is not positive are skipped. Fewer than 2 poses: n = 0 and NaN medians.
IncrementSigmaRatios ComputeIncrementSigmaRatios(const Trajectory& ref, const Trajectory& est,
                                                 const std::vector<PoseCovariance6>& covariances);

}  // namespace pgff::eval
