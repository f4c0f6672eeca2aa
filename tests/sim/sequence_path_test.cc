// Sequences that follow a poses file (SimulationParams::trajectory_file): 10 s of KITTI 00's ground truth
// with an HDL-64E in a street built along it, and the same motion read back from a TUM file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pgff/common/error.h"
#include "pgff/eval/align.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/lie/so3.h"
#include "pgff/sim/kitti_trajectory.h"
#include "pgff/sim/sequence.h"
#include "shared_data.h"
#include "worlds_test_util.h"

namespace pgff::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

SimulationParams KittiParams(const std::filesystem::path& poses, const std::string& world) {
  SimulationParams p;
  p.world = world;
  p.sensor = "hdl64";
  p.imu_preset = "automotive-ins";
  p.trajectory_file = poses.string();
  p.duration_s = 10.0;
  p.seed = 5;
  return p;
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

// The simulated LiDAR is KITTI's Velodyne: its poses at the scan ends are the README's LiDAR poses
// L_k = Tr^-1 T_k Tr (frame k + 1 ends sweep k) in the levelled z-up world, up to the C2 fit of the poses
// (rms 7 mm, p99 2.8 cm on the whole of sequence 00, kitti_motion_test.cc).
TEST(SequenceFromPosesTest, KittiGroundTruthBecomesTheLidarTrajectory) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  const SimulationParams params = KittiParams(path, "open");
  SequenceSimulator simulator(params);
  ASSERT_EQ(simulator.NumFrames(), 100u);
  EXPECT_TRUE(simulator.vehicle());
  const Trajectory camera = pgff::ReadKitti(path);
  const Eigen::Isometry3d Tr = KittiVeloToCam0Seq00To02();
  const Trajectory gt = simulator.GroundTruthAtScanEnds();
  std::vector<Eigen::Vector3d> lidar_sim, lidar_kitti;
  std::vector<Eigen::Isometry3d> L_sim, L_kitti;
  for (std::size_t i = 0; i < gt.Size(); ++i) {
    L_sim.push_back(gt.poses[i] * params.T_imu_lidar());
    L_kitti.push_back(Tr.inverse() * camera.poses[i + 1] * Tr);
    lidar_sim.push_back(L_sim.back().translation());
    lidar_kitti.push_back(L_kitti.back().translation());
  }
  // One rigid transform takes the simulated world to KITTI's LiDAR frame 0 ...
  const auto align = eval::Umeyama(lidar_sim, lidar_kitti, false);
  ASSERT_TRUE(align);
  std::vector<double> residual_m;
  for (std::size_t i = 0; i < lidar_sim.size(); ++i)
    residual_m.push_back(((*align) * lidar_sim[i] - lidar_kitti[i]).norm());
  // ... and it is the documented one: R_world_lidar0 = R_sim(k) R_kitti(k)^T at every k is the LiDAR's axes
  // at frame 0 up to the levelling tilt (2.6 deg on 00, no yaw); the body is at the origin at time 0.
  const Eigen::Matrix3d R_world_lidar0 = L_sim.front().linear() * L_kitti.front().linear().transpose();
  double spread_deg = 0.0;
  for (std::size_t i = 0; i < L_sim.size(); ++i) {
    const Eigen::Matrix3d R = L_sim[i].linear() * L_kitti[i].linear().transpose();
    spread_deg = std::max(spread_deg, lie::LogSO3(R_world_lidar0.transpose() * R).norm() * kRadToDeg);
  }
  const double tilt_deg = lie::LogSO3(R_world_lidar0).norm() * kRadToDeg;
  const double yaw_deg = std::atan2(R_world_lidar0(1, 0), R_world_lidar0(0, 0)) * kRadToDeg;
  const double origin_m = simulator.trajectory().Evaluate(0.0).p_world_body.norm();
  // Relative motion over 1 s (about 10 m) directly, without any alignment.
  std::vector<double> relative_m;
  for (std::size_t i = 0; i + 10 < L_sim.size(); ++i) {
    const Eigen::Isometry3d d_sim = L_sim[i].inverse() * L_sim[i + 10],
                            d_kitti = L_kitti[i].inverse() * L_kitti[i + 10];
    relative_m.push_back((d_sim.translation() - d_kitti.translation()).norm());
  }
  std::printf(
      "[kitti 00, 10 s] LiDAR positions vs KITTI after SE(3) alignment: p99 %.4f m, max %.4f m; world from "
      "LiDAR 0: tilt %.2f deg, yaw %.3f deg, spread %.3f deg; body at t=0 %.4f m from the origin; 1 s "
      "relative "
      "motion error max %.4f m\n",
      Percentile(residual_m, 0.99), Percentile(residual_m, 1.0), tilt_deg, yaw_deg, spread_deg, origin_m,
      Percentile(relative_m, 1.0));
  EXPECT_LT(Percentile(residual_m, 0.99), 0.04);
  EXPECT_LT(Percentile(residual_m, 1.0), 0.15);
  EXPECT_LT(tilt_deg, 3.5);
  EXPECT_LT(std::abs(yaw_deg), 1.0);
  EXPECT_LT(spread_deg, 0.5);
  EXPECT_LT(origin_m, 0.04);
  EXPECT_LT(Percentile(relative_m, 1.0), 0.08);
  EXPECT_EQ(simulator.world().segments.front().label, "open");
}

