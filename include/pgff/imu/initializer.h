// Static initialisation (FAST-LIO2 `ImuProcess::IMU_init`): from a window of IMU samples taken at rest,
// the gravity direction (roll, pitch), the gyro bias and the initial covariance. Unlike FAST-LIO2, whose
// world is the IMU frame at start and which estimates g on S^2, the world here is gravity-aligned (z up,
// yaw 0 at start, origin at the IMU) and g is fixed (nav_state.h).
#pragma once

#include <Eigen/Core>
#include <string>

#include "pgff/common/imu.h"
#include "pgff/common/nav_state.h"
#include "pgff/imu/params.h"
#include "pgff/imu/state_layout.h"

namespace pgff {

struct StaticInitReport {
  std::size_t samples_used = 0;
  double window_s = 0.0;              ///< last stamp - first stamp
  double mean_accel_norm_mps2 = 0.0;  ///< |mean accel| after params.accel_scale, before the gravity scale
  Eigen::Vector3d accel_std_mps2 = Eigen::Vector3d::Zero();  ///< per-axis sample std
  Eigen::Vector3d gyro_std_rad_s = Eigen::Vector3d::Zero();  ///< per-axis sample std (the gyro noise seen)
  /// gyro_std * sqrt(mean sample period): the white-noise density seen, rad/s/sqrt(Hz), to compare with
  /// params.gyro_noise_density.
  Eigen::Vector3d gyro_noise_density_seen = Eigen::Vector3d::Zero();
  double accel_scale = 1.0;  ///< scale to apply to raw accel samples from now on
  std::string failure;       ///< empty on success
};

struct StaticInitResult {
  bool ok = false;
  NavState state;  ///< at the last sample's stamp
  state::Cov P = state::Cov::Identity();
  StaticInitReport report;
};

/// Collects samples until they span params.init_duration_s (and at least kMinSamples), then initialises:
///   up_imu = mean(accel) / |mean(accel)| = R_world_imu^T e_z at rest (accel = R^T (a - g) + b_a, b_a := 0)
///   roll = atan2(up_y, up_z), pitch = atan2(-up_x, sqrt(up_y^2 + up_z^2)), yaw = 0
///   gyro bias = mean(gyro), accel bias = 0, p = v = 0, |g| = params.gravity_mps2.
/// Initial covariance (stds; blocks independent):
///   rotation: world-frame roll/pitch sigma_tilt = sqrt(sigma_ba^2 + var(accel) / N) / g (an accel bias is
///     indistinguishable from a tilt at rest), yaw init_yaw_std_rad; mapped to the body-frame perturbation
///     as R^T diag(sigma_tilt^2, sigma_tilt^2, sigma_yaw^2) R;
///   position init_position_std_m, velocity init_velocity_std_mps;
///   gyro bias: var(gyro) / N + gyro_bias_random_walk^2 * window (noise of the mean, drift in the window);
///   accel bias: sigma_ba = init_accel_bias_std_mps2.
/// A window whose per-axis accel or gyro std exceeds init_max_accel_std_mps2 / init_max_gyro_std_rad_s
/// fails with "moving during initialisation: ..."; the caller Resets and tries the next window.
class StaticInitializer {
 public:
  static constexpr std::size_t kMinSamples = 10;  ///< FAST-LIO2's MAX_INI_COUNT

  explicit StaticInitializer(const ImuParams& params) : params_(params) {}

  /// Adds a sample. A stamp older than the previous one throws pgff::InputError naming both; a repeated
  /// stamp is ignored.
  void Add(const ImuSample& sample);
  bool WindowComplete() const;
  /// Requires WindowComplete() (checked).
  StaticInitResult Initialize() const;
  void Reset() { samples_.clear(); }
  std::size_t NumSamples() const { return samples_.size(); }

 private:
  ImuParams params_;
  ImuSamples samples_;
};

/// params with accel_scale replaced by the initialiser's (which includes the gravity scale when
/// params.accel_scale_from_gravity): what Propagate must be given after this initialisation.
ImuParams WithInitialisedAccelScale(ImuParams params, const StaticInitReport& report);

}  // namespace pgff
