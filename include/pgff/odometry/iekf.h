// The iterated EKF measurement update of FAST-LIO2 with per-point weights: eq (26) of the paper,
//   x* = argmin_x  sum_i w_i ||r_i(x)||^2_{Omega_i} + ||x [-] x_hat||^2_{P^-1},
// with point-to-plane residuals r_i against the local map. w_i = 1 everywhere is eq (25) (the `uniform`
// baseline); w_i from PGFF (eq 19) rescales each point's information Omega_i -> w_i Omega_i; GNC, when on,
// multiplies its own residual-based weights in every iteration.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "pgff/common/nav_state.h"
#include "pgff/features/degeneracy.h"
#include "pgff/imu/state_layout.h"
#include "pgff/map/local_map.h"
#include "pgff/odometry/gnc.h"
#include "pgff/odometry/params.h"

namespace pgff {

struct IekfResult {
  NavState state;                 ///< posterior
  state::Cov covariance;          ///< posterior P, in the tangent space at `state`
  int iterations = 0;             ///< measurement linearisations performed
  bool converged = false;         ///< every state-change component below convergence_eps
  int num_correspondences = 0;    ///< points with a valid plane in the last iteration
  double condition_number = 0.0;  ///< of the 6x6 pose block of H^T Omega H (last iteration)
  double mean_abs_residual_m = 0.0;
  bool degenerate = false;        ///< too few correspondences to update (prior kept)
  int gnc_guarded_directions = 0;  ///< GNC's information guard: most directions restored in one iteration
};

/// Per-iteration correspondence of one point: residual and Jacobian row.
struct PlaneResidual {
  int point_index = -1;
  double residual_m = 0.0;                  ///< n . p_world + offset
  Eigen::Matrix<double, 1, 6> H_pose;       ///< d r / d [dtheta, dp]
};

class IteratedEkf {
 public:
  IteratedEkf(const IekfParams& params, const GncParams& gnc_params, bool use_gnc);

  /// Updates the prior with the points (IMU frame at the scan end, deskewed). `weights` is empty (all 1)
  /// or index-aligned with points_imu; each w_i >= 0 scales that point's information. information_map
  /// (degeneracy.h), if given, maps every point's Jacobian row h -> h T: H^T Omega H -> T H^T Omega H T.
  IekfResult Update(const NavState& prior, const state::Cov& P_prior, const std::vector<Eigen::Vector3d>& points_imu,
                    const std::vector<double>& weights, const LocalMap& map,
                    const InformationMap* information_map = nullptr) const;

  /// Point-to-plane correspondences at state x (FAST-LIO2's h_share_model): plane from the map's knn
  /// neighbours, gated by |r| < sqrt(range) / max_residual_range_factor.
  std::vector<PlaneResidual> Correspondences(const NavState& x, const std::vector<Eigen::Vector3d>& points_imu,
                                             const LocalMap& map) const;

 private:
  IekfParams params_;
  GncParams gnc_params_;
  bool use_gnc_;
};

}  // namespace pgff
