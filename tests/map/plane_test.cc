// FitPlane (FAST-LIO2's esti_plane on the map's neighbours) and PlaneAt (per-voxel statistics).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "map_test_util.h"
#include "pgff/map/local_map.h"

namespace pgff::test {
namespace {

// A tilted plane far from the origin: n . p + d = 0 through c0.
const Eigen::Vector3d kNormal = Eigen::Vector3d(0.3, -0.5, 0.81).normalized();
const Eigen::Vector3d kC0(40.0, -25.0, 3.0);
const double kOffset = -kNormal.dot(kC0);

// Noise-free: the map stores float offsets from voxel centres (error <= 1.5e-8 m), and 5 neighbours span
// ~0.2 m, so the fitted normal is off by ~1e-7 rad at most.
constexpr double kNoiseFreeNormalTol = 1e-6;

/// FAST-LIO2's convention: offset = 1 / |n'| > 0, so the reference plane is flipped to a positive offset.
std::pair<Eigen::Vector3d, double> PositiveOffset(const Eigen::Vector3d& n, double d) {
  return d < 0 ? std::pair{Eigen::Vector3d(-n), -d} : std::pair{n, d};
}

/// FAST-LIO2's plane model (5 neighbours, no line test: examples/config/fastlio2-planes.yaml), which the
/// FitPlane tests below pin down; the defaults differ only in those two values.
LocalMapParams FastLio2PlaneParams() {
  LocalMapParams p;
  p.knn = 5;
  p.min_plane_spread_ratio = 0.0;
  return p;
}

TEST(FitPlane, RecoversNoiseFreeTiltedPlane) {
  Rng rng(31);
  LocalMap map(FastLio2PlaneParams());
  map.Insert(PlaneCloud(rng, 20000, kNormal, kOffset, kC0, 3.0, 0.0));
  const auto [n_ref, d_ref] = PositiveOffset(kNormal, kOffset);
  const std::vector<Eigen::Vector3d> queries = PlaneCloud(rng, 300, kNormal, kOffset, kC0, 2.0, 0.03);
  for (const Eigen::Vector3d& q : queries) {
    const PlaneFit fit = map.FitPlane(q, 0.1);
    ASSERT_TRUE(fit.valid) << q.transpose();
    EXPECT_EQ(fit.num_points, 5);
    EXPECT_LT((fit.normal_world - n_ref).norm(), kNoiseFreeNormalTol);
    // The offset is n . p over a lever arm |p| ~ 47 m, so it inherits the normal's error times that.
    EXPECT_NEAR(fit.offset, d_ref, kNoiseFreeNormalTol * kC0.norm());
    EXPECT_LT(fit.max_abs_residual_m, 1e-6);
    // The residual the IEKF uses: the query's distance to the plane.
    EXPECT_NEAR(fit.normal_world.dot(q) + fit.offset, n_ref.dot(q) + d_ref, 1e-6);
  }
}

TEST(FitPlane, NoisyPlaneIsAcceptedWithSmallNormalError) {
  Rng rng(32);
  LocalMap map(FastLio2PlaneParams());
  map.Insert(PlaneCloud(rng, 20000, kNormal, kOffset, kC0, 3.0, 0.01));
  int valid = 0;
  double angle_sum = 0.0;
  const std::vector<Eigen::Vector3d> queries = PlaneCloud(rng, 300, kNormal, kOffset, kC0, 2.0, 0.0);
  for (const Eigen::Vector3d& q : queries) {
    const PlaneFit fit = map.FitPlane(q, 0.1);
    if (!fit.valid) continue;
    ++valid;
    angle_sum += std::acos(std::min(1.0, std::abs(fit.normal_world.dot(kNormal))));
  }
  EXPECT_GE(valid, 290);
  // 1 cm noise over ~0.2 m neighbourhoods: a few degrees.
  EXPECT_LT(angle_sum / valid, 0.1);
}

TEST(FitPlane, RejectsEdgeBetweenTwoPlanes) {
  // A wall x = 10 meeting the ground z = -1.8, both sampled every 0.3 m; the query sits on the edge.
  // (At 0.2 m sampling the best-fit diagonal plane stays within ~0.095 m of the 5 neighbours and passes
  // FAST-LIO2's 0.1 m check: the check rejects corners only at the scale of the threshold.)
  LocalMap map(FastLio2PlaneParams());
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i <= 14; ++i) {
    for (int j = -14; j <= 14; ++j) {
      cloud.emplace_back(10.0, 0.3 * j, -1.8 + 0.3 * i);
      if (i > 0) cloud.emplace_back(10.0 - 0.3 * i, 0.3 * j, -1.8);
    }
  }
  map.Insert(cloud);
  for (double y : {-1.0, -0.33, 0.05, 0.5, 1.4}) {
    const PlaneFit fit = map.FitPlane({9.95, y, -1.75}, 0.1);
    EXPECT_EQ(fit.num_points, 5);
    EXPECT_FALSE(fit.valid) << "y = " << y << " residual " << fit.max_abs_residual_m;
    EXPECT_GT(fit.max_abs_residual_m, 0.1);
  }
  // Control: the same sampling on the wall alone fits.
  const PlaneFit wall = map.FitPlane({10.0, 0.05, 0.5}, 0.1);
  EXPECT_TRUE(wall.valid);
  EXPECT_LT(wall.max_abs_residual_m, 1e-6);
}

TEST(FitPlane, RejectsCornerOfThreePlanes) {
  // Two walls x = 10 and y = 3 and the ground z = -1.8, sampled every 0.3 m; queries near the corner.
  LocalMap map(FastLio2PlaneParams());
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i <= 14; ++i) {
    for (int j = 0; j <= 14; ++j) {
      cloud.emplace_back(10.0, 3.0 - 0.3 * j, -1.8 + 0.3 * i);
      if (j > 0) cloud.emplace_back(10.0 - 0.3 * j, 3.0, -1.8 + 0.3 * i);
      if (i > 0 && j > 0) cloud.emplace_back(10.0 - 0.3 * i, 3.0 - 0.3 * j, -1.8);
    }
  }
  map.Insert(cloud);
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(9.95, 2.95, -1.75), Eigen::Vector3d(9.9, 2.9, -1.7),
                                   Eigen::Vector3d(10.0, 3.0, -1.8)}) {
    const PlaneFit fit = map.FitPlane(q, 0.1);
    EXPECT_EQ(fit.num_points, 5);
    EXPECT_FALSE(fit.valid) << q.transpose() << " residual " << fit.max_abs_residual_m;
  }
}

