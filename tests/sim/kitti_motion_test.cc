// KITTI ground truth as a simulator trajectory: frame conversion, C2 fit of sequence 00, and the
// noise-free IMU of that fit integrating back to it.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion_test_util.h"
#include "pgff/sim/imu_synth.h"
#include "pgff/sim/kitti_trajectory.h"
#include "pgff/sim/spline_trajectory.h"
#include "shared_data.h"

namespace pgff::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double AngleDeg(const Eigen::Matrix3d& R) {
  return lie::LogSO3(R).norm() * kRadToDeg;
}

TEST(KittiTrajectory, ConversionKeepsTheReadmeLidarMotionInAZUpWorld) {
  Trajectory camera;  // T_cam0(0)_cam0(k): forward is +z, a little turning and pitching
  for (int k = 0; k < 5; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = lie::ExpSO3(Eigen::Vector3d(0.01 * k, 0.05 * k, 0.0));
    T.translation() = Eigen::Vector3d(0.1 * k, 0.02 * k, 1.0 * k);
    camera.poses.push_back(T);
  }
  const Eigen::Isometry3d Tr = KittiVeloToCam0Seq00To02();
  for (const bool level : {false, true}) {
    KittiGroundTruthOptions options;
    options.start_stamp_ns = 5 * kNsPerSecond;
    options.level = level;
    const Trajectory body = KittiPosesToZUpWorld(camera, options);
    ASSERT_EQ(body.Size(), 5u);
    for (std::size_t k = 0; k < body.Size(); ++k) {
      EXPECT_EQ(body.stamps_ns[k], options.start_stamp_ns + static_cast<TimeNs>(k) * 100'000'000);
      // Relative LiDAR motion as in the data README: Tr^-1 T_k Tr, between frame 0 and k.
      const Eigen::Isometry3d expected = Tr.inverse() * camera.poses[k] * Tr;
      const Eigen::Isometry3d got = body.poses.front().inverse() * body.poses[k];
      EXPECT_LT((got.matrix() - expected.matrix()).norm(), 1e-9) << k;
    }
    EXPECT_LT(body.Position(0).norm(), 1e-12);
    EXPECT_GT(body.Position(4).x(), 3.9);  // camera +z (forward) is world +x
    if (!level) {
      // Only the permutation: the LiDAR at frame 0 has the world's axes up to Tr's calibration (~0.5 deg).
      EXPECT_LT(AngleDeg(body.poses[0].linear()), 1.0);
      EXPECT_LT((body.poses[0].linear() - KittiZUpFromCamera() * Tr.linear()).norm(), 1e-12);
    } else {
      Eigen::Vector3d mean_up = Eigen::Vector3d::Zero();
      for (const Eigen::Isometry3d& T : body.poses) mean_up += T.linear().col(2);
      EXPECT_LT(mean_up.normalized().head<2>().norm(), 1e-12);  // levelled: mean body up is world z
    }
  }
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

// Normal of the best-fit plane through the positions (smallest principal axis), pointing up.
Eigen::Vector3d PlaneNormal(const Trajectory& trajectory) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < trajectory.Size(); ++k) mean += trajectory.Position(k) / trajectory.Size();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < trajectory.Size(); ++k) {
    scatter += (trajectory.Position(k) - mean) * (trajectory.Position(k) - mean).transpose();
  }
  const Eigen::Vector3d normal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  return normal.z() < 0.0 ? -normal : normal;
}

// Levelled by the mean up axis; checked independently: the positions of a drive through a flat suburb lie
// on a horizontal plane, and no pose tilts more than a car on a road does.
TEST(KittiTrajectory, Sequence00IsZUpAndGravityAligned) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  const Trajectory gt = ReadKittiGroundTruth(path);
  ASSERT_EQ(gt.Size(), 4541u);
  double max_tilt_deg = 0.0, min_z = 0.0, max_z = 0.0;
  for (std::size_t k = 0; k < gt.Size(); ++k) {
    max_tilt_deg = std::max(max_tilt_deg, std::acos(std::min(1.0, gt.poses[k].linear()(2, 2))) * kRadToDeg);
    min_z = std::min(min_z, gt.Position(k).z());
    max_z = std::max(max_z, gt.Position(k).z());
  }
  const double plane_tilt_deg = std::acos(PlaneNormal(gt).z()) * kRadToDeg;
  std::printf(
      "[kitti 00] best-fit plane %.2f deg from horizontal, z in [%.2f, %.2f] m, LiDAR z axis within %.2f "
      "deg of world z\n",
      plane_tilt_deg, min_z, max_z, max_tilt_deg);
  EXPECT_LT(plane_tilt_deg, 0.5);
  EXPECT_LT(max_z - min_z, 5.0);
  EXPECT_LT(max_tilt_deg, 6.0);
  EXPECT_GT(gt.Position(10).x(), 3.0);  // drives off along +x
}

