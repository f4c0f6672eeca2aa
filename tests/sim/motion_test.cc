// C2 spline trajectories: analytic derivatives, continuity, the route contract, pose fitting, and the
// issue's acceptance test (noise-free IMU integrates back to the ground truth).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "motion_test_util.h"
#include "pgff/common/error.h"
#include "pgff/sim/imu_synth.h"
#include "pgff/sim/spline_trajectory.h"

namespace pgff::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct RouteCase {
  const char* name;
  std::vector<RouteWaypoint> route;
  RouteTrajectoryParams params;
};

std::vector<RouteCase> RouteCases() {
  return {{"walking", test::WalkingRoute(), RouteTrajectoryParams::Walking()},
          {"vehicle", test::VehicleRoute(), RouteTrajectoryParams::Vehicle()}};
}

SplineTrajectory MakeRoute(const RouteCase& c, RouteTiming* timing = nullptr, std::uint64_t seed = 7) {
  Rng rng(seed);
  return SplineTrajectory::FromRoute(c.route, c.params, rng, timing);
}

// The vehicle route sampled at 10 Hz and fitted back with FromPoses: a pose trajectory without files.
Trajectory SamplePoses(const ContinuousTrajectory& trajectory, double rate_hz) {
  Trajectory poses;
  for (double t = trajectory.StartTime(); t <= trajectory.EndTime(); t += 1.0 / rate_hz) {
    poses.Add(SecondsToNs(t), trajectory.Evaluate(t).T_world_body());
  }
  return poses;
}

TEST(SplineTrajectory, AnalyticDerivativesMatchCentralDifferences) {
  for (const RouteCase& c : RouteCases()) test::ExpectDerivativesMatchFiniteDifferences(MakeRoute(c), c.name);
  const SplineTrajectory fitted = SplineTrajectory::FromPoses(SamplePoses(MakeRoute(RouteCases()[1]), 10.0));
  test::ExpectDerivativesMatchFiniteDifferences(fitted, "poses");
}

TEST(SplineTrajectory, SecondDerivativesAreContinuousAcrossKnots) {
  constexpr double kDelta = 1e-6;
  for (const RouteCase& c : RouteCases()) {
    const SplineTrajectory trajectory = MakeRoute(c);
    const UniformCubicBSpline& rpy = trajectory.RpySpline();
    double max_jump_a = 0.0, max_jump_rpy = 0.0, max_jump_w = 0.0;
    for (int k = 1; k < trajectory.PositionSpline().NumSegments(); ++k) {
      const double t = trajectory.PositionSpline().KnotTime(k);
      const BodyKinematics before = trajectory.Evaluate(t - kDelta), after = trajectory.Evaluate(t + kDelta);
      max_jump_a = std::max(max_jump_a, (after.a_world_body - before.a_world_body).norm());
      max_jump_w = std::max(max_jump_w, (after.omega_body - before.omega_body).norm());
      max_jump_rpy =
          std::max(max_jump_rpy, (rpy.Evaluate(t + kDelta).second - rpy.Evaluate(t - kDelta).second).norm());
    }
    std::printf(
        "[%s] largest change over knot +-1e-6 s: a %.2e m/s^2, Euler'' %.2e rad/s^2, omega %.2e rad/s\n",
        c.name, max_jump_a, max_jump_rpy, max_jump_w);
    EXPECT_LT(max_jump_a, 1e-3) << c.name;    // jerk <= ~500 m/s^3 times 2e-6 s
    EXPECT_LT(max_jump_rpy, 1e-3) << c.name;  // Euler angles C2, so omega_body is C1
    EXPECT_LT(max_jump_w, 1e-5) << c.name;
  }
}

TEST(RouteTrajectory, PassesWaypointsAtTheirTimes) {
  for (const RouteCase& c : RouteCases()) {
    RouteTiming timing;
    const SplineTrajectory trajectory = MakeRoute(c, &timing);
    ASSERT_EQ(timing.waypoint_time_s.size(), c.route.size());
    // + the moving average's corner cutting, gait bob and sway, spline: a few cm.
    const double tolerance_m = c.params.max_waypoint_deviation_m + 0.1;
    for (std::size_t i = 0; i < c.route.size(); ++i) {
      const Eigen::Vector3d target =
          c.route[i].position_world + c.params.sensor_height_m * Eigen::Vector3d::UnitZ();
      const double miss_m = (trajectory.Evaluate(timing.waypoint_time_s[i]).p_world_body - target).norm();
      EXPECT_LT(miss_m, tolerance_m) << c.name << " waypoint " << i;
      std::printf("[%s] waypoint %zu at t = %.2f s, missed by %.3f m\n", c.name, i, timing.waypoint_time_s[i],
                  miss_m);
    }
  }
}