TEST(FitPlane, RejectsNeighboursFromTwoParallelPlanes) {
  // Two floors 0.6 m apart; around each query, a triangle (side 0.4 m) on each floor, the upper one turned
  // by 60 deg, all six points 0.38 m from the query: the 5 nearest hold a full triangle of one floor, which
  // pins any plane within 0.1 m to near-horizontal, and two points of the other floor 0.6 m off it.
  // (Not a random sampling: when the 5 neighbours happen to line up on both floors, a steep plane passes
  // within 0.1 m of them; FAST-LIO2's check shares this blind spot, which is why the IEKF gates residuals.)
  LocalMap map(FastLio2PlaneParams());
  const double r = 0.4 / std::sqrt(3.0);
  std::vector<Eigen::Vector3d> cloud, queries;
  for (int cell = 0; cell < 5; ++cell) {
    const Eigen::Vector3d q(4.0 + 2.0 * cell, 0.5 * cell, -0.7);
    queries.push_back(q);
    for (int v = 0; v < 3; ++v) {
      const double a = 2.0 * std::numbers::pi * v / 3.0 + 0.3 * cell;
      cloud.push_back(q + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), -0.3));
      cloud.push_back(q + Eigen::Vector3d(r * std::cos(a + std::numbers::pi / 3),
                                          r * std::sin(a + std::numbers::pi / 3), 0.3));
    }
  }
  map.Insert(cloud);
  for (const Eigen::Vector3d& q : queries) {
    const PlaneFit fit = map.FitPlane(q, 0.1);
    EXPECT_EQ(fit.num_points, 5);
    EXPECT_FALSE(fit.valid) << q.transpose() << " residual " << fit.max_abs_residual_m;
    EXPECT_GT(fit.max_abs_residual_m, 0.15);
  }
}

