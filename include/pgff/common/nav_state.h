// The filter state of eq (1): x = [R p v b_g b_a] in SO(3) x R^12, in the gravity-aligned world frame.
// Gravity is not a state: it is fixed at static initialisation (magnitude from the IMU preset, direction
// measured) and kept here so a propagation step needs nothing else. This departs from FAST-LIO2, which
// estimates gravity on S^2; the paper's eq (1) has no gravity state.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pgff/common/time.h"

namespace pgff {

struct NavState {
  TimeNs stamp_ns = 0;
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();   ///< metres
  Eigen::Vector3d v_world_imu = Eigen::Vector3d::Zero();   ///< m/s
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();     ///< b_g, rad/s
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();    ///< b_a, m/s^2
  Eigen::Vector3d gravity_world = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s^2

  Eigen::Isometry3d T_world_imu() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R_world_imu;
    T.translation() = p_world_imu;
    return T;
  }
};

}  // namespace pgff
