// LiDAR-only mode (DESIGN.md section 3, issue 10): a constant-velocity motion model takes the place of the
// IMU propagation. It predicts the body pose at the scan end from the last two posteriors (the body twist
// of the last frame held constant, as KISS-ICP does), propagates the pose covariance with process noise,
// and gives the in-sweep poses that the backward-propagation deskew needs.
//
// The filter state in this mode is the pose alone: the velocity and bias blocks of the 15-dim error state
// (imu/state_layout.h) are carried with zero cross-covariance and a fixed variance, and no measurement
// touches them (H has pose columns only), so the IEKF update is exactly the 6-dim pose update. Velocity is
// not a state; it is the finite difference of the posteriors (documented departure from a full
// constant-velocity Kalman filter: the twist's uncertainty is folded into the process noise).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "pgff/common/nav_state.h"
#include "pgff/common/params.h"
#include "pgff/common/time.h"
#include "pgff/imu/propagation.h"
#include "pgff/imu/state_layout.h"

namespace pgff {

struct MotionModelParams {
  /// Process noise of the constant-velocity prediction: random walk of the pose away from constant
  /// velocity, per sqrt(second). 0.1 m/sqrt(s) is ~3 cm per 10 Hz frame, a car's 3 m/s^2 braking over
  /// 0.1 s gives 1.5 cm; 0.05 rad/sqrt(s) is ~0.9 deg per frame.
  double sigma_position_m_per_sqrt_s = 0.1;
  double sigma_rotation_rad_per_sqrt_s = 0.05;
  /// Uncertainty of the first twist (no motion known yet): the second frame may move this much.
  double initial_sigma_position_m = 1.0;
  double initial_sigma_rotation_rad = 0.1;
  /// Gravity assumed along -z of the first body frame (only for the NavState; nothing estimates it).
  double gravity_mps2 = 9.81;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("sigma_position_m_per_sqrt_s", sigma_position_m_per_sqrt_s, "m/sqrt(s)",
      "LiDAR-only: position random walk of the constant-velocity prediction");
    v("sigma_rotation_rad_per_sqrt_s", sigma_rotation_rad_per_sqrt_s, "rad/sqrt(s)",
      "LiDAR-only: rotation random walk of the constant-velocity prediction");
    v("initial_sigma_position_m", initial_sigma_position_m, "m", "LiDAR-only: first-motion position std");
    v("initial_sigma_rotation_rad", initial_sigma_rotation_rad, "rad",
      "LiDAR-only: first-motion rotation std");
    v("gravity_mps2", gravity_mps2, "m/s^2", "LiDAR-only: nominal gravity (not estimated)");
  }
};

struct MotionPrediction {
  NavState state;                     ///< predicted pose at the scan end (velocity = the twist's)
  state::Cov P = state::Cov::Zero();  ///< pose block propagated; the other blocks inert
  std::vector<ImuPoseSample> poses;   ///< T_world_body over the sweep, for DeskewToScanEnd
};

class ConstantVelocityModel {
 public:
  explicit ConstantVelocityModel(const MotionModelParams& params);

  /// The first frame: the body frame at its scan end is the world frame.
  NavState Start(TimeNs stamp_ns, state::Cov& P) const;

  /// Prediction from the posterior (x, P) at x.stamp_ns to scan_end_ns; sweep_start_ns bounds the deskew
  /// poses. T_pred = T_x Exp(xi dt / dt_last) with xi the last frame's body twist (zero before one is known).
  MotionPrediction Predict(const NavState& x, const state::Cov& P, TimeNs sweep_start_ns,
                           TimeNs scan_end_ns) const;

  /// Records the posterior of the frame just updated; the twist from the previous posterior to it is the
  /// next frame's motion.
  void Correct(const NavState& posterior);

  bool has_twist() const { return twist_per_s_.has_value(); }

 private:
  MotionModelParams params_;
  std::optional<NavState> last_;
  std::optional<Eigen::Matrix<double, 6, 1>> twist_per_s_;  ///< [rho; phi] per second, body frame
};

/// Variance given to the inert velocity and bias blocks (any positive value: they never couple).
inline constexpr double kInertBlockVariance = 1.0;

}  // namespace pgff
