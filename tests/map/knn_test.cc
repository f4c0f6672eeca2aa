// LocalMap::KNearest against the brute-force oracle on random, structured and sparse clouds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "map_test_util.h"
#include "pgff/map/local_map.h"

namespace pgff::test {
namespace {

struct KnnCase {
  int k;
  double max_distance_m;
};
// The plane-fit case (5, 2.24), single neighbours, a radius inside one voxel, a large k, no radius at all.
const KnnCase kCases[] = {{5, 2.24}, {1, 1.0}, {5, 0.2}, {20, 1.5}, {8, 100.0}};

class KnnOracleTest : public testing::Test {
 protected:
  void Build(const std::vector<Eigen::Vector3d>& cloud, LocalMapParams params = LocalMapParams{}) {
    map_.emplace(params);
    map_->Insert(cloud);
    points_ = map_->Points();
    set_ = PointSet(points_);
    ASSERT_GT(points_.size(), 0u);
  }
  void Check(const Eigen::Vector3d& query) {
    for (const KnnCase& c : kCases)
      ExpectKnnMatchesBruteForce(*map_, points_, set_, query, c.k, c.max_distance_m);
  }

  std::optional<LocalMap> map_;
  std::vector<Eigen::Vector3d> points_;
  std::map<PointKey, int> set_;
};

TEST_F(KnnOracleTest, RandomCloudMatchesBruteForce) {
  Rng rng(11);
  const Eigen::Vector3d lo(-6, -6, -2), hi(6, 6, 2);
  Build(UniformCloud(rng, 20000, lo, hi));
  for (int i = 0; i < 300; ++i)
    Check(UniformIn(rng, lo - Eigen::Vector3d::Constant(1), hi + Eigen::Vector3d::Constant(1)));
}

TEST_F(KnnOracleTest, StructuredCloudMatchesBruteForce) {
  // A street corner: ground, two walls and dense clutter, queries on and off the surfaces.
  Rng rng(12);
  std::vector<Eigen::Vector3d> cloud =
      PlaneCloud(rng, 15000, Eigen::Vector3d::UnitZ(), 1.8, {0, 0, 0}, 8.0, 0.01);
  const std::vector<Eigen::Vector3d> wall1 =
      PlaneCloud(rng, 6000, Eigen::Vector3d(1, 0.3, 0).normalized(), -6.0, {6, 0, 0}, 4.0, 0.0);
  const std::vector<Eigen::Vector3d> wall2 =
      PlaneCloud(rng, 6000, Eigen::Vector3d::UnitY(), 5.0, {0, -5, 0}, 4.0, 0.02);
  const std::vector<Eigen::Vector3d> clutter = ClusterCloud(rng, 30, 200, 0.15, {-6, -4, -1.8}, {5, 4, 1});
  for (const auto* part : {&wall1, &wall2, &clutter}) cloud.insert(cloud.end(), part->begin(), part->end());
  Build(cloud);
  for (int i = 0; i < 200; ++i) Check(cloud[rng.UniformIndex(cloud.size())]);
  for (int i = 0; i < 200; ++i) Check(UniformIn(rng, {-8, -8, -3}, {8, 8, 3}));
}

TEST_F(KnnOracleTest, QueriesAtVoxelBordersMatchBruteForce) {
  Rng rng(13);
  LocalMapParams params;
  params.min_point_spacing_m = 0.0;  // also let points sit exactly on faces
  std::vector<Eigen::Vector3d> cloud = UniformCloud(rng, 8000, {-2, -2, -2}, {2, 2, 2});
  for (int i = 0; i < 500; ++i) {
    // Points on voxel faces, edges and corners.
    const Eigen::Vector3d grid(std::round(rng.Uniform(-4, 4)) * 0.5, std::round(rng.Uniform(-4, 4)) * 0.5,
                               rng.Uniform(-2, 2));
    cloud.push_back(grid);
  }
  Build(cloud, params);
  const double v = params.voxel_size_m;
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d q = UniformIn(rng, {-2, -2, -2}, {2, 2, 2});
    // Snap one, two or three coordinates to a face, optionally nudged by +-1e-9 m.
    const int snapped = 1 + static_cast<int>(rng.UniformIndex(3));
    for (int a = 0; a < snapped; ++a) q[a] = std::round(q[a] / v) * v;
    if (i % 3 == 1) q += Eigen::Vector3d::Constant(1e-9);
    if (i % 3 == 2) q -= Eigen::Vector3d::Constant(1e-9);
    Check(q);
  }
}

TEST_F(KnnOracleTest, SparseCloudSearchesOuterRings) {
  // Points 1.3 m apart: the 5 nearest neighbours lie several voxel rings away.
  Rng rng(14);
  std::vector<Eigen::Vector3d> cloud;
  for (int x = -5; x <= 5; ++x)
    for (int y = -5; y <= 5; ++y)
      for (int z = -2; z <= 2; ++z) cloud.emplace_back(1.3 * x + 0.01 * z, 1.3 * y, 1.3 * z + 0.02 * x);
  Build(cloud);
  for (int i = 0; i < 200; ++i) Check(UniformIn(rng, {-7, -7, -3}, {7, 7, 3}));
}

TEST_F(KnnOracleTest, KLargerThanAvailableReturnsAllWithinRadius) {
  const std::vector<Eigen::Vector3d> cloud = {{0.1, 0.1, 0.1},  {0.9, 0.2, 0.1},  {-1.4, 0.3, 0.2},
                                              {2.6, -1.1, 0.0}, {0.2, 3.7, -0.5}, {-5.0, -5.0, 5.0},
                                              {12.0, 0.0, 0.0}};
  Build(cloud);
  std::vector<Eigen::Vector3d> out;
  std::vector<double> d2;
  EXPECT_EQ(map_->KNearest({0, 0, 0}, 20, 1000.0, out, &d2), 7);
  EXPECT_NEAR(d2.back(), 144.0, 1e-9);
  EXPECT_EQ(map_->KNearest({0, 0, 0}, 100, 2.0, out, &d2), 3);  // |(-1.4, .3, .2)| = 1.45 < 2 < |(2.6,..)|
  EXPECT_EQ(map_->KNearest({0, 0, 0}, 100, std::numeric_limits<double>::infinity(), out), 7);
  for (const Eigen::Vector3d& q :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 30, 30), Eigen::Vector3d(-3, 1, 2)}) {
    for (int k : {3, 7, 8, 100}) {
      for (double r : {0.5, 3.0, 50.0}) ExpectKnnMatchesBruteForce(*map_, points_, set_, q, k, r);
    }
  }
}

