// Particle consensus, paper section 3.3 (eqs 11-17, Algorithm 1 lines 9-26): particles sampled around
// the IMU-predicted pose with the PRIOR covariance vote, per point, on whether the point finds a plane of
// the local map within tau_c; C_i is the particle-weighted share of votes, in [0, 1].
//
// Decisions the paper leaves open (DESIGN.md section 6), each a parameter in ConsensusParams:
// - C_i = sum_m omega_m c_i^m without the 1/M of eq 13 (Algorithm 1 line 19), so C_i is in [0, 1].
// - d(T p, M): O(1) per particle and point: distance to the plane of the map voxel containing T p (its
//   mean and smallest-eigenvalue normal, LocalMap::PlaneAt); if that voxel is empty, its face neighbours
//   nearer than tau_c are tried, nearest first. No plane = no correspondence.
// - Eq 14 sums squared distances over the particle's inliers only, which would reward a particle for
//   losing correspondences. Each evaluated point is charged min(d, tau_c)^2 instead (a truncated quadratic;
//   equal to eq 14 up to a constant when every particle has the same inliers), and the sum is divided by
//   the number of evaluated points (a tempered likelihood, as the paper's beta tempers C): with thousands
//   of points the untempered weights collapse onto one particle in every frame.
// - Persistence (Algorithm 1 line 11 samples every frame, eq 17 resamples): particles are drawn afresh from
//   N(prior, Sigma) each frame; when N_eff < gamma M, the set is resampled (systematic) and jittered with
//   eta Sigma (eq 17) and the votes are evaluated once more with it, within the same frame. Nothing
//   carries across frames but the random stream: the prior already holds what the last update learnt.
// - Adaptive M = m_min + floor(kappa tr(Sigma_pose)), at most m_max; kappa in 1/(rad^2 or m^2).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/common/nav_state.h"
#include "pgff/common/rng.h"
#include "pgff/features/params.h"
#include "pgff/map/local_map.h"

namespace pgff {

using PoseCovariance = Eigen::Matrix<double, 6, 6>;  ///< [dtheta (body), dp (world)] as the state's pose block

struct ConsensusResult {
  std::vector<double> consensus;   ///< C_i for evaluated points, NaN for the others
  int num_particles = 0;           ///< M used
  double n_eff = 0.0;              ///< eq 16, of the first particle set
  double n_eff_after = 0.0;        ///< of the resampled set (= n_eff when not resampled)
  double max_weight = 0.0;         ///< largest normalised particle weight (of the final set)
  bool resampled = false;
  std::size_t evaluated = 0;
  std::size_t settled = 0;  ///< evaluated points voted on once, for every particle (settle_votes)
};

class ParticleConsensus {
 public:
  ParticleConsensus(const ConsensusParams& params, std::uint64_t seed);

  /// Votes of the points marked in `evaluate` (lazy evaluation) for this frame's particles.
  ConsensusResult Evaluate(const std::vector<Eigen::Vector3d>& points_imu, const std::vector<bool>& evaluate,
                           const NavState& prior, const PoseCovariance& Sigma_pose, const LocalMap& map);

  /// M for a prior pose covariance (sec 3.6.2), or the fixed count without coupling.
  int ParticleCount(const PoseCovariance& Sigma_pose) const;

  /// Point-to-plane distance of p to the map as the particles see it: the plane of the voxel holding p,
  /// else of the nearest face neighbour within max_m; +inf when no plane is found.
  static double DistanceToMap(const Eigen::Vector3d& p_world, const LocalMap& map, double max_m);

 private:
  ConsensusParams params_;
  Rng rng_;
};

}  // namespace pgff
