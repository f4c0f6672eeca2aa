// Forward propagation of the state and covariance through the IMU samples between two instants
// (FAST-LIO2 `ImuProcess::UndistortPcl`, forward part), keeping the intermediate IMU poses that the
// backward-propagation deskew needs.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "pgff/common/imu.h"
#include "pgff/common/nav_state.h"
#include "pgff/imu/params.h"
#include "pgff/imu/propagation_step.h"
#include "pgff/imu/state_layout.h"

namespace pgff {

/// The IMU state at stamp_ns and the motion held until the next entry (FAST-LIO2's IMU pose list). Unlike
/// FAST-LIO2, whose entry k carries the input of the interval ENDING at k, the input here is that of the
/// interval STARTING at the entry, so PoseAt needs only one entry.
struct ImuPoseSample {
  TimeNs stamp_ns = 0;
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_world_mps2 = Eigen::Vector3d::Zero();   ///< a_w of the step (gravity removed)
  Eigen::Vector3d omega_imu_rad_s = Eigen::Vector3d::Zero();  ///< bias-corrected rate of the step
};

/// T_world_imu at t from one entry, constant rate and acceleration (FAST-LIO2 backward propagation):
/// R = R_k Exp(w tau), p = p_k + v_k tau + 1/2 a_w tau^2, tau = t - stamp_k (may be negative).
Eigen::Isometry3d PoseAt(const ImuPoseSample& pose, TimeNs t_ns);

struct PropagationResult {
  NavState state;                     ///< at t_end
  state::Cov P = state::Cov::Zero();  ///< at t_end
  /// One entry at the start stamp, one at every sample stamp strictly inside (start, t_end), one at t_end
  /// (carrying the last step's motion, used to extrapolate past t_end).
  std::vector<ImuPoseSample> poses;
  int samples_used = 0;         ///< distinct samples read (including the bracketing ones)
  int duplicates_skipped = 0;   ///< samples with the stamp of the sample before them
  int gaps = 0;                 ///< intervals without samples longer than params.max_gap_s
  double longest_gap_s = 0.0;   ///< longest interval without samples (whether counted or not)
  double extrapolated_s = 0.0;  ///< time of [start, t_end] before the first or after the last sample
};

/// Integrates start (at start.stamp_ns) and P to t_end_ns with the model of propagation_step.h.
/// t_end_ns >= start.stamp_ns is checked (aborts): the caller rejects scans stamped before the previous one.
///
/// samples: ordered by stamp (an older stamp than its predecessor throws pgff::InputError naming both
/// indices and stamps; the whole vector is checked, so pass a window, not the whole log). The samples read
/// are those from the last one at or before start.stamp_ns to the first one at or after t_end_ns; the
/// caller keeps the last sample of the previous window for that (as FAST-LIO2 keeps the previous scan's
/// last IMU). The input is the measured signal linearly interpolated between samples, so the steps are
/// [start, s_1], [s_1, s_2], ..., [s_n, t_end] and each uses the mid-point of the interpolated input at
/// its two ends (FAST-LIO2's mid-point rule; FAST-LIO2 uses the raw head sample for the first step).
/// Where no sample brackets an end, the nearest sample is held (counted in extrapolated_s and, beyond
/// max_gap_s, as a gap). Duplicated stamps: the first sample is kept. Rate changes need nothing special.
/// Every accelerometer sample is multiplied by params.accel_scale (see WithInitialisedAccelScale).
/// Throws pgff::InputError when samples is empty.
PropagationResult Propagate(const NavState& start, const state::Cov& P, const ImuSamples& samples,
                            TimeNs t_end_ns, const ImuParams& params);

}  // namespace pgff
