// A continuous, twice-differentiable trajectory of the IMU (body) frame in the world frame, from which
// the LiDAR poses (at every point time) and the IMU measurements are derived exactly.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pgff::sim {

/// Kinematics of the body at one instant. World frame is gravity-aligned, z up.
struct BodyKinematics {
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero();   ///< m
  Eigen::Vector3d v_world_body = Eigen::Vector3d::Zero();   ///< m/s
  Eigen::Vector3d a_world_body = Eigen::Vector3d::Zero();   ///< m/s^2 (kinematic, without gravity)
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();     ///< angular velocity in the body frame, rad/s

  Eigen::Isometry3d T_world_body() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R_world_body;
    T.translation() = p_world_body;
    return T;
  }
};

/// Interface of every simulated trajectory (procedural or fitted to a poses file).
class ContinuousTrajectory {
 public:
  virtual ~ContinuousTrajectory() = default;
  /// Valid time range [StartTime(), EndTime()] in seconds from the start of the sequence.
  virtual double StartTime() const = 0;
  virtual double EndTime() const = 0;
  /// Exact kinematics at t (clamped to the valid range). Position C2 and orientation C2 in t.
  virtual BodyKinematics Evaluate(double t_s) const = 0;
};

}  // namespace pgff::sim
