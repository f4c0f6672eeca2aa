// Synthetic trajectories for the eval tests: analytic, deterministic, no data files.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "pgff/common/trajectory.h"

namespace pgff::eval::synthetic {

/// A rising helix of `n` poses, 0.1 s apart, the body turning with the path and rolling a little:
/// non-planar, so every alignment is determined.
inline Trajectory Helix(std::size_t n, double radius_m = 20.0, double climb_m_per_rad = 0.5) {
  Trajectory trajectory;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.02 * static_cast<double>(i);
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.translation() =
        Eigen::Vector3d(radius_m * std::cos(a), radius_m * std::sin(a), climb_m_per_rad * a);
    T_world_body.linear() = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1 * std::sin(3.0 * a), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
    trajectory.Add(1'000'000'000 + static_cast<TimeNs>(i) * 100'000'000, T_world_body);
  }
  return trajectory;
}

/// The straight line x = step * i, identity orientations, no stamps.
inline Trajectory Line(std::size_t n, double step_m) {
  Trajectory trajectory;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.translation().x() = step_m * static_cast<double>(i);
    trajectory.poses.push_back(T_world_body);
  }
  return trajectory;
}

}  // namespace pgff::eval::synthetic
