// Shared pieces of the sim_motion tests: test routes, finite-difference oracles and an IMU integrator.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "pgff/common/imu.h"
#include "pgff/common/rng.h"
#include "pgff/lie/so3.h"
#include "pgff/sim/continuous_trajectory.h"
#include "pgff/sim/world.h"

namespace pgff::sim::test {

inline RouteWaypoint Waypoint(double x, double y, double z, double speed_mps, double stop_s = 0.0) {
  return {Eigen::Vector3d(x, y, z), speed_mps, stop_s};
}

/// A walk with a 90 deg turn, a gentle slope, a 3 s stop and a slower stretch (about 90 m).
inline std::vector<RouteWaypoint> WalkingRoute() {
  return {Waypoint(0, 0, 0, 1.4),       Waypoint(20, 0, 0, 1.4),   Waypoint(20, 15, 0, 1.4),
          Waypoint(5, 25, 0.5, 0.0, 3), Waypoint(0, 35, 0.5, 1.0), Waypoint(10, 45, 0, 1.2)};
}

/// A drive with a right-angle turn, a bend, a 4 s stop and a fast straight (about 750 m).
inline std::vector<RouteWaypoint> VehicleRoute() {
  return {Waypoint(0, 0, 0, 10.0),       Waypoint(120, 0, 0, 8.0),    Waypoint(120, 90, 2, 12.0),
          Waypoint(180, 150, 3, 0.0, 4), Waypoint(320, 150, 1, 14.0), Waypoint(330, 400, 0, 10.0)};
}

/// Central differences of position, velocity and orientation at t, step h (the oracle for the analytic
/// derivatives): v ~ (p+ - p-) / 2h, a ~ (v+ - v-) / 2h, omega_body ~ Log(R-^T R+) / 2h.
struct FiniteDifferences {
  Eigen::Vector3d v_world, a_world, omega_body;
};
inline FiniteDifferences CentralDifferences(const ContinuousTrajectory& trajectory, double t_s, double h_s) {
  const BodyKinematics minus = trajectory.Evaluate(t_s - h_s), plus = trajectory.Evaluate(t_s + h_s);
  FiniteDifferences d;
  d.v_world = (plus.p_world_body - minus.p_world_body) / (2.0 * h_s);
  d.a_world = (plus.v_world_body - minus.v_world_body) / (2.0 * h_s);
  d.omega_body = lie::LogSO3(minus.R_world_body.transpose() * plus.R_world_body) / (2.0 * h_s);
  return d;
}

/// Analytic v, a and omega_body against CentralDifferences at 2000 random times. h = 2e-6 s keeps both the
/// rounding (eps |p| / h ~ 1e-7 m/s at 500 m) and the truncation where the jerk jumps at a knot (h dj / 4)
/// well below the tolerances.
inline void ExpectDerivativesMatchFiniteDifferences(const ContinuousTrajectory& trajectory,
                                                    const char* name) {
  Rng rng(11);
  double max_v = 0.0, max_a = 0.0, max_w = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double t = rng.Uniform(trajectory.StartTime() + 0.01, trajectory.EndTime() - 0.01);
    const BodyKinematics k = trajectory.Evaluate(t);
    const FiniteDifferences d = CentralDifferences(trajectory, t, 2e-6);
    max_v = std::max(max_v, (k.v_world_body - d.v_world).norm());
    max_a = std::max(max_a, (k.a_world_body - d.a_world).norm());
    max_w = std::max(max_w, (k.omega_body - d.omega_body).norm());
  }
  std::printf("[%s] max |analytic - central difference|: v %.2e m/s, a %.2e m/s^2, omega %.2e rad/s\n", name,
              max_v, max_a, max_w);
  EXPECT_LT(max_v, 1e-6) << name;
  EXPECT_LT(max_a, 1e-5) << name;
  EXPECT_LT(max_w, 1e-6) << name;
}

struct InertialState {
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
};

/// Strapdown integration on SO(3) x R^6 with the measurements linear between samples. Orientation: the
/// fourth-order Magnus step R+ = R Exp(h (w0 + w1) / 2 + h^2 / 12 w0 x w1) (exact for linear omega up to
/// O(h^5)); velocity and position: RK4 on v' = R f + g, p' = v, i.e. Simpson's rule with R at the midpoint.
inline InertialState IntegrateImu(const InertialState& initial, const ImuSamples& samples,
                                  double gravity_mps2) {
  const Eigen::Vector3d g_world(0.0, 0.0, -gravity_mps2);
  InertialState x = initial;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double h = 1e-9 * static_cast<double>(samples[k + 1].stamp_ns - samples[k].stamp_ns);
    const Eigen::Vector3d& w0 = samples[k].gyro_rad_s;
    const Eigen::Vector3d& w1 = samples[k + 1].gyro_rad_s;
    const Eigen::Vector3d wm = 0.5 * (w0 + w1);
    const Eigen::Vector3d fm = 0.5 * (samples[k].accel_mps2 + samples[k + 1].accel_mps2);
    const Eigen::Matrix3d R_mid =
        x.R_world_body * lie::ExpSO3(0.25 * h * (w0 + wm) + h * h / 48.0 * w0.cross(wm));
    const Eigen::Matrix3d R_end =
        x.R_world_body * lie::ExpSO3(0.5 * h * (w0 + w1) + h * h / 12.0 * w0.cross(w1));
    const Eigen::Vector3d a0 = x.R_world_body * samples[k].accel_mps2 + g_world;
    const Eigen::Vector3d am = R_mid * fm + g_world;
    const Eigen::Vector3d a1 = R_end * samples[k + 1].accel_mps2 + g_world;
    x.p_world += h * x.v_world + h * h / 6.0 * (a0 + 2.0 * am);
    x.v_world += h / 6.0 * (a0 + 4.0 * am + a1);
    x.R_world_body = R_end;
  }
  return x;
}

inline InertialState TrueState(const ContinuousTrajectory& trajectory, double t_s) {
  const BodyKinematics k = trajectory.Evaluate(t_s);
  return {k.R_world_body, k.p_world_body, k.v_world_body};
}

}  // namespace pgff::sim::test
