// Platform errors of a LiDAR-IMU rig (issue 19), drawn once per run: the LiDAR's clock offset against the
// IMU's and the error of the extrinsic calibration. The simulator makes the data with the TRUE timing and
// extrinsic; what the estimator is given (the manifest's T_imu_lidar, the scan stamps) carries the NOMINAL
// values, as with a real rig whose calibration is a few tenths of a degree and a few ms off.
#pragma once

#include <Eigen/Geometry>

#include "pgff/common/params.h"
#include "pgff/common/rng.h"

namespace pgff::sim {

/// Sizes are drawn uniformly between min and max (a magnitude, with a random sign or direction).
struct PlatformErrorParams {
  bool time_offset = true;           ///< LiDAR stamps off against the IMU clock
  double time_offset_min_s = 0.001;  ///< |offset|: a few ms (unsynchronised clocks, driver latency)
  double time_offset_max_s = 0.005;
  bool extrinsic_error = true;              ///< true T_imu_lidar differs from the nominal one
  double extrinsic_rotation_min_deg = 0.2;  ///< angle about a uniformly random axis
  double extrinsic_rotation_max_deg = 1.0;
  double extrinsic_translation_min_m = 0.01;  ///< length along a uniformly random direction
  double extrinsic_translation_max_m = 0.03;
  // --- timing that varies (issue 20; off by default: measured in docs/RESULTS.md, "Why the simulated
  // routes drift less than real logs"). A LiDAR stamped by its host on packet arrival, or by a clock that
  // is not disciplined, has an offset that drifts and a latency that changes from sweep to sweep. ---
  /// Drift of the LiDAR clock against the IMU's, parts per million (a magnitude, random sign): the offset
  /// grows by clock_drift_ppm * 1e-6 * t. Uncompensated quartz: 10-50 ppm.
  double clock_drift_ppm = 0.0;
  /// Standard deviation of a per-sweep stamp error (host-side latency), s; typical ROS drivers 0.5-2 ms.
  double sweep_stamp_jitter_std_s = 0.0;

  static PlatformErrorParams Off();
  ValidationErrors Validate() const;
};

/// The drawn truth.
struct PlatformErrorTruth {
  /// A LiDAR point stamped t (scan start stamp + its time offset) was measured at IMU-clock time
  /// t + lidar_time_offset_s.
  double lidar_time_offset_s = 0.0;
  /// T_imu_lidar_true = T_imu_lidar_nominal * T_nominal_true (the error in the nominal LiDAR frame).
  Eigen::Isometry3d T_nominal_true = Eigen::Isometry3d::Identity();
  /// Signed clock drift: sweep i's offset is lidar_time_offset_s + clock_drift * t_i + its jitter.
  double clock_drift = 0.0;
  double sweep_stamp_jitter_std_s = 0.0;  ///< as drawn per sweep (SweepTimeOffset)
};

/// The offset of sweep i (nominal start time t_s on the IMU clock): the constant offset, the drift over t_s
/// and a jitter drawn from rng (one Gaussian when the jitter is on, none otherwise).
double SweepTimeOffset(const PlatformErrorTruth& truth, double t_s, Rng& rng);

PlatformErrorTruth DrawPlatformErrors(const PlatformErrorParams& params, Rng& rng);

}  // namespace pgff::sim
