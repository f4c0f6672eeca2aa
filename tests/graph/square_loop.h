// A square loop scenario for pose-graph tests: keyframes every step_m along a side_m square (yaw 90 deg
// at each corner), ending where it started, with ground truth and drifted odometry.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "pgff/lie/se3.h"

namespace pgff::test {

struct SquareLoop {
  std::vector<Eigen::Isometry3d> truth;           ///< T_world_body per keyframe
  std::vector<Eigen::Isometry3d> odometry;        ///< integrated drifted relative motions
  std::vector<Eigen::Isometry3d> odometry_steps;  ///< T_k_k+1 measured
};

/// yaw_bias_deg per step, scale_error (1.01 = 1 % long), plus seeded Gaussian noise on every step.
inline SquareLoop MakeSquareLoop(double side_m, int steps_per_side, double yaw_bias_deg, double scale_error,
                                 double noise_m, double noise_rad, unsigned seed) {
  SquareLoop s;
  const double step_m = side_m / steps_per_side;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  s.truth.push_back(T);
  std::vector<Eigen::Isometry3d> true_steps;
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < steps_per_side; ++k) {
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.translation() = Eigen::Vector3d(step_m, 0.0, 0.0);
      // Turn at the end of a side, so that the 4th side ends on the start pose.
      if (k == steps_per_side - 1)
        step.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
      true_steps.push_back(step);
      T = T * step;
      s.truth.push_back(T);
    }
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Isometry3d T_odom = Eigen::Isometry3d::Identity();
  s.odometry.push_back(T_odom);
  for (const Eigen::Isometry3d& step : true_steps) {
    lie::Vector6d noise;
    noise << noise_m * n01(rng), noise_m * n01(rng), noise_m * n01(rng), noise_rad * n01(rng),
        noise_rad * n01(rng), noise_rad * n01(rng);
    Eigen::Isometry3d measured = step;
    measured.translation() *= scale_error;
    measured.linear() =
        Eigen::AngleAxisd(yaw_bias_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * step.linear();
    measured = measured * lie::ExpSE3(noise);
    s.odometry_steps.push_back(measured);
    T_odom = T_odom * measured;
    s.odometry.push_back(T_odom);
  }
  return s;
}

/// RMSE of the position errors (no alignment: the first pose is shared and fixed).
inline double PositionRmse(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k].translation() - b[k].translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.size()));
}

inline double MaxPositionError(const std::vector<Eigen::Isometry3d>& a,
                               const std::vector<Eigen::Isometry3d>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    worst = std::max(worst, (a[k].translation() - b[k].translation()).norm());
  return worst;
}

}  // namespace pgff::test
