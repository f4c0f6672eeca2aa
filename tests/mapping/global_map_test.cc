#include "pgff/mapping/global_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pgff {
namespace {

KeyframeScan ScanOf(std::vector<Eigen::Vector3f> points, TimeNs start_ns) {
  KeyframeScan s;
  s.start_stamp_ns = start_ns;
  for (const Eigen::Vector3f& p : points) {
    s.x.push_back(p.x());
    s.y.push_back(p.y());
    s.z.push_back(p.z());
  }
  return s;
}

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(GlobalMap, VoxelCentroidsAndAttributesFromTwoKeyframes) {
  GlobalMapParams params;
  params.voxel_size_m = 1.0;
  // Keyframe a at the origin, b shifted by +2 m in x: b's point lands in a's second voxel.
  KeyframeScan a = ScanOf({{0.2f, 0.2f, 0.2f}, {2.2f, 0.5f, 0.5f}}, 10'000'000'000);
  a.intensity = {10.f, 20.f};
  a.time_offset_s = {0.0f, 0.1f};
  a.weight = {1.0f, NAN};
  KeyframeScan b = ScanOf({{0.6f, 0.5f, 0.5f}}, 12'000'000'000);
  b.intensity = {40.f};
  b.time_offset_s = {0.05f};
  b.weight = {3.0f};

  GlobalMap map(params);
  map.Build({a, b}, {Eigen::Isometry3d::Identity(), Translation(2.0, 0.0, 0.0)});
  const AttributedCloud cloud = map.ToCloud();
  ASSERT_EQ(cloud.Size(), 2u);
  ASSERT_EQ(cloud.attributes.size(), 3u);  // intensity, time, weight (no surprise/consensus anywhere)
  EXPECT_EQ(cloud.attributes[0].name, "intensity");
  EXPECT_EQ(cloud.attributes[1].name, "time");
  EXPECT_EQ(cloud.attributes[2].name, "weight");
  EXPECT_TRUE(cloud.points[0].isApprox(Eigen::Vector3f(0.2f, 0.2f, 0.2f), 1e-6f));
  EXPECT_TRUE(cloud.points[1].isApprox(Eigen::Vector3f(2.4f, 0.5f, 0.5f), 1e-6f));
  EXPECT_FLOAT_EQ((*cloud.Find("intensity"))[1], 30.f);
  // Time from the sequence start (the first scan): (0 + 0.1 + 2 + 0.05) / 2.
  EXPECT_NEAR((*cloud.Find("time"))[1], 1.075f, 1e-6);
  // Weight: the mean over the points that have one.
  EXPECT_FLOAT_EQ((*cloud.Find("weight"))[1], 3.0f);
  EXPECT_FLOAT_EQ((*cloud.Find("weight"))[0], 1.0f);
  const GlobalMapStats stats = map.stats();
  EXPECT_EQ(stats.keyframes, 2u);
  EXPECT_EQ(stats.input_points, 3u);
  EXPECT_EQ(stats.voxels, 2u);
  EXPECT_EQ(stats.coarsenings, 0);
}

TEST(GlobalMap, WithoutWriteAttributesOnlyIntensityIsKept) {
  GlobalMapParams params;
  params.write_attributes = false;
  KeyframeScan a = ScanOf({{0.f, 0.f, 0.f}}, 0);
  a.intensity = {5.f};
  a.weight = {1.f};
  GlobalMap map(params);
  map.Add(a, Eigen::Isometry3d::Identity());
  const AttributedCloud cloud = map.ToCloud();
  ASSERT_EQ(cloud.attributes.size(), 1u);
  EXPECT_EQ(cloud.attributes[0].name, "intensity");
}

/// A 20 m x 20 m grid of points every 5 cm, as a few keyframes.
std::vector<KeyframeScan> DenseFloor(int keyframes) {
  std::vector<KeyframeScan> scans;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(-0.02f, 0.02f);
  for (int k = 0; k < keyframes; ++k) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 400; ++i) {
      for (int j = 0; j < 400; j += keyframes) {
        pts.emplace_back(-10.f + 0.05f * i, -10.f + 0.05f * (j + k), jitter(rng));
      }
    }
    KeyframeScan s = ScanOf(pts, k * 100'000'000);
    s.intensity.assign(s.Size(), static_cast<float>(k));
    scans.push_back(std::move(s));
  }
  return scans;
}

TEST(GlobalMap, MemoryBoundGrowsTheVoxelSizeAndMatchesADirectBuild) {
  const std::vector<KeyframeScan> scans = DenseFloor(4);
  const std::vector<Eigen::Isometry3d> poses(scans.size(), Eigen::Isometry3d::Identity());
  GlobalMapParams bounded;
  bounded.voxel_size_m = 0.1;
  bounded.max_points = 5000;  // 200 x 200 voxels at 0.1 m do not fit; 50 x 50 at 0.4 m do
  GlobalMap map(bounded);
  map.Build(scans, poses);
  const GlobalMapStats stats = map.stats();
  EXPECT_LE(stats.voxels, 5000u);
  EXPECT_EQ(stats.coarsenings, 2);
  EXPECT_DOUBLE_EQ(stats.voxel_size_m, 0.4);
  EXPECT_DOUBLE_EQ(stats.requested_voxel_size_m, 0.1);

  GlobalMapParams direct;
  direct.voxel_size_m = 0.4;
  GlobalMap reference(direct);
  reference.Build(scans, poses);
  const AttributedCloud a = map.ToCloud(), b = reference.ToCloud();
  ASSERT_EQ(a.Size(), b.Size());
  for (std::size_t i = 0; i < a.Size(); ++i) {
    ASSERT_LT((a.points[i] - b.points[i]).norm(), 1e-5f) << i;
    ASSERT_NEAR(a.attributes[0].values[i], b.attributes[0].values[i], 1e-5f) << i;
  }
}

TEST(GlobalMap, RebuildIsDeterministicAndFollowsCorrectedPoses) {
  const std::vector<KeyframeScan> scans = DenseFloor(3);
  GlobalMapParams params;
  std::vector<Eigen::Isometry3d> poses(scans.size(), Eigen::Isometry3d::Identity());
  GlobalMap map(params);
  map.Build(scans, poses);
  const AttributedCloud first = map.ToCloud();
  map.Build(scans, poses);
  const AttributedCloud again = map.ToCloud();
  ASSERT_EQ(first.Size(), again.Size());
  for (std::size_t i = 0; i < first.Size(); ++i) ASSERT_EQ(first.points[i], again.points[i]);

  // After a "loop closure" that lifts every keyframe by 5 m the map moves with it.
  for (auto& T : poses) T = Translation(0.0, 0.0, 5.0);
  map.Build(scans, poses);
  const AttributedCloud lifted = map.ToCloud();
  ASSERT_EQ(lifted.Size(), first.Size());
  for (std::size_t i = 0; i < first.Size(); ++i) {
    ASSERT_NEAR(lifted.points[i].z() - first.points[i].z(), 5.0f, 1e-5f);
  }
}

TEST(GlobalMap, NonFinitePointsAreCountedNotSilentlyDropped) {
  GlobalMap map(GlobalMapParams{});
  map.Add(ScanOf({{0.f, 0.f, 0.f}, {NAN, 0.f, 0.f}, {1e9f, 0.f, 0.f}}, 0), Eigen::Isometry3d::Identity());
  EXPECT_EQ(map.stats().dropped_points, 2u);
  EXPECT_EQ(map.stats().voxels, 1u);
}

TEST(MappingParams, DefaultsValidateAndZeroVoxelIsRejected) {
  EXPECT_TRUE(GlobalMapParams{}.Validate().empty());
  GlobalMapParams p;
  p.voxel_size_m = 0.0;
  ASSERT_EQ(p.Validate().size(), 1u);
  EXPECT_NE(p.Validate()[0].find("voxel_size_m"), std::string::npos);
}

}  // namespace
}  // namespace pgff
