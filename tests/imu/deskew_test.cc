#include "pgff/imu/deskew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>

#include "imu_test_util.h"
#include "pgff/sim/lidar_sim.h"
#include "pgff/sim/sequence.h"

namespace pgff {
namespace {

using test::ConstantTwistTrajectory;
using test::StampAt;

constexpr double kScanStart_s = 0.3, kSweep_s = 0.1;

/// A noise-free VLP-16 sweep in the open world, the platform turning at 1 rad/s while moving at 1.5 m/s.
struct RotatingScan {
  std::unique_ptr<ConstantTwistTrajectory> trajectory;
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  Scan scan;
  ImuSamples imu;
};

RotatingScan MakeRotatingScan() {
  sim::SimulationParams p;
  p.world = "open";
  p.sensor = "vlp16";
  p.duration_s = 0.5;
  p.noise = false;
  const sim::SequenceSimulator simulator(p);
  ConstantTwistTrajectory::Motion m;
  m.R0 = lie::RotationFromRollPitchYaw(0.0, 0.0, 0.4);
  m.omega_body_rad_s = Eigen::Vector3d(0.0, 0.0, 1.0);
  m.p0_world_m = simulator.trajectory().Evaluate(0.0).p_world_body;
  m.v0_world_mps = Eigen::Vector3d(1.5 * std::cos(0.4), 1.5 * std::sin(0.4), 0.0);
  RotatingScan out;
  out.trajectory = std::make_unique<ConstantTwistTrajectory>(m, -1.0, 2.0);
  out.T_imu_lidar.linear() = lie::RotationFromRollPitchYaw(0.02, -0.01, 0.1);
  out.T_imu_lidar.translation() = Eigen::Vector3d(0.1, -0.05, 0.2);
  sim::RayCaster caster(simulator.world());
  sim::LidarSimParams lidar;
  lidar.noise = false;
  sim::ScanRequest request;
  request.start_time_s = kScanStart_s;
  request.start_stamp_ns = StampAt(kScanStart_s);
  request.T_imu_lidar = out.T_imu_lidar;
  out.scan = sim::SimulateScan(caster, *out.trajectory, sim::LidarModelByName("vlp16"), lidar, request);
  out.imu = test::NoiseFreeImu(*out.trajectory, 200.0, 0.0, 1.0);
  return out;
}

/// Largest and median distance between the true world point of every raw point and where the scan puts it
/// when read in the LiDAR frame at the scan end (true end pose).
std::pair<double, double> WorldErrors(const RotatingScan& s, const Scan& scan) {
  const double t_end = kScanStart_s + kSweep_s;
  const Eigen::Isometry3d T_world_lidarend = s.trajectory->Evaluate(t_end).T_world_body() * s.T_imu_lidar;
  std::vector<double> errors;
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    const double t = kScanStart_s + s.scan.time_offset_s[i];
    const Eigen::Vector3d truth =
        s.trajectory->Evaluate(t).T_world_body() * s.T_imu_lidar * s.scan.points_lidar[i].cast<double>();
    errors.push_back((T_world_lidarend * scan.points_lidar[i].cast<double>() - truth).norm());
  }
  std::sort(errors.begin(), errors.end());
  return {errors.back(), errors[errors.size() / 2]};
}

TEST(DeskewTest, DeskewMovesPointsOfARotatingScanToTheScanEnd) {
  const RotatingScan s = MakeRotatingScan();
  ASSERT_GT(s.scan.Size(), 10000u);
  const TimeNs t_end = StampAt(kScanStart_s + kSweep_s);
  const PropagationResult r =
      Propagate(test::TruthAt(*s.trajectory, kScanStart_s), state::Cov::Zero(), s.imu, t_end, ImuParams{});
  Scan deskewed = s.scan;
  const DeskewStats stats = DeskewToScanEnd(deskewed, r.poses, s.T_imu_lidar, t_end);
  ASSERT_TRUE(stats.deskewed) << stats.reason;
  EXPECT_EQ(stats.points, s.scan.Size());
  EXPECT_EQ(stats.points_extrapolated, 0u);
  const auto [raw_max, raw_median] = WorldErrors(s, s.scan);
  const auto [max_err, median_err] = WorldErrors(s, deskewed);
  std::printf(
      "[ measure ] deskew, yaw 1 rad/s + 1.5 m/s, %zu points: raw error median %.3g m max %.3g m; "
      "deskewed median %.3g m max %.3g m; correction mean %.3g m max %.3g m\n",
      s.scan.Size(), raw_median, raw_max, median_err, max_err, stats.mean_correction_m,
      stats.max_correction_m);
  EXPECT_GT(raw_median, 0.05);
  EXPECT_LT(max_err, 3e-3);
  EXPECT_EQ(deskewed.time_offset_s, s.scan.time_offset_s);
}

TEST(DeskewTest, PointAtTheScanEndStaysPut) {
  ImuPoseSample pose;
  pose.stamp_ns = StampAt(0.0);
  pose.omega_imu_rad_s = Eigen::Vector3d(0.0, 0.0, 2.0);
  pose.v_world_imu = Eigen::Vector3d(1.0, 0.0, 0.0);
  Scan scan;
  scan.start_stamp_ns = StampAt(0.0);
  scan.points_lidar = {Eigen::Vector3f(10.f, 0.f, 0.f), Eigen::Vector3f(10.f, 0.f, 0.f)};
  scan.time_offset_s = {0.1f, 0.0f};
  const DeskewStats stats = DeskewToScanEnd(scan, {pose}, Eigen::Isometry3d::Identity(), StampAt(0.1));
  EXPECT_LT((scan.points_lidar[0] - Eigen::Vector3f(10.f, 0.f, 0.f)).norm(), 1e-5);
  // The point taken at t = 0 seen from the end pose (turned 0.2 rad, moved 0.1 m along x).
  const Eigen::Vector3d expected = lie::ExpSO3(Eigen::Vector3d(0, 0, 0.2)).transpose() *
                                   (Eigen::Vector3d(10.0, 0, 0) - Eigen::Vector3d(0.1, 0, 0));
  EXPECT_LT((scan.points_lidar[1].cast<double>() - expected).norm(), 1e-5);
  EXPECT_EQ(stats.points_extrapolated, 1u);  // the single entry covers nothing after its stamp
}

TEST(DeskewTest, ScanWithoutPointTimesIsNotDeskewed) {
  Scan scan;
  scan.points_lidar = {Eigen::Vector3f(1.f, 2.f, 3.f)};
  ImuPoseSample pose;
  pose.omega_imu_rad_s = Eigen::Vector3d(0, 0, 1);
  const DeskewStats stats = DeskewToScanEnd(scan, {pose}, Eigen::Isometry3d::Identity(), 100'000'000);
  EXPECT_FALSE(stats.deskewed);
  EXPECT_EQ(stats.reason, "scan has no per-point time");
  EXPECT_EQ(scan.points_lidar[0], Eigen::Vector3f(1.f, 2.f, 3.f));
}

TEST(DeskewTest, AzimuthTimesMatchTheFiringTimesOfASimulatedSweep) {
  const RotatingScan s = MakeRotatingScan();
  Scan scan = s.scan;
  scan.time_offset_s.clear();
  scan.duration_s = 0.0;
  SynthesizePointTimesFromAzimuth(scan, kSweep_s, /*clockwise=*/true);
  ASSERT_EQ(scan.time_offset_s.size(), s.scan.Size());
  EXPECT_DOUBLE_EQ(scan.duration_s, kSweep_s);
  // Per ring the first return is t = 0: compare with the true times relative to it.
  std::vector<float> first_time(16, -1.f);
  double worst_s = 0.0;
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    float& t0 = first_time[scan.ring[i]];
    if (t0 < 0.f) t0 = s.scan.time_offset_s[i];
    worst_s = std::max(worst_s,
                       std::abs(static_cast<double>(scan.time_offset_s[i]) - (s.scan.time_offset_s[i] - t0)));
  }
  std::printf("[ measure ] azimuth-synthesised times: worst error %.3g s over %zu points\n", worst_s,
              scan.Size());
  EXPECT_LT(worst_s, 1e-5);
}

TEST(DeskewTest, AzimuthTimesUnwrapBothSpinDirections) {
  constexpr int kFirings = 360;
  for (bool clockwise : {true, false}) {
    Scan scan;
    std::vector<float> truth;
    for (int k = 0; k < kFirings + 5; ++k) {  // 5 firings of overlap past the full turn
      if (k % 50 == 7) continue;              // missing returns
      const double turned = 2.0 * std::numbers::pi * k / kFirings;
      const double azimuth = clockwise ? std::numbers::pi - turned : -std::numbers::pi / 2 + turned;
      scan.points_lidar.emplace_back(5.f * std::cos(azimuth), 5.f * std::sin(azimuth), 0.5f);
      truth.push_back(static_cast<float>(0.1 * k / kFirings));
    }
    SynthesizePointTimesFromAzimuth(scan, 0.1, clockwise);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      EXPECT_NEAR(scan.time_offset_s[i], truth[i], 1e-6) << "point " << i << " clockwise " << clockwise;
    }
  }
}

}  // namespace
}  // namespace pgff
