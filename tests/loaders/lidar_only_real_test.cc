// LiDAR-only mode on real HDL-64E scans (issue 10): the KITTI 00 pair 94/95 against its ground truth, and
// the six consecutive scans of data/README.md, run forward and backward.
#include <gtest/gtest.h>

#include "loader_fixtures.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/odometry/lio.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

LioParams LidarOnlyParams() {
  LioParams p;
  p.lidar_only = true;
  p.blind_m = 2.0;  // the hdl64 preset
  return p;
}

std::vector<Frame> ReadAll(const std::filesystem::path& input) {
  auto source = OpenSequence(input);
  std::vector<Frame> frames;
  while (auto f = source->Next()) frames.push_back(std::move(*f));
  return frames;
}

// Poses of the frames in the given order; the body is the LiDAR (no IMU, no extrinsic).
std::vector<Eigen::Isometry3d> Track(const std::vector<Frame>& frames,
                                     const std::vector<std::size_t>& order) {
  LioOdometry lio(LidarOnlyParams(), Eigen::Isometry3d::Identity());
  std::vector<Eigen::Isometry3d> poses;
  TimeNs stamp = 0;
  for (std::size_t k : order) {
    Scan scan = frames[k].scan;
    scan.start_stamp_ns = stamp;  // increasing time whatever the order (backward replays the scans)
    stamp += 100'000'000;
    const LioFrameOutput out = lio.ProcessFrame(scan, {}, k);
    EXPECT_TRUE(out.has_pose);
    poses.push_back(out.state.T_world_imu());
  }
  return poses;
}

TEST(LidarOnlyRealTest, Kitti00Pair94To95IsWithin3cmOfTheGroundTruth) {
  PGFF_REQUIRE_SHARED_DATA(data, "scans/kitti00_94_95/000094.bin");
  const auto frames = ReadAll(test::MakeKitti00Pair(data.parent_path().parent_path().parent_path()));
  ASSERT_EQ(frames.size(), 2u);
  const auto poses = Track(frames, {0, 1});
  const Eigen::Isometry3d T_gt = frames[0].T_world_body_gt->inverse() * *frames[1].T_world_body_gt;
  const Eigen::Isometry3d T_est = poses[0].inverse() * poses[1];
  const double error_m = (T_est.translation() - T_gt.translation()).norm();
  RecordProperty("error_m", std::to_string(error_m));
  std::cout << "KITTI 00 94->95 LiDAR-only: estimated " << T_est.translation().transpose() << " m, truth "
            << T_gt.translation().transpose() << " m, error " << error_m << " m\n";
  EXPECT_LT(error_m, 0.03);
  EXPECT_LT(Eigen::AngleAxisd(T_gt.linear().transpose() * T_est.linear()).angle(), 0.2 * M_PI / 180.0);
}

TEST(LidarOnlyRealTest, SixHdl64ScansGiveASmoothTrackThatBackwardRetraces) {
  PGFF_REQUIRE_SHARED_DATA(dir, "scans/hdl64_consecutive6");
  const auto frames = ReadAll(dir);
  ASSERT_EQ(frames.size(), 6u);
  const auto fwd = Track(frames, {0, 1, 2, 3, 4, 5});
  const auto bwd = Track(frames, {5, 4, 3, 2, 1, 0});
  for (std::size_t k = 0; k + 1 < 6; ++k) {
    const Eigen::Isometry3d step = fwd[k].inverse() * fwd[k + 1];
    // The same step (pose of frame k+1 in frame k) from the backward run, where frame j is entry 5 - j.
    const Eigen::Isometry3d back = bwd[5 - k].inverse() * bwd[4 - k];
    const double step_m = step.translation().norm();
    std::cout << "step " << k << ": " << step_m << " m, forward vs backward "
              << (step.inverse() * back).translation().norm() << " m\n";
    EXPECT_GT(step_m, 0.5) << "step " << k;  // data/README.md: about 0.7 m per frame
    EXPECT_LT(step_m, 0.9) << "step " << k;
    EXPECT_LT((step.inverse() * back).translation().norm(), 0.03) << "step " << k << " forward vs backward";
    if (k > 0) {
      const double previous_m = (fwd[k - 1].inverse() * fwd[k]).translation().norm();
      EXPECT_LT(std::abs(step_m - previous_m), 0.1) << "smooth: step " << k;
    }
  }
}

}  // namespace
}  // namespace pgff::loaders
