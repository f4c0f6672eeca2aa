#include "pgff/graph/keyframes.h"

#include <gtest/gtest.h>

#include <algorithm>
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
  KeyframeScan buffer;
  const std::size_t first_bytes = store.Get(0, buffer).BytesUsed();
  EXPECT_EQ(store.BytesUsed(), first_bytes + store.Get(1, buffer).BytesUsed());
  EXPECT_EQ(store.Get(1, buffer).Size(), 2u);
  EXPECT_EQ(store.SpilledScans(), 0u);  // the default budget holds them
}

// Scans of different sizes, each point's channels distinct, so a scan read back from the wrong offset,
// with a wrong channel order or length, differs from the one stored.
Scan NumberedScan(int n) {
  Scan scan;
  scan.start_stamp_ns = 1'000'000 * n;
  for (int i = 0; i < 50 + 7 * n; ++i) {
    scan.points_lidar.emplace_back(float(i), float(n), 0.5f * float(i + n));
    scan.intensity.push_back(float(100 * n + i));
    scan.time_offset_s.push_back(1e-4f * float(i));
  }
  return scan;
}

TEST(KeyframeStore, ScansBeyondTheMemoryBudgetSpillAndReadBackUnchanged) {
  KeyframeParams unbounded;
  unbounded.scan_voxel_size_m = 0.0;
  unbounded.store_memory_mb = 0.0;
  KeyframeParams bounded = unbounded;
  bounded.store_memory_mb = 4.0 * 1024 / (1024.0 * 1024.0);  // 4 KB: a few scans
  KeyframeStore all_in_memory(unbounded), spilling(bounded);
  for (int n = 0; n < 20; ++n) {
    const Scan scan = NumberedScan(n);
    all_in_memory.Add(KeyframeScanSource{&scan}, std::size_t(n));
    spilling.Add(KeyframeScanSource{&scan}, std::size_t(n));
    EXPECT_LE(spilling.BytesUsed(), std::max<std::size_t>(4096, spilling.Latest().BytesUsed()));
    EXPECT_EQ(spilling.Latest().Size(), std::size_t(50 + 7 * n));  // the newest stays in memory
  }
  EXPECT_EQ(all_in_memory.SpilledScans(), 0u);
  EXPECT_GE(spilling.SpilledScans(), 15u);
  EXPECT_GT(spilling.SpilledBytes(), 15u * 50u * 5u * sizeof(float));
  KeyframeScan a_buffer, b_buffer;
  for (int id = 0; id < 20; ++id) {
    const KeyframeScan& a = all_in_memory.Get(id, a_buffer);
    const KeyframeScan& b = spilling.Get(id, b_buffer);
    EXPECT_EQ(b.start_stamp_ns, a.start_stamp_ns) << id;
    EXPECT_EQ(b.input_points, a.input_points) << id;
    EXPECT_EQ(b.x, a.x) << id;
    EXPECT_EQ(b.y, a.y) << id;
    EXPECT_EQ(b.z, a.z) << id;
    EXPECT_EQ(b.intensity, a.intensity) << id;
    EXPECT_EQ(b.time_offset_s, a.time_offset_s) << id;
    EXPECT_TRUE(b.weight.empty()) << id;
    EXPECT_EQ(spilling.frame_index(id), std::size_t(id));
  }
}

}  // namespace
}  // namespace pgff
