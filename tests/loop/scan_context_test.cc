#include "pgff/loop/scan_context.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "synthetic_scene.h"

namespace pgff {
namespace {

using loop_test::PlanarPose;
using loop_test::Scene;

constexpr double kDeg = std::numbers::pi / 180.0;

Scene PlaceScene(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  scene.AddGround({-50, -50}, {50, 50}, 1.0);
  // Building-sized boxes, so structures span several sectors as they do in real scans.
  std::vector<loop_test::Box> boxes = loop_test::RandomBoxes(rng, {-40, -40}, {40, 40}, 40, 0.0, 0.0);
  for (loop_test::Box& b : boxes) b.size.head<2>() *= 2.5;
  scene.AddBoxes(boxes, 0.4);
  return scene;
}

std::vector<Eigen::Vector3f> ScanAt(const Scene& scene, const Eigen::Isometry3d& T_world_body,
                                    std::uint64_t seed) {
  Rng rng(seed);
  return scene.ScanFrom(T_world_body, 60.0, rng, 0.8, 0.02);
}

std::vector<Eigen::Vector3f> Yawed(const std::vector<Eigen::Vector3f>& points, double yaw_rad) {
  // The same scan seen from a body yawed by yaw_rad: p_query = Rz(-yaw) p_match.
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(static_cast<float>(-yaw_rad), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : points) out.push_back(R * p);
  return out;
}

TEST(ScanContextTest, YawedCopyMatchesWithTheRightShift) {
  const ScanContextParams params;
  const double yaw = 37.0 * kDeg;
  const std::vector<Eigen::Vector3f> scan = ScanAt(PlaceScene(1), PlanarPose(0, 0, 0), 10);
  const ScanContextDescriptor match = ComputeScanContext(scan, params);
  const ScanContextDescriptor query = ComputeScanContext(Yawed(scan, yaw), params);
  const ScanContextAlignment a = AlignScanContexts(query, match);
  EXPECT_GT(a.Similarity(), 0.95);
  const double sector = 2.0 * std::numbers::pi / params.num_sectors;
  EXPECT_NEAR(a.yaw_rad, yaw, sector);
  // The ring key ignores yaw.
  EXPECT_LT((query.ring_key - match.ring_key).norm(), 0.05 * match.ring_key.norm());
}

TEST(ScanContextTest, RescanFromAYawedPoseStillMatches) {
  // A new scan (other subsample, other noise) from the same place, yawed: what a real revisit gives.
  const ScanContextParams params;
  const Scene scene = PlaceScene(1);
  const double yaw = 37.0 * kDeg;
  const ScanContextDescriptor match = ComputeScanContext(ScanAt(scene, PlanarPose(0, 0, 0), 10), params);
  const ScanContextDescriptor query = ComputeScanContext(ScanAt(scene, PlanarPose(0, 0, yaw), 11), params);
  const ScanContextAlignment a = AlignScanContexts(query, match);
  EXPECT_GT(a.Similarity(), 0.85);
  EXPECT_NEAR(a.yaw_rad, yaw, 2.0 * std::numbers::pi / params.num_sectors);
}

TEST(ScanContextTest, NegativeYawIsWrappedIntoMinusPiPi) {
  const ScanContextParams params;
  const Scene scene = PlaceScene(2);
  const double yaw = -120.0 * kDeg;
  const ScanContextDescriptor match = ComputeScanContext(ScanAt(scene, PlanarPose(0, 0, 0), 12), params);
  const ScanContextDescriptor query = ComputeScanContext(ScanAt(scene, PlanarPose(0, 0, yaw), 13), params);
  const ScanContextAlignment a = AlignScanContexts(query, match);
  EXPECT_GT(a.Similarity(), 0.95);
  EXPECT_NEAR(a.yaw_rad, yaw, 2.0 * std::numbers::pi / params.num_sectors);
}

TEST(ScanContextTest, DifferentPlacesHaveLowSimilarity) {
  const ScanContextParams params;
  const ScanContextDescriptor a = ComputeScanContext(ScanAt(PlaceScene(3), PlanarPose(0, 0, 0), 14), params);
  const ScanContextDescriptor b = ComputeScanContext(ScanAt(PlaceScene(4), PlanarPose(0, 0, 0), 15), params);
  EXPECT_LT(AlignScanContexts(a, b).Similarity(), params.tau_init - 0.1);
}

TEST(ScanContextTest, EmptyBinsAreZeroAndHeightsAreOffset) {
  ScanContextParams params;
  params.num_rings = 2;
  params.num_sectors = 4;
  params.max_radius_m = 10.0;
  // One point at range 7 (ring 1), azimuth 45 deg (sector 2 of [-180, 180)), height -1.5.
  const std::vector<Eigen::Vector3f> points = {{4.95f, 4.95f, -1.5f}};
  const ScanContextDescriptor d = ComputeScanContext(points, params);
  EXPECT_FLOAT_EQ(d.bins(1, 2), 0.5f);
  EXPECT_FLOAT_EQ(d.bins.sum(), 0.5f);
  EXPECT_FLOAT_EQ(d.ring_key(1), 0.125f);
}

TEST(ScanContextTest, GravityAlignmentKeepsYawAndRemovesTilt) {
  const Eigen::Matrix3d R_world_body =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d R_G_body = GravityAlignedRotation(R_world_body);
  const Eigen::Matrix3d R_world_G = R_world_body * R_G_body.transpose();
  EXPECT_NEAR((R_world_G - Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 0.0,
              1e-9);
}

TEST(ScanContextDatabaseTest, FindsTheRevisitAndExcludesRecentKeyframes) {
  ScanContextParams params;
  params.exclude_recent_keyframes = 2;
  params.num_candidates = 3;
  ScanContextDatabase database(params);
  for (int id = 0; id < 5; ++id) {
    database.Add(id, ComputeScanContext(ScanAt(PlaceScene(20 + id), PlanarPose(0, 0, 0), 30 + id), params));
  }
  // Keyframe 5 revisits place 1 (yawed 90 deg); keyframes 3 and 4 are too recent.
  const ScanContextDescriptor query =
      ComputeScanContext(ScanAt(PlaceScene(21), PlanarPose(0, 0, 90 * kDeg), 40), params);
  const std::vector<ScanContextCandidate> candidates = database.Query(query, 5);
  ASSERT_EQ(candidates.size(), 3u);
  EXPECT_EQ(candidates.front().match_keyframe, 1);
  EXPECT_GT(candidates.front().similarity, 0.9);
  EXPECT_NEAR(candidates.front().yaw_rad, 90 * kDeg, 6 * kDeg);
  for (const ScanContextCandidate& c : candidates) EXPECT_LT(c.match_keyframe, 3);
  EXPECT_TRUE(database.Query(query, 2).empty());
}

}  // namespace
}  // namespace pgff
