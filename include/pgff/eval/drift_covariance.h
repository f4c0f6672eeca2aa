// The world-frame uncertainty of an odometry that drifts with its own map (issue 4, paper eq 29).
//
// A map-relative filter (FAST-LIO2 and ours) reports P, the covariance of its pose against its local map,
// and treats that map as exact. The map was built from the filter's own earlier poses, so it carries their
// error, and the error of the pose in the world is the map's drift plus the error against the map. P alone
// therefore cannot be compared with the error against the ground truth from the start (the anchored NEES
// grows without bound: 10^4 - 10^7 on our 60 - 120 s sequences). Two sources of map error are modelled.
//
// 1. The map frame's initial tilt. The first scan is put into the map at the initialised pose, whose roll and
//    pitch come from the accelerometer at rest and are uncertain by about b_a / g (0.3 deg for a 0.05 m/s^2
//    bias, imu/initializer.cc). Every later pose is registered against that map and inherits the tilt,
//    which then moves positions by (tilt x distance from the start): on our walks this is most of the error
//    against the ground truth (up to 0.65 deg of roll or pitch and 0.33 m of height after 70 - 80 m, with x
//    and y within 6 cm). The filter's own
//    covariance of the first pose gives its size: C_0 = its roll/pitch part (the yaw and the position are
//    the anchor's, eval/nees.h), carried rigidly along the trajectory (the recursion below without noise).
// 2. Drift as a random walk in the distance travelled, composed along the estimated trajectory:
//
//   dtheta_k = dR^T dtheta_{k-1} + n_theta,      n_theta ~ N(0, q_rot ds I)   (body frame, rad)
//   dp_k     = dp_{k-1} - R_{k-1} [dp]x dtheta_{k-1} + n_p,   n_p ~ N(0, q_pos ds I)   (world frame, m)
//
// with dR, dp the estimated increment from pose k-1 to k and ds = |dp|. So a heading error turns into a
// growing position error (the lever arm), as odometry drift does. D_k is linear in (q_rot, q_pos), so we
// keep the two unit-rate accumulations and scale them. The world-frame covariance is P_k + C_k + D_k (the
// error against the map and the map's errors taken as independent; at pose 0 P_0 and C_0 are the same tilt,
// counted twice for that one pose, where the filter's P has not yet collapsed onto the map).
//
// q_rot, q_pos are a property of sensor, estimator and environment, like a drift percentage; the paper gives
// none. FitDriftModel() estimates them by maximum likelihood from runs with ground truth (`pgff eval
// drift-fit`), to be applied to other runs (held out); the defaults are that fit on our simulated training
// sequences (see DriftModelParams).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/common/params.h"
#include "pgff/common/trajectory.h"
#include "pgff/eval/nees.h"

namespace pgff::eval {

/// Drift random-walk rates (section `drift_model`). Defaults: the fit of `pgff eval drift-fit` over
/// `uniform` runs of the simulated corridor-s1, open-s1 and mixed-s1 sequences of `pgff bench --suite
/// paper-sim` (HDL-32E, 3DM-GX3-25, walking; docs/RESULTS.md, "Pose NEES"). Fit your own for other sensors
/// and platforms.
struct DriftModelParams {
  double rot_sigma_deg_per_sqrt_m = 0.021;  ///< attitude random walk, deg per sqrt(m) travelled
  double pos_sigma_m_per_sqrt_m = 0.0052;   ///< position random walk, m per sqrt(m) travelled

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("rot_sigma_deg_per_sqrt_m", rot_sigma_deg_per_sqrt_m, "deg/sqrt(m)",
      "odometry drift model (NEES in the world frame): attitude random walk per distance travelled");
    v("pos_sigma_m_per_sqrt_m", pos_sigma_m_per_sqrt_m, "m/sqrt(m)",
      "odometry drift model: position random walk per distance travelled");
  }
};

/// Along est (index-aligned with its poses): initial[k] = C_k, the first pose's tilt covariance carried to
/// pose k; rotation[k] = D_k for q_rot = 1 rad^2/m, q_pos = 0; position[k] = D_k for q_rot = 0, q_pos = 1
/// m^2/m. D_0 = 0. P_first is the filter's covariance of est's first pose.
struct DriftBasis {
  std::vector<PoseCovariance6> initial, rotation, position;
};
DriftBasis AccumulateDriftBasis(const Trajectory& est, const PoseCovariance6& P_first);

/// The roll/pitch part of a pose covariance: its rotation block with the world-z (yaw) component removed,
/// the rest zero. R_world_body is the pose's rotation.
PoseCovariance6 TiltCovariance(const PoseCovariance6& P, const Eigen::Matrix3d& R_world_body);

/// P_k + C_k + D_k for the given rates.
std::vector<PoseCovariance6> WorldCovariances(const std::vector<PoseCovariance6>& filter,
                                              const DriftBasis& basis, const DriftModelParams& rates);
/// The same, with the basis accumulated along est from filter.front() (empty filter: empty result).
std::vector<PoseCovariance6> WorldCovariances(const Trajectory& est,
                                              const std::vector<PoseCovariance6>& filter,
                                              const DriftModelParams& rates);

/// One run for the fit: index-aligned reference, estimate and filter covariances.
struct DriftFitRun {
  Trajectory ref, est;
  std::vector<PoseCovariance6> filter;
};

struct DriftFit {
  DriftModelParams rates;
  double log_likelihood = 0.0;    ///< at the optimum, summed over runs and poses
  std::vector<double> nees_mean;  ///< per run, with the fitted rates
  std::size_t poses = 0;
};

/// Maximum likelihood rates: maximises sum over runs and poses of log N(e_k; 0, P_k + D_k) (e_k the anchored
/// error of eval/nees.h; poses treated as independent, which they are not, so this fixes the scale of D and
/// not a confidence in it). Searched on a log grid of both rates (1e-5 .. 1 deg/sqrt(m), 1e-6 .. 0.1
/// m/sqrt(m)), then refined around the best cell. Throws InputError when no run has two or more poses.
DriftFit FitDriftModel(const std::vector<DriftFitRun>& runs);

}  // namespace pgff::eval
