#include "pgff/graph/keyframes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgff {
namespace {

Eigen::Isometry3d Pose(double x, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  return T;
}

TEST(KeyframeSelector, FirstPoseAndThresholdsMakeKeyframes) {
  KeyframeParams params;  // 1 m, 10 deg
  KeyframeSelector selector(params);
  EXPECT_TRUE(selector.IsKeyframe(Pose(5.0, 0.0)));  // first pose
  EXPECT_FALSE(selector.IsKeyframe(Pose(5.99, 0.0)));
  EXPECT_TRUE(selector.IsKeyframe(Pose(6.0, 0.0)));   // distance reached
  EXPECT_FALSE(selector.IsKeyframe(Pose(6.5, 9.9)));  // neither, measured from 6.0
  EXPECT_TRUE(selector.IsKeyframe(Pose(6.0, 10.0)));  // angle reached
  EXPECT_FALSE(selector.IsKeyframe(Pose(6.0, 15.0)));
  EXPECT_TRUE(selector.IsKeyframe(Pose(6.0, -0.1)));  // 10.1 deg the other way
  selector.Reset();
  EXPECT_TRUE(selector.IsKeyframe(Pose(6.0, -0.1)));
}

Scan TwoVoxelScan() {
  Scan scan;
  scan.start_stamp_ns = 1'000'000'000;
  // Voxel size 1: three points in voxel (0,0,0), one in (2,0,0), one non-finite.
  scan.points_lidar = {
      {0.1f, 0.1f, 0.1f}, {2.5f, 0.5f, 0.5f}, {0.3f, 0.3f, 0.3f}, {0.5f, 0.5f, 0.5f}, {NAN, 0.f, 0.f}};
  scan.intensity = {10.f, 50.f, 20.f, 30.f, 0.f};
  scan.time_offset_s = {0.01f, 0.02f, 0.03f, 0.05f, 0.f};
  return scan;
}

TEST(KeyframeScan, VoxelDownsamplingAveragesPointsAndKnownChannels) {
  const Scan scan = TwoVoxelScan();
  PointWeights weights;
  weights.weight = {2.0f, 4.0f};  // for scan points 2 and 1 only
  weights.surprise = {0.5f, 0.7f};
  weights.consensus = {1.0f, 0.25f};
  const std::vector<std::size_t> indices = {2, 1};
  KeyframeScanSource source{&scan, Eigen::Isometry3d::Identity(), &weights, &indices};
  source.T_body_lidar.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);  // lifts every point by 1 m

  const KeyframeScan kf = MakeKeyframeScan(source, 1.0);
  ASSERT_EQ(kf.Size(), 2u);
  EXPECT_EQ(kf.input_points, 5u);
  EXPECT_EQ(kf.dropped_points, 1u);
  EXPECT_EQ(kf.start_stamp_ns, scan.start_stamp_ns);
  // Key order: voxel x = 0 first.
  EXPECT_NEAR(kf.x[0], 0.3f, 1e-6);
  EXPECT_NEAR(kf.z[0], 1.3f, 1e-6);
  EXPECT_NEAR(kf.x[1], 2.5f, 1e-6);
  EXPECT_NEAR(kf.intensity[0], 20.0f, 1e-5);
  EXPECT_NEAR(kf.time_offset_s[0], 0.03f, 1e-6);
  // Weights: the mean over the points that have one; voxel 0 has only point 2.
  EXPECT_FLOAT_EQ(kf.weight[0], 2.0f);
  EXPECT_FLOAT_EQ(kf.weight[1], 4.0f);
  EXPECT_FLOAT_EQ(kf.consensus[1], 0.25f);
  EXPECT_EQ(kf.BytesUsed(), 2u * 8u * sizeof(float));
}

TEST(KeyframeScan, AbsentChannelsStayEmptyAndZeroVoxelKeepsAllPoints) {
  Scan scan = TwoVoxelScan();
  scan.intensity.clear();
  scan.time_offset_s.clear();
  const KeyframeScan kf = MakeKeyframeScan(KeyframeScanSource{&scan}, 0.0);
  EXPECT_EQ(kf.Size(), 4u);
  EXPECT_TRUE(kf.intensity.empty());
  EXPECT_TRUE(kf.weight.empty());
  EXPECT_EQ(kf.BytesUsed(), 4u * 3u * sizeof(float));
}

TEST(KeyframeStore, KeepsScansWithFrameIndicesAndCountsBytes) {
  const Scan scan = TwoVoxelScan();
  KeyframeParams params;
  params.scan_voxel_size_m = 1.0;
  KeyframeStore store(params);
  EXPECT_EQ(store.Add(KeyframeScanSource{&scan}, 4), 0);
  EXPECT_EQ(store.Add(KeyframeScanSource{&scan}, 9), 1);
  EXPECT_EQ(store.Size(), 2u);
  EXPECT_EQ(store.frame_index(1), 9u);
  EXPECT_EQ(store.BytesUsed(), store.scan(0).BytesUsed() + store.scan(1).BytesUsed());
  EXPECT_EQ(store.scan(1).Size(), 2u);
}

}  // namespace
}  // namespace pgff