void ExpectAtRest(const SplineTrajectory& trajectory, double start_s, double end_s, const char* what) {
  for (double t = start_s; t <= end_s; t += 0.01) {
    const BodyKinematics k = trajectory.Evaluate(t);
    ASSERT_LT(k.v_world_body.norm(), 1e-9) << what << " at t = " << t;
    ASSERT_LT(k.a_world_body.norm(), 1e-9) << what << " at t = " << t;
    ASSERT_LT(k.omega_body.norm(), 1e-9) << what << " at t = " << t;
  }
}

TEST(RouteTrajectory, RestsExactlyAtStopsAndEnds) {
  for (const RouteCase& c : RouteCases()) {
    RouteTiming timing;
    const SplineTrajectory trajectory = MakeRoute(c, &timing);
    ASSERT_EQ(timing.stops.size(), 1u) << c.name;
    const RouteTiming::Stop& stop = timing.stops.front();
    EXPECT_NEAR(stop.end_s - stop.start_s, c.route[static_cast<std::size_t>(stop.waypoint)].stop_duration_s,
                1e-9);
    ExpectAtRest(trajectory, stop.start_s, stop.end_s, c.name);
    ExpectAtRest(trajectory, 0.0, c.params.initial_rest_s, c.name);
    ExpectAtRest(trajectory, trajectory.EndTime() - c.params.final_rest_s, trajectory.EndTime(), c.name);
    EXPECT_GT(trajectory.Evaluate(stop.end_s + 3.0).v_world_body.norm(), 0.3) << c.name << " moves on";
  }
}

TEST(RouteTrajectory, RespectsAccelerationBoundAndCruisesAtWaypointSpeed) {
  for (RouteCase c : RouteCases()) {
    c.params.bob_amplitude_m = c.params.sway_amplitude_m = 0.0;  // the bound is on the route following
    const SplineTrajectory trajectory = MakeRoute(c);
    double max_accel = 0.0, max_speed = 0.0;
    for (double t = trajectory.StartTime(); t <= trajectory.EndTime(); t += 0.005) {
      const BodyKinematics k = trajectory.Evaluate(t);
      max_accel = std::max(max_accel, k.a_world_body.norm());
      max_speed = std::max(max_speed, k.v_world_body.norm());
    }
    double max_cruise = 0.0;
    for (const RouteWaypoint& w : c.route) max_cruise = std::max(max_cruise, w.speed_mps);
    std::printf("[%s] max |a| %.4f m/s^2 (bound %.2f), max speed %.3f m/s (fastest cruise %.2f)\n", c.name,
                max_accel, c.params.max_accel_mps2, max_speed, max_cruise);
    EXPECT_LE(max_accel, c.params.max_accel_mps2 * (1.0 + 1e-9)) << c.name;
    EXPECT_GT(max_accel, 0.5 * c.params.max_accel_mps2) << c.name << ": the bound is reached, not avoided";
    EXPECT_NEAR(max_speed, max_cruise, 0.01 * max_cruise) << c.name;
  }
}

TEST(RouteTrajectory, HeadsAlongTravelWithSmallRollAndPitch) {
  for (const RouteCase& c : RouteCases()) {
    const SplineTrajectory trajectory = MakeRoute(c);
    double max_heading_deg = 0.0, max_tilt_deg = 0.0;
    for (double t = trajectory.StartTime(); t <= trajectory.EndTime(); t += 0.02) {
      const BodyKinematics k = trajectory.Evaluate(t);
      const Eigen::Vector3d x_body = k.R_world_body.col(0);
      max_tilt_deg = std::max(max_tilt_deg, std::acos(k.R_world_body(2, 2)) * kRadToDeg);
      if (k.v_world_body.head<2>().norm() < 0.5) continue;
      const double cosine = x_body.head<2>().normalized().dot(k.v_world_body.head<2>().normalized());
      max_heading_deg = std::max(max_heading_deg, std::acos(std::min(1.0, cosine)) * kRadToDeg);
    }
    std::printf("[%s] heading off the travel direction <= %.2f deg, tilt <= %.2f deg\n", c.name,
                max_heading_deg, max_tilt_deg);
    EXPECT_LT(max_heading_deg, 5.0) << c.name;
    EXPECT_LT(max_tilt_deg, 5.0) << c.name;
    EXPECT_GT(max_tilt_deg, 0.2) << c.name << ": some body motion";
  }
}

TEST(SplineTrajectory, FromPosesReproducesASmoothTrajectory) {
  const SplineTrajectory truth = MakeRoute(RouteCases()[1]);
  const Trajectory poses = SamplePoses(truth, 10.0);
  const SplineTrajectory fitted = SplineTrajectory::FromPoses(poses);
  double max_p = 0.0, max_r = 0.0;
  for (std::size_t k = 0; k < poses.Size(); ++k) {
    const BodyKinematics f = fitted.Evaluate(NsToSeconds(poses.stamps_ns[k] - poses.stamps_ns.front()));
    max_p = std::max(max_p, (f.p_world_body - poses.Position(k)).norm());
    max_r = std::max(max_r, lie::LogSO3(poses.poses[k].linear().transpose() * f.R_world_body).norm());
  }
  std::printf("[poses] fit of the vehicle route at 10 Hz: max position error %.4f m, rotation %.4f deg\n",
              max_p, max_r * kRadToDeg);
  EXPECT_LT(max_p, 0.01);
  EXPECT_LT(max_r * kRadToDeg, 0.2);  // the smoothing weight rounds the onsets of tight turns
}