// KITTI's ground truth has a few kinks (GNSS/INS corrections: frames 2114 and 2130 imply 30 m/s^2) that a
// C2 fit smooths over, so the bound on the largest residual is looser than on the 99th percentile.
TEST(KittiTrajectory, Sequence00SplineFitsTheGroundTruth) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  const Trajectory gt = ReadKittiGroundTruth(path);
  const SplineTrajectory spline = SplineTrajectory::FromPoses(gt);
  std::vector<double> position_m, rotation_deg;
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < gt.Size(); ++k) {
    const BodyKinematics b = spline.Evaluate(NsToSeconds(gt.stamps_ns[k]));
    position_m.push_back((b.p_world_body - gt.Position(k)).norm());
    rotation_deg.push_back(AngleDeg(gt.poses[k].linear().transpose() * b.R_world_body));
    sum_sq += position_m.back() * position_m.back();
  }
  Trajectory dense;
  std::vector<double> accel_mps2;
  for (double t = spline.StartTime(); t <= spline.EndTime(); t += 0.01) {
    const BodyKinematics b = spline.Evaluate(t);
    dense.Add(SecondsToNs(t), b.T_world_body());
    accel_mps2.push_back(b.a_world_body.norm());
  }
  test::ExpectDerivativesMatchFiniteDifferences(spline, "kitti 00");
  const double rms = std::sqrt(sum_sq / static_cast<double>(gt.Size()));
  std::printf(
      "[kitti 00] fit at the GT stamps: position rms %.4f m, p99 %.4f m, max %.4f m; rotation p99 %.3f deg, "
      "max %.3f deg\n",
      rms, Percentile(position_m, 0.99), Percentile(position_m, 1.0), Percentile(rotation_deg, 0.99),
      Percentile(rotation_deg, 1.0));
  std::printf("[kitti 00] path %.2f m (GT %.2f m); |a| p99 %.2f m/s^2, max %.2f m/s^2\n", dense.PathLengthM(),
              gt.PathLengthM(), Percentile(accel_mps2, 0.99), Percentile(accel_mps2, 1.0));
  EXPECT_LT(rms, 0.02);
  EXPECT_LT(Percentile(position_m, 0.99), 0.04);
  EXPECT_LT(Percentile(position_m, 1.0), 0.15);
  EXPECT_LT(Percentile(rotation_deg, 0.99), 0.5);
  EXPECT_LT(Percentile(rotation_deg, 1.0), 1.0);
  EXPECT_NEAR(dense.PathLengthM() / gt.PathLengthM(), 1.0, 0.002);
  EXPECT_LT(Percentile(accel_mps2, 0.99), 5.0);  // car-like, not jitter turned into acceleration
  EXPECT_LT(Percentile(accel_mps2, 1.0), 15.0);
}

TEST(KittiTrajectory, Sequence00NoiseFreeImuIntegratesBackToTheFit) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  const SplineTrajectory spline = SplineTrajectory::FromPoses(ReadKittiGroundTruth(path));
  const ImuPreset preset = NoiseFree(ImuPresetByName("automotive-ins"));
  double worst_m = 0.0;
  for (double t0 = 5.0; t0 + 10.0 <= spline.EndTime(); t0 += 50.0) {
    Rng rng(1);
    const SynthesizedImu imu = SynthesizeImu(spline, preset, 200.0, t0, t0 + 10.0, 0, rng);
    const test::InertialState end = test::IntegrateImu(test::TrueState(spline, t0), imu.samples, 9.81);
    worst_m = std::max(worst_m, (end.p_world - test::TrueState(spline, t0 + 10.0).p_world).norm());
  }
  std::printf("[kitti 00] noise-free IMU, 10 s windows every 50 s: worst position error %.2e m\n", worst_m);
  EXPECT_LT(worst_m, 0.01);
}

}  // namespace
}  // namespace pgff::sim
