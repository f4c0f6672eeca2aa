// End to end on the simulator: the LIO pipeline tracks a simulated sequence and is deterministic.
#include "pgff/odometry/lio.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pgff/eval/metrics.h"
#include "pgff/sim/sequence.h"

namespace pgff {
namespace {

struct RunResult {
  Trajectory estimate, truth;
  int frames_with_pose = 0;
  double mean_iterations = 0;
  std::vector<FrameDiagnostics> diagnostics;  ///< of the frames with a pose
};

RunResult RunSimulated(const std::string& world, double duration_s, bool deskew, std::uint64_t seed,
                       bool lidar_only = false) {
  sim::SimulationParams sp;
  sp.world = world;
  sp.sensor = "vlp16";
  sp.duration_s = duration_s;
  sp.seed = seed;
  sim::SequenceSimulator simulator(sp);
  LioParams lp;
  lp.preprocess.deskew = deskew ? DeskewMode::kAuto : DeskewMode::kNone;
  lp.blind_m = 0.5;
  lp.lidar_only = lidar_only;
  LioOdometry lio(lp, sp.T_imu_lidar());
  const Trajectory gt = simulator.GroundTruthAtScanEnds();
  const auto& imu = simulator.imu().samples;
  std::size_t next_imu = 0;
  RunResult r;
  int iterations = 0;
  for (std::size_t i = 0; i < simulator.NumFrames(); ++i) {
    const Scan scan = simulator.SimulateFrame(i);
    ImuSamples window;
    while (next_imu < imu.size() && imu[next_imu].stamp_ns <= scan.EndStampNs()) window.push_back(imu[next_imu++]);
    const LioFrameOutput out = lio.ProcessFrame(scan, lidar_only ? ImuSamples{} : window, i);
    if (!out.has_pose) continue;
    r.estimate.Add(out.diagnostics.stamp_ns, out.state.T_world_imu());
    r.truth.Add(gt.stamps_ns[i], gt.poses[i]);
    ++r.frames_with_pose;
    iterations += out.diagnostics.iterations;
    r.diagnostics.push_back(out.diagnostics);
  }
  r.mean_iterations = static_cast<double>(iterations) / std::max(1, r.frames_with_pose);
  return r;
}

TEST(LioTest, TracksASimulatedOpenSequence) {
  const RunResult r = RunSimulated("open", 12.0, true, 3);
  ASSERT_GT(r.frames_with_pose, 100);
  const eval::AteResult ate = eval::ComputeAte(r.truth, r.estimate, eval::Alignment::kSe3);
  ASSERT_TRUE(ate.failure.empty()) << ate.failure;
  std::cout << "open 12 s: ATE rmse " << ate.statistics.rmse << " m over " << r.truth.PathLengthM()
            << " m, mean iterations " << r.mean_iterations << "\n";
  EXPECT_LT(ate.statistics.rmse, 0.15);
  EXPECT_LT(r.mean_iterations, 4.5);

  // frames.csv's pose sigmas: finite and positive on every frame with a pose; an update only adds
  // information, so the posterior is never wider than the prior (up to the iterate's tangent-space
  // correction of the rotation block), and the LiDAR narrows the position on most frames.
  std::vector<double> position_ratio;
  for (const FrameDiagnostics& d : r.diagnostics) {
    ASSERT_TRUE(std::isfinite(d.sigma_pos_m) && std::isfinite(d.prior_sigma_pos_m)) << "frame " << d.index;
    ASSERT_TRUE(std::isfinite(d.sigma_rot_deg) && std::isfinite(d.prior_sigma_rot_deg)) << "frame " << d.index;
    EXPECT_GT(d.sigma_pos_m, 0.0);
    EXPECT_LE(d.sigma_pos_m, d.prior_sigma_pos_m * (1 + 1e-9)) << "frame " << d.index;
    EXPECT_LE(d.sigma_rot_deg, d.prior_sigma_rot_deg * 1.001) << "frame " << d.index;
    if (d.iterations > 0) position_ratio.push_back(d.sigma_pos_m / d.prior_sigma_pos_m);
  }
  ASSERT_FALSE(position_ratio.empty());
  std::nth_element(position_ratio.begin(), position_ratio.begin() + position_ratio.size() / 2, position_ratio.end());
  const double median_ratio = position_ratio[position_ratio.size() / 2];
  std::cout << "median posterior / prior position sigma " << median_ratio << "\n";
  EXPECT_LT(median_ratio, 0.9);
}

// LiDAR-only mode (issue 10): the same sequence without its IMU, on the constant-velocity model.
TEST(LioTest, LidarOnlyTracksTheOpenSequenceWithoutItsImu) {
  const RunResult r = RunSimulated("open", 12.0, true, 3, /*lidar_only=*/true);
  ASSERT_EQ(r.frames_with_pose, 120);  // no IMU initialisation window: a pose from the first frame on
  const eval::AteResult ate = eval::ComputeAte(r.truth, r.estimate, eval::Alignment::kSe3);
  ASSERT_TRUE(ate.failure.empty()) << ate.failure;
  std::cout << "open 12 s LiDAR-only: ATE rmse " << ate.statistics.rmse << " m over " << r.truth.PathLengthM()
            << " m, mean iterations " << r.mean_iterations << "\n";
  // Measured 0.047 m; FAST-LIO2's plane fit without the line test gave 0.35 m here (map/params.h).
  EXPECT_LT(ate.statistics.rmse, 0.1);
}

TEST(LioTest, TwoRunsGiveIdenticalTrajectories) {
  const RunResult a = RunSimulated("corridor", 6.0, true, 4);
  const RunResult b = RunSimulated("corridor", 6.0, true, 4);
  ASSERT_EQ(a.estimate.Size(), b.estimate.Size());
  for (std::size_t i = 0; i < a.estimate.Size(); ++i) {
    ASSERT_EQ(a.estimate.poses[i].matrix(), b.estimate.poses[i].matrix()) << "pose " << i;
  }
}

}  // namespace
}  // namespace pgff