TEST(FitPlane, RejectsTooFewNeighbours) {
  LocalMap map(FastLio2PlaneParams());
  map.Insert({{5.0, 0.0, -1.0}, {5.3, 0.0, -1.0}, {5.0, 0.3, -1.0}, {5.3, 0.3, -1.0}});
  PlaneFit fit = map.FitPlane({5.1, 0.1, -1.0}, 0.1);
  EXPECT_FALSE(fit.valid);
  EXPECT_EQ(fit.num_points, 4);
  // A fifth point on the plane but beyond max_neighbour_distance_m (2.24 m) does not count.
  map.Insert({{8.0, 0.1, -1.0}});
  fit = map.FitPlane({5.1, 0.1, -1.0}, 0.1);
  EXPECT_FALSE(fit.valid);
  EXPECT_EQ(fit.num_points, 4);
  // Within reach it does.
  map.Insert({{6.5, 0.1, -1.0}});
  fit = map.FitPlane({5.1, 0.1, -1.0}, 0.1);
  EXPECT_TRUE(fit.valid);
  EXPECT_EQ(fit.num_points, 5);
  EXPECT_LT((fit.normal_world - Eigen::Vector3d::UnitZ()).norm(), 1e-6);
  EXPECT_NEAR(fit.offset, 1.0, 1e-6);
}

TEST(FitPlane, BatchEqualsSequential) {
  Rng rng(34);
  LocalMap map(FastLio2PlaneParams());
  map.Insert(PlaneCloud(rng, 20000, kNormal, kOffset, kC0, 3.0, 0.02));
  const std::vector<Eigen::Vector3d> queries =
      UniformCloud(rng, 3000, kC0 - Eigen::Vector3d::Constant(3), kC0 + Eigen::Vector3d::Constant(3));
  const std::vector<PlaneFit> batch = map.FitPlanes(queries, 0.1);
  ASSERT_EQ(batch.size(), queries.size());
  int valid = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const PlaneFit single = map.FitPlane(queries[i], 0.1);
    ASSERT_EQ(batch[i].valid, single.valid);
    ASSERT_EQ(batch[i].normal_world, single.normal_world);
    ASSERT_EQ(batch[i].offset, single.offset);
    valid += single.valid;
  }
  EXPECT_GT(valid, 100);
}

TEST(PlaneAt, NormalMatchesThePlane) {
  Rng rng(35);
  LocalMap map(FastLio2PlaneParams());
  map.Insert(PlaneCloud(rng, 20000, kNormal, kOffset, kC0, 3.0, 0.0));
  int checked = 0;
  const std::vector<Eigen::Vector3d> points = map.Points();
  for (const Eigen::Vector3d& p : points) {
    const std::optional<VoxelPlane> plane = map.PlaneAt(p);
    if (!plane || plane->planarity < 0.05) continue;
    ++checked;
    // Sign convention: the largest component of the normal is positive (here z).
    EXPECT_LT((plane->normal_world - kNormal).norm(), 1e-5);
    EXPECT_LT(plane->thickness_m, 1e-6);
    EXPECT_LT(std::abs(plane->SignedDistance(p)), 1e-6);
    EXPECT_NEAR(kNormal.dot(plane->mean_world) + kOffset, 0.0, 1e-6);
  }
  // Voxels the plane only grazes (< 3 points, or a sliver) are the exception.
  EXPECT_GT(checked, 0.8 * static_cast<double>(points.size()));
}