TEST(KnnEdgeCases, EmptyMapNonFiniteQueryAndZeroK) {
  LocalMap map(LocalMapParams{});
  std::vector<Eigen::Vector3d> out(3);
  EXPECT_EQ(map.KNearest({0, 0, 0}, 5, 10.0, out), 0);
  EXPECT_TRUE(out.empty());
  map.Insert({{0.1, 0.2, 0.3}});
  EXPECT_EQ(map.KNearest({0, 0, 0}, 0, 10.0, out), 0);
  EXPECT_EQ(map.KNearest({std::nan(""), 0, 0}, 5, 10.0, out), 0);
  EXPECT_EQ(map.KNearest({0, 0, 0}, 5, -1.0, out), 0);
  ASSERT_EQ(map.KNearest({0, 0, 0}, 5, 10.0, out), 1);
  EXPECT_NEAR((out[0] - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.0, 1e-7);
  // The radius is inclusive.
  const double d = out[0].norm();
  EXPECT_EQ(map.KNearest({0, 0, 0}, 5, d, out), 1);
  EXPECT_EQ(map.KNearest({0, 0, 0}, 5, d * (1 - 1e-9), out), 0);
}

TEST(KnnEdgeCases, FarFromTheOriginKeepsSubMillimetrePrecision) {
  // Float offsets from voxel centres: precision does not degrade 100 km away.
  LocalMap map(LocalMapParams{});
  const Eigen::Vector3d base(1.0e5 + 0.123456789, -2.0e5 + 0.987654321, 42.5);
  map.Insert({base, base + Eigen::Vector3d(0.3, 0, 0)});
  std::vector<Eigen::Vector3d> out;
  ASSERT_EQ(map.KNearest(base + Eigen::Vector3d(0.01, 0, 0), 1, 1.0, out), 1);
  EXPECT_LT((out[0] - base).norm(), 1e-7);
}

}  // namespace
}  // namespace pgff::test