// Nothing of the street comes within the vehicle clearance of the trajectory, and the HDL-64E sees the
// street.
TEST(SequenceFromPosesTest, KittiStreetKeepsClearAndIsSeen) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  const SimulationParams params = KittiParams(path, "open");
  SequenceSimulator simulator(params);
  const test::BruteMesh brute(simulator.world().mesh);
  double min_lidar_m = 1e9, min_above_m = 1e9;
  for (double t = 0.0; t <= 10.0; t += 0.1) {
    const Eigen::Isometry3d T_world_lidar =
        simulator.trajectory().Evaluate(t).T_world_body() * params.T_imu_lidar();
    const Eigen::Vector3d lidar = T_world_lidar.translation();
    // The ground is 1.73 m below the LiDAR; 1.3 m higher, nothing may be within the 2.5 m clearance either.
    min_lidar_m = std::min(min_lidar_m, brute.Distance(lidar, 3.0));
    min_above_m = std::min(min_above_m, brute.Distance(lidar + Eigen::Vector3d(0, 0, 1.3), 3.0));
  }
  std::printf("[kitti 00 street] LiDAR to the mesh >= %.3f m; 1.3 m above it >= %.3f m\n", min_lidar_m,
              min_above_m);
  EXPECT_GT(min_lidar_m, 1.6);
  EXPECT_GT(min_above_m, 2.4);
  for (std::size_t i : {0ul, 50ul, 99ul}) {
    const Scan scan = simulator.SimulateFrame(i);
    std::printf("[kitti 00 street] HDL-64E frame %zu: %zu points\n", i, scan.Size());
    EXPECT_GT(scan.Size(), 20000u) << "frame " << i;
  }
}

// Every kind of scenery builds along the real drive, with moving objects, and keeps the LiDAR clear.
TEST(SequenceFromPosesTest, EveryKindLinesTheKittiDrive) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  for (const std::string& kind : WorldKinds()) {
    SimulationParams params = KittiParams(path, kind);
    params.duration_s = 30.0;
    params.world_params.num_dynamic = 3;
    SequenceSimulator simulator(params);
    ASSERT_EQ(simulator.NumFrames(), 300u) << kind;
    EXPECT_EQ(simulator.world().dynamic_objects.size(), 3u) << kind;
    const auto segments = simulator.SegmentsAsFrames();
    ASSERT_FALSE(segments.empty()) << kind;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      EXPECT_LE(segments[k].first, segments[k].last) << kind;
      EXPECT_LT(segments[k].last, simulator.NumFrames()) << kind;
      if (k > 0) {
        EXPECT_GE(segments[k].first, segments[k - 1].last) << kind;
      }
    }
    if (kind == "corridor") {
      EXPECT_TRUE(std::any_of(segments.begin(), segments.end(),
                              [](const auto& s) { return s.label == "degenerate"; }));
    }
    const test::BruteMesh brute(simulator.world().mesh);
    double min_m = 1e9;
    for (double t = 0.0; t <= 30.0; t += 0.25) {
      const Eigen::Vector3d lidar =
          (simulator.trajectory().Evaluate(t).T_world_body() * params.T_imu_lidar()).translation();
      min_m = std::min(min_m, brute.Distance(lidar + Eigen::Vector3d(0, 0, 1.3), 3.0));
    }
    EXPECT_GT(min_m, 2.4) << kind;
    EXPECT_GT(simulator.SimulateFrame(150).Size(), 20000u) << kind;
  }
}

// A TUM file of body poses is followed as it is: the sequence's own ground truth, written as TUM and
// simulated again, gives the same motion.
TEST(SequenceFromPosesTest, TumBodyPosesAreFollowedAsTheyAre) {
  PGFF_REQUIRE_SHARED_DATA(path, "trajectories/kitti_gt/00.txt");
  SimulationParams params = KittiParams(path, "corridor");
  params.duration_s = 8.0;
  SequenceSimulator kitti(params);
  const auto dir = pgff::test::MakeTempDir("simtum");
  pgff::WriteTum(dir / "body.txt", kitti.GroundTruthAtImuRate());
  params.trajectory_file = (dir / "body.txt").string();
  params.duration_s = 6.0;
  SequenceSimulator tum(params);
  EXPECT_EQ(tum.NumFrames(), 60u);
  EXPECT_TRUE(tum.vehicle());  // decided by its speed: ~10 m/s
  double worst_m = 0.0, worst_deg = 0.0;
  for (double t = 0.5; t <= 5.5; t += 0.05) {
    const BodyKinematics a = kitti.trajectory().Evaluate(t), b = tum.trajectory().Evaluate(t);
    worst_m = std::max(worst_m, (a.p_world_body - b.p_world_body).norm());
    worst_deg =
        std::max(worst_deg, lie::LogSO3(a.R_world_body.transpose() * b.R_world_body).norm() * kRadToDeg);
  }
  EXPECT_LT(worst_m, 0.005);
  EXPECT_LT(worst_deg, 0.05);
  std::filesystem::remove_all(dir);
}

TEST(SequenceFromPosesTest, MissingFileIsAnInputError) {
  SimulationParams p;
  p.trajectory_file = "/nonexistent/poses.txt";
  EXPECT_THROW(SequenceSimulator simulator(p), InputError);
}

}  // namespace
}  // namespace pgff::sim