TEST(PlaneAt, PointToPlaneDistanceOfOffPlanePoints) {
  // What the particle consensus evaluates: |d(p, M)| for points displaced along the normal.
  Rng rng(36);
  LocalMap map(FastLio2PlaneParams());
  map.Insert(PlaneCloud(rng, 20000, Eigen::Vector3d::UnitZ(), 1.8, {0, 0, 0}, 5.0, 0.005));
  int checked = 0;
  for (const Eigen::Vector3d& p : PlaneCloud(rng, 500, Eigen::Vector3d::UnitZ(), 1.8, {0, 0, 0}, 4.0, 0.0)) {
    // z = -1.8 is inside voxel layer [-2.0, -1.5); +0.2 m stays in it.
    const Eigen::Vector3d q = p + Eigen::Vector3d(0, 0, 0.2);
    const std::optional<VoxelPlane> plane = map.PlaneAt(q);
    ASSERT_TRUE(plane.has_value());
    ASSERT_GT(plane->planarity, 0.3);
    EXPECT_NEAR(plane->SignedDistance(q), 0.2, 0.01);
    EXPECT_NEAR(plane->thickness_m, 0.005, 0.004);
    ++checked;
  }
  EXPECT_EQ(checked, 500);
}

TEST(PlaneAt, EmptyFewAndCollinearVoxels) {
  LocalMap map(FastLio2PlaneParams());
  EXPECT_FALSE(map.PlaneAt({0.1, 0.1, 0.1}).has_value());
  map.Insert({{0.1, 0.1, 0.1}, {0.3, 0.1, 0.1}});
  EXPECT_FALSE(map.PlaneAt({0.2, 0.2, 0.2}).has_value());  // 2 points
  ASSERT_TRUE(map.StatisticsAt({0.2, 0.2, 0.2}).has_value());
  EXPECT_EQ(map.StatisticsAt({0.2, 0.2, 0.2})->num_points, 2);
  map.Insert({{0.45, 0.1, 0.1}});  // collinear: returned, with planarity 0 for the caller to reject
  const std::optional<VoxelPlane> line = map.PlaneAt({0.2, 0.2, 0.2});
  ASSERT_TRUE(line.has_value());
  EXPECT_EQ(line->num_points, 3);
  EXPECT_NEAR(line->planarity, 0.0, 1e-6);
  EXPECT_FALSE(map.PlaneAt({0.7, 0.2, 0.2}).has_value());  // the neighbour voxel is empty
  EXPECT_FALSE(map.PlaneAt({std::nan(""), 0.0, 0.0}).has_value());
}


// One LiDAR ring on flat ground: the neighbours lie along a line, which every plane through that line fits.
// FAST-LIO2 accepts such a fit although the neighbours do not determine its normal (whichever plane through
// the line the solver lands on); the default line test rejects it, and keeps accepting real planes.
TEST(FitPlane, LineLikeNeighboursAreRejectedByTheDefaultLineTest) {
  std::vector<Eigen::Vector3d> ring;
  for (int k = 0; k < 400; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 400.0;  // 10 m ring, 0.16 m spacing
    ring.emplace_back(10.0 * std::cos(a), 10.0 * std::sin(a), -1.8);
  }
  LocalMap fastlio2(FastLio2PlaneParams());
  LocalMap ours{LocalMapParams{}};
  fastlio2.Insert(ring);
  ours.Insert(ring);
  const Eigen::Vector3d query(10.05, 0.1, -1.8);
  const PlaneFit accepted = fastlio2.FitPlane(query, 0.1);
  EXPECT_TRUE(accepted.valid);
  EXPECT_FALSE(ours.FitPlane(query, 0.1).valid);
  // A real plane still passes with the defaults.
  Rng rng(33);
  LocalMap plane{LocalMapParams{}};
  plane.Insert(PlaneCloud(rng, 20000, kNormal, kOffset, kC0, 3.0, 0.0));
  const PlaneFit fit = plane.FitPlane(kC0, 0.1);
  ASSERT_TRUE(fit.valid);
  EXPECT_EQ(fit.num_points, 10);
  EXPECT_LT(std::abs(std::abs(fit.normal_world.dot(kNormal)) - 1.0), 1e-6);
}

}  // namespace
}  // namespace pgff::test