TEST(RouteTrajectory, SameSeedGivesTheSameTrajectory) {
  const RouteCase c = RouteCases()[0];
  const SplineTrajectory a = MakeRoute(c, nullptr, 3), b = MakeRoute(c, nullptr, 3),
                         other = MakeRoute(c, nullptr, 4);
  EXPECT_EQ(a.PositionSpline().ControlPoints(), b.PositionSpline().ControlPoints());
  EXPECT_EQ(a.RpySpline().ControlPoints(), b.RpySpline().ControlPoints());
  EXPECT_NE(a.RpySpline().ControlPoints(), other.RpySpline().ControlPoints());
}

TEST(RouteTrajectory, ValidationNamesWhatIsWrong) {
  EXPECT_TRUE(ValidateRoute(test::WalkingRoute()).empty());
  EXPECT_TRUE(RouteTrajectoryParams::Walking().Validate().empty());
  EXPECT_TRUE(RouteTrajectoryParams::Vehicle().Validate().empty());
  const auto has = [](const ValidationErrors& errors, const std::string& text) {
    return std::any_of(errors.begin(), errors.end(),
                       [&](const std::string& e) { return e.find(text) != e.npos; });
  };
  EXPECT_TRUE(has(ValidateRoute({test::Waypoint(0, 0, 0, 1)}), "needs >= 2 waypoints"));
  EXPECT_TRUE(
      has(ValidateRoute({test::Waypoint(0, 0, 0, 1), test::Waypoint(5, 0, 0, 1), test::Waypoint(0, 0, 0, 1)}),
          "route[1]: turns 180.0 deg"));
  EXPECT_TRUE(has(ValidateRoute({test::Waypoint(0, 0, 0, 0), test::Waypoint(5, 0, 0, 0)}),
                  "route[1]: speed 0 after"));
  EXPECT_TRUE(
      has(ValidateRoute({test::Waypoint(0, 0, 0, 1), test::Waypoint(1, 0, 5, 1)}), "steeper than 45 deg"));
  RouteTrajectoryParams params;
  params.knot_spacing_s = 0.0;
  EXPECT_TRUE(has(params.Validate(), "knot_spacing_s: must be in"));
}

TEST(SplineTrajectory, FromPosesRejectsUnstampedAndTumblingPoses) {
  Trajectory poses = SamplePoses(MakeRoute(RouteCases()[0]), 10.0);
  Trajectory unstamped = poses;
  unstamped.stamps_ns.clear();
  EXPECT_THROW(SplineTrajectory::FromPoses(unstamped), InputError);
  poses.poses[5].linear() = lie::RotationFromRollPitchYaw(0.0, 1.5, 0.0);  // pitch 86 deg: not a z-up world
  EXPECT_THROW(SplineTrajectory::FromPoses(poses), InputError);
}

// Issue 3 acceptance: the noise-free IMU at 200 Hz, integrated from the true (R, p, v), stays within 1 cm
// of the ground truth after 10 s.
TEST(ImuSynthesis, NoiseFreeImuIntegratesBackToGroundTruth) {
  const ImuPreset preset = NoiseFree(ImuPresetByName("bmi088"));
  for (const RouteCase& c : RouteCases()) {
    const SplineTrajectory trajectory = MakeRoute(c);
    for (double t0 = 2.0; t0 + 10.0 <= trajectory.EndTime(); t0 += 10.0) {
      Rng rng(1);
      const SynthesizedImu imu = SynthesizeImu(trajectory, preset, 200.0, t0, t0 + 10.0, 0, rng);
      ASSERT_EQ(imu.samples.size(), 2001u);
      const test::InertialState end = test::IntegrateImu(test::TrueState(trajectory, t0), imu.samples, 9.81);
      const test::InertialState truth = test::TrueState(trajectory, t0 + 10.0);
      const double error_m = (end.p_world - truth.p_world).norm();
      const double error_deg =
          lie::LogSO3(truth.R_world_body.transpose() * end.R_world_body).norm() * kRadToDeg;
      std::printf("[%s] 10 s from t = %5.1f s: position error %.2e m, rotation %.2e deg\n", c.name, t0,
                  error_m, error_deg);
      EXPECT_LT(error_m, 0.01) << c.name << " from t = " << t0;
    }
  }
}

}  // namespace
}  // namespace pgff::sim
