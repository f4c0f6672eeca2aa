#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/common/time.h"

namespace pgff {

/// One IMU measurement in the IMU (body) frame.
struct ImuSample {
  TimeNs stamp_ns = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();    ///< angular velocity omega_imu, rad/s
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();    ///< specific force f_imu, m/s^2
};

using ImuSamples = std::vector<ImuSample>;

}  // namespace pgff
