#include "revisit_fixture.h"

#include <cmath>
#include <numbers>
#include <numeric>

namespace pgff::pipeline_test {

using loop_test::Box;
using loop_test::Scene;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRoadHalfWidthM = 4.0;  // boxes keep this clear of the road (as RandomBoxes' corridor)

/// Boxes uniform in the square [-half, half]^2 (sizes as loop_test::RandomBoxes), none within
/// kRoadHalfWidthM of the ring road.
std::vector<Box> BoxesOffTheRing(Rng& rng, double half_m, int count) {
  std::vector<Box> boxes;
  while (static_cast<int>(boxes.size()) < count) {
    Box b;
    b.centre_xy = Eigen::Vector2d(rng.Uniform(-half_m, half_m), rng.Uniform(-half_m, half_m));
    b.size = Eigen::Vector3d(rng.Uniform(1.0, 4.0), rng.Uniform(1.0, 4.0), rng.Uniform(1.5, 7.0));
    b.yaw_rad = rng.Uniform(0.0, std::numbers::pi);
    const double reach = 0.5 * b.size.head<2>().norm();
    if (std::abs(b.centre_xy.norm() - kCircuitRadiusM) - reach < kRoadHalfWidthM) continue;
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<Box> Shifted(std::vector<Box> boxes, double dx_m) {
  for (Box& b : boxes) b.centre_xy.x() += dx_m;
  return boxes;
}

}  // namespace

Trajectory Route::Truth() const {
  Trajectory t;
  for (std::size_t f = 0; f < Size(); ++f)
    t.Add(SecondsToNs(frame_period_s * static_cast<double>(f)), T_world_body_true[f]);
  return t;
}

std::vector<Eigen::Isometry3d> DriftedOdometry(const std::vector<Eigen::Isometry3d>& T_world_body_true,
                                               const DriftModel& drift) {
  std::vector<Eigen::Isometry3d> odom = {T_world_body_true.front()};
  for (std::size_t k = 1; k < T_world_body_true.size(); ++k) {
    Eigen::Isometry3d step = T_world_body_true[k - 1].inverse() * T_world_body_true[k];
    const double step_m = step.translation().norm();
    step.translation() *= drift.scale;
    step.rotate(Eigen::AngleAxisd(drift.yaw_deg_per_m * step_m * kDeg, Eigen::Vector3d::UnitZ()));
    odom.push_back(odom.back() * step);
  }
  return odom;
}

Scene CircuitWorld() {
  Rng rng(11);
  Scene scene;
  scene.AddGround({-55, -55}, {55, 55}, 1.0);
  scene.AddBoxes(BoxesOffTheRing(rng, 50.0, 110), 0.4);
  return scene;
}

Route CircuitRoute(double overlap_m, const DriftModel& drift) {
  Route route;
  const double length_m = 2.0 * std::numbers::pi * kCircuitRadiusM + overlap_m;
  for (double s_m = 0.0; s_m <= length_m; s_m += 1.0) {
    const double theta = s_m / kCircuitRadiusM;
    route.T_world_body_true.push_back(loop_test::PlanarPose(
        kCircuitRadiusM * std::cos(theta), kCircuitRadiusM * std::sin(theta), theta + std::numbers::pi / 2));
  }
  route.T_world_body_odom = DriftedOdometry(route.T_world_body_true, drift);
  return route;
}

Scene AliasedStreetWorld() {
  Rng rng(42);
  const std::vector<Box> boxes_a = loop_test::RandomBoxes(rng, {-50, -30}, {50, 30}, 70);
  const std::vector<Box> transit = loop_test::RandomBoxes(rng, {50, -30}, {kAliasOffsetXM - 50, 30}, 70);
  std::vector<Box> boxes_b = loop_test::RandomBoxes(rng, {kSharedMaxXM, -30}, {50, 30}, 45);
  for (const Box& b : boxes_a) {
    if (b.centre_xy.x() < kSharedMaxXM) boxes_b.push_back(b);
  }
  const std::vector<Box> beyond =
      loop_test::RandomBoxes(rng, {kAliasOffsetXM + 50, -30}, {kAliasOffsetXM + 150, 30}, 70);
  Scene scene;
  scene.AddGround({-60, -40}, {kAliasOffsetXM + 160, 40}, 1.0);
  scene.AddBoxes(boxes_a, 0.4);
  scene.AddBoxes(transit, 0.4);
  scene.AddBoxes(Shifted(boxes_b, kAliasOffsetXM), 0.4);
  scene.AddBoxes(beyond, 0.4);
  return scene;
}

Route AliasedStreetRoute(double start_x_m, double end_x_m, const DriftModel& drift) {
  Route route;
  for (double x = start_x_m; x <= end_x_m; x += 1.0)
    route.T_world_body_true.push_back(loop_test::PlanarPose(x, 0.0, 0.0));
  route.T_world_body_odom = DriftedOdometry(route.T_world_body_true, drift);
  return route;
}

Eigen::Isometry3d TestBodyLidar() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  T.translation() = Eigen::Vector3d(0.3, -0.1, 0.4);
  return T;
}

LioFrameOutput MakeFrameOutput(const Scene& scene, const Route& route, std::size_t f,
                               const Eigen::Isometry3d& T_body_lidar, Rng& rng) {
  LioFrameOutput out;
  out.has_pose = true;
  const Eigen::Isometry3d& T_world_body = route.T_world_body_odom[f];
  out.state.R_world_imu = T_world_body.rotation();
  out.state.p_world_imu = T_world_body.translation();
  out.diagnostics.index = f;
  out.diagnostics.stamp_ns = SecondsToNs(route.frame_period_s * static_cast<double>(f));
  out.state.stamp_ns = out.diagnostics.stamp_ns;
  out.deskewed_scan.duration_s = route.frame_period_s;
  out.deskewed_scan.start_stamp_ns = out.diagnostics.stamp_ns - SecondsToNs(route.frame_period_s);
  out.deskewed_scan.points_lidar =
      scene.ScanFrom(route.T_world_body_true[f] * T_body_lidar, route.scan_range_m, rng, 0.5, 0.02);
  out.registration_indices.resize(out.deskewed_scan.Size());
  std::iota(out.registration_indices.begin(), out.registration_indices.end(), std::size_t{0});
  return out;
}

void Drive(MappingSession& session, const Scene& scene, const Route& route,
           const Eigen::Isometry3d& T_body_lidar, std::uint64_t seed) {
  Rng rng(seed);
  for (std::size_t f = 0; f < route.Size(); ++f)
    session.AddFrame(MakeFrameOutput(scene, route, f, T_body_lidar, rng));
  session.Finish();
}

}  // namespace pgff::pipeline_test
