// LocalMap storage: density bound, RemoveFar, per-voxel statistics, determinism.
#include "pgff/map/local_map.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "map_test_util.h"

namespace pgff::test {
namespace {

TEST(LocalMapInsert, DensityBoundHolds) {
  Rng rng(21);
  LocalMapParams params;
  LocalMap map(params);
  std::size_t inserted = 0;
  for (int round = 0; round < 5; ++round)
    inserted += map.Insert(UniformCloud(rng, 40000, {-3, -3, -1}, {3, 3, 1}));
  const std::vector<Eigen::Vector3d> points = map.Points();
  EXPECT_EQ(map.NumPoints(), inserted);
  EXPECT_EQ(points.size(), inserted);
  EXPECT_LT(inserted, 200000u);  // the bound did drop points
  const auto groups = GroupByVoxel(map, points);
  EXPECT_EQ(map.NumVoxels(), groups.size());
  int full_voxels = 0;
  for (const auto& [voxel, members] : groups) {
    EXPECT_LE(static_cast<int>(members.size()), params.max_points_per_voxel);
    full_voxels += static_cast<int>(members.size()) == params.max_points_per_voxel;
    for (std::size_t i = 0; i < members.size(); ++i)
      for (std::size_t j = i + 1; j < members.size(); ++j)
        EXPECT_GE((members[i] - members[j]).norm(), params.min_point_spacing_m - 1e-6);
  }
  // 200k points in 192 m^3 (1536 voxels): the spacing rule, not the count, stops most voxels, but some fill.
  EXPECT_GT(full_voxels, 0);
}

TEST(LocalMapInsert, DropRules) {
  LocalMapParams params;
  params.max_points_per_voxel = 4;
  params.min_point_spacing_m = 0.1;
  LocalMap map(params);
  EXPECT_EQ(map.Insert({{0.05, 0.05, 0.05}}), 1u);
  EXPECT_EQ(map.Insert({{0.05, 0.05, 0.05}}), 0u);  // duplicate
  EXPECT_EQ(map.Insert({{0.14, 0.05, 0.05}}), 0u);  // 0.09 m away
  EXPECT_EQ(map.Insert({{0.16, 0.05, 0.05}}), 1u);  // 0.11 m away
  EXPECT_EQ(map.Insert({{0.55, 0.05, 0.05}}),
            1u);  // 0.39 m away but in the next voxel: no spacing test across
  EXPECT_EQ(map.Insert({{0.47, 0.05, 0.05}}), 1u);  // 0.08 m from the point in the next voxel: kept
  EXPECT_EQ(map.Insert({{0.05, 0.4, 0.05}, {0.4, 0.4, 0.4}, {0.05, 0.05, 0.45}}),
            1u);  // voxel full after one
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(map.Insert({{nan, 0, 0}, {0, std::numeric_limits<double>::infinity(), 0}, {1e9, 0, 0}}), 0u);
  EXPECT_EQ(map.NumPoints(), 5u);
  EXPECT_EQ(map.NumVoxels(), 2u);
}

TEST(LocalMapInsert, StoredPointsStayInTheirVoxel) {
  // Offsets just below a voxel's upper face round to the face in float; the map keeps them inside.
  LocalMapParams params;
  params.min_point_spacing_m = 0.0;
  LocalMap map(params);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 1; i <= 50; ++i) cloud.emplace_back(0.5 - i * 1e-10, 12.5 - i * 3e-10, -0.5 - i * 1e-12);
  map.Insert(cloud);
  for (const Eigen::Vector3d& p : map.Points()) {
    EXPECT_EQ(map.VoxelIndexOf(p), Eigen::Vector3i(0, 24, -2)) << p.transpose();
  }
}

TEST(LocalMapRemoveFar, RemovesExactlyTheFarVoxels) {
  Rng rng(22);
  LocalMapParams params;
  params.extent_m = 15.0;
  LocalMap map(params);
  map.Insert(UniformCloud(rng, 60000, {-30, -30, -3}, {30, 30, 3}));
  const Eigen::Vector3d sensor(4.2, -3.1, 0.7);
  const std::vector<Eigen::Vector3d> before = map.Points();
  std::multiset<PointKey> expected;
  std::set<std::tuple<int, int, int>> expected_voxels;
  for (const Eigen::Vector3d& p : before) {
    const Eigen::Vector3i v = map.VoxelIndexOf(p);
    if ((map.VoxelCentre(v) - sensor).norm() <= params.extent_m) {
      expected.insert(KeyOf(p));
      expected_voxels.insert({v.x(), v.y(), v.z()});
    }
  }
  ASSERT_GT(expected.size(), 1000u);
  ASSERT_LT(expected.size(), before.size());
  EXPECT_EQ(map.RemoveFar(sensor), before.size() - expected.size());
  const std::vector<Eigen::Vector3d> after = map.Points();
  std::multiset<PointKey> remaining;
  for (const Eigen::Vector3d& p : after) remaining.insert(KeyOf(p));
  EXPECT_EQ(remaining, expected);
  EXPECT_EQ(map.NumPoints(), expected.size());
  EXPECT_EQ(map.NumVoxels(), expected_voxels.size());
  EXPECT_EQ(map.RemoveFar(sensor), 0u);  // idempotent
  // Removed voxels no longer answer queries; kept ones do.
  std::vector<Eigen::Vector3d> out;
  EXPECT_EQ(map.KNearest({-29, -29, 0}, 5, 1.0, out), 0);
  EXPECT_FALSE(map.StatisticsAt({-29, -29, 0}).has_value());
  EXPECT_TRUE(map.StatisticsAt(after.front()).has_value());
}

// Mean / covariance / plane of every voxel equal a from-scratch recomputation over Points().
void ExpectStatisticsMatchRecomputation(const LocalMap& map) {
  const std::vector<Eigen::Vector3d> points = map.Points();
  const auto groups = GroupByVoxel(map, points);
  ASSERT_EQ(groups.size(), map.NumVoxels());
  for (const auto& [voxel, members] : groups) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : members) mean += p;
    mean /= static_cast<double>(members.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : members) cov += (p - mean) * (p - mean).transpose();
    cov /= static_cast<double>(members.size());

    const std::optional<VoxelStatistics> stats = map.StatisticsAt(members.front());
    ASSERT_TRUE(stats.has_value());
    ASSERT_EQ(stats->num_points, static_cast<int>(members.size()));
    // Offsets from the voxel centre are O(0.25 m): sums of a few dozen of them round at ~1e-16 m, and the
    // world coordinates (|p| ~ 30 m) of the recomputation at ~1e-14 m.
    EXPECT_LT((stats->mean_world - mean).norm(), 1e-12);
    EXPECT_LT((stats->covariance - cov).norm(), 1e-12);

    const std::optional<VoxelPlane> plane = map.PlaneAt(members.front());
    ASSERT_EQ(plane.has_value(), members.size() >= 3);
    if (!plane) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
    const Eigen::Vector3d l = solver.eigenvalues();
    EXPECT_EQ(plane->num_points, static_cast<int>(members.size()));
    EXPECT_LT((plane->mean_world - mean).norm(), 1e-12);
    EXPECT_NEAR(plane->planarity, (l[1] - l[0]) / l[2], 1e-6);
    EXPECT_NEAR(plane->thickness_m * plane->thickness_m, std::max(l[0], 0.0), 1e-9);
    if (l[1] - l[0] > 1e-3 * l[2]) {  // a well-defined smallest axis
      EXPECT_GT(std::abs(plane->normal_world.dot(solver.eigenvectors().col(0))), 1 - 1e-6);
    }
  }
}

// Six frames of a ground plane (plane_points a frame) with clutter, the sensor moving 4 m a frame and the
// map removing what falls out of its 12 m extent; check(map) after every insert and every removal.
template <class Check>
void InsertAndRemoveFrames(std::uint64_t seed, int plane_points, Check check) {
  Rng rng(seed);
  LocalMapParams params;
  params.extent_m = 12.0;
  LocalMap map(params);
  Eigen::Vector3d sensor(0, 0, 0);
  for (int frame = 0; frame < 6; ++frame) {
    std::vector<Eigen::Vector3d> cloud =
        PlaneCloud(rng, plane_points, Eigen::Vector3d::UnitZ(), 1.8, sensor, 14.0, 0.02);
    const std::vector<Eigen::Vector3d> clutter = ClusterCloud(
        rng, 10, 150, 0.3, sensor - Eigen::Vector3d(10, 10, 1), sensor + Eigen::Vector3d(10, 10, 2));
    cloud.insert(cloud.end(), clutter.begin(), clutter.end());
    map.Insert(cloud);
    check(map);
    sensor += Eigen::Vector3d(4.0, 1.5, 0.1);
    map.RemoveFar(sensor);
    check(map);
  }
}

TEST(LocalMapStatistics, EqualRecomputationAfterInsertsAndRemovals) {
  InsertAndRemoveFrames(23, 4000, [](const LocalMap& map) { ExpectStatisticsMatchRecomputation(map); });
}

// The moments and block counts the map-mode surprise reads (LocalMap::MomentsAt, BlockPointCount) equal
// sums over the map's points, after inserts and after removals.
void ExpectMomentsMatchRecomputation(const LocalMap& map) {
  const std::vector<Eigen::Vector3d> points = map.Points();
  std::map<std::tuple<int, int, int>, std::uint32_t> block_points;
  for (const auto& [voxel, members] : GroupByVoxel(map, points)) {
    const Eigen::Vector3i v(std::get<0>(voxel), std::get<1>(voxel), std::get<2>(voxel));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : members) {
      const Eigen::Vector3d d = p - map.VoxelCentre(v);
      sum += d;
      outer += d * d.transpose();
    }
    const VoxelMoments m = map.MomentsAt(v);
    ASSERT_EQ(m.count, static_cast<int>(members.size()));
    EXPECT_LT((m.sum - sum).norm(), 1e-12);
    EXPECT_LT((m.sum_outer - outer).norm(), 1e-12);
    const Eigen::Vector3i b = VoxelBlockIndex::BlockOf(v);
    block_points[{b.x(), b.y(), b.z()}] += static_cast<std::uint32_t>(members.size());
  }
  for (const auto& [b, count] : block_points)
    EXPECT_EQ(map.BlockPointCount(Eigen::Vector3i(std::get<0>(b), std::get<1>(b), std::get<2>(b))), count);
  EXPECT_EQ(map.MomentsAt(Eigen::Vector3i(100000, 0, 0)).count, 0);
  EXPECT_EQ(map.BlockPointCount(Eigen::Vector3i(100000, 0, 0)), 0u);
}

TEST(LocalMapMoments, EqualRecomputationAfterInsertsAndRemovals) {
  InsertAndRemoveFrames(31, 3000, [](const LocalMap& map) { ExpectMomentsMatchRecomputation(map); });
}

// RemovedBlocksSince lists exactly the blocks RemoveFar emptied voxels of, and refuses generations it no
// longer knows (another map's, from before Clear, beyond the history).
TEST(LocalMapHistory, RemovedBlocksSinceListsRemovalsAndRefusesUnknownGenerations) {
  Rng rng(32);
  LocalMapParams params;
  params.extent_m = 6.0;
  LocalMap map(params), other(params);
  const std::uint64_t g0 = map.Generation();
  EXPECT_NE(g0, other.Generation());
  map.Insert(UniformCloud(rng, 3000, {-8, -8, -1}, {8, 8, 1}));
  const std::uint64_t g1 = map.Generation();
  EXPECT_NE(g1, g0);
  std::set<std::tuple<int, int, int>> far_blocks;
  const Eigen::Vector3d sensor(3.0, 0.0, 0.0);
  for (const Eigen::Vector3d& p : map.Points()) {
    const Eigen::Vector3i v = map.VoxelIndexOf(p);
    if ((map.VoxelCentre(v) - sensor).norm() > params.extent_m) {
      const Eigen::Vector3i b = VoxelBlockIndex::BlockOf(v);
      far_blocks.insert({b.x(), b.y(), b.z()});
    }
  }
  ASSERT_FALSE(far_blocks.empty());
  EXPECT_GT(map.RemoveFar(sensor), 0u);
  std::vector<Eigen::Vector3i> removed;
  ASSERT_TRUE(map.RemovedBlocksSince(g1, removed));
  std::set<std::tuple<int, int, int>> listed;
  for (const Eigen::Vector3i& b : removed) listed.insert({b.x(), b.y(), b.z()});
  EXPECT_EQ(listed, far_blocks);
  EXPECT_EQ(listed.size(), removed.size());  // deduplicated
  removed.clear();
  ASSERT_TRUE(map.RemovedBlocksSince(map.Generation(), removed));
  EXPECT_TRUE(removed.empty());
  EXPECT_EQ(map.Insert({}), 0u);  // nothing stored: the same generation
  EXPECT_TRUE(map.RemovedBlocksSince(g1, removed));
  EXPECT_FALSE(map.RemovedBlocksSince(other.Generation(), removed));
  const std::uint64_t before_clear = map.Generation();
  map.Clear();
  EXPECT_FALSE(map.RemovedBlocksSince(before_clear, removed));
  const std::uint64_t g2 = map.Generation();
  for (std::size_t k = 0; k <= LocalMap::kHistoryLength; ++k)
    map.Insert({Eigen::Vector3d(0.3 * static_cast<double>(k), 0.05, 0.05)});
  EXPECT_FALSE(map.RemovedBlocksSince(g2, removed));
}

std::vector<std::vector<Eigen::Vector3d>> SyntheticFrames(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<Eigen::Vector3d>> frames;
  for (int f = 0; f < 5; ++f) {
    const Eigen::Vector3d at(3.0 * f, 0, 0);
    std::vector<Eigen::Vector3d> frame = PlaneCloud(rng, 6000, Eigen::Vector3d::UnitZ(), 1.8, at, 15.0, 0.02);
    const std::vector<Eigen::Vector3d> blobs =
        ClusterCloud(rng, 20, 200, 0.4, at - Eigen::Vector3d(12, 12, 1), at + Eigen::Vector3d(12, 12, 3));
    frame.insert(frame.end(), blobs.begin(), blobs.end());
    frames.push_back(frame);
  }
  return frames;
}

struct MapFingerprint {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> neighbours;
  std::vector<double> plane_values;
  bool operator==(const MapFingerprint&) const = default;
};

MapFingerprint RunSequence(int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  LocalMapParams params;
  params.extent_m = 14.0;
  LocalMap map(params);
  const auto frames = SyntheticFrames(24);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    map.Insert(frames[f]);
    map.RemoveFar(Eigen::Vector3d(3.0 * static_cast<double>(f), 0, 0));
  }
  MapFingerprint fp;
  fp.points = map.Points();
  Rng rng(25);
  std::vector<Eigen::Vector3d> queries;
  for (int i = 0; i < 2000; ++i) queries.push_back(UniformIn(rng, {0, -10, -2}, {15, 10, 2}));
  for (const Eigen::Vector3d& q : queries) {
    std::vector<Eigen::Vector3d> out;
    map.KNearest(q, 5, 2.24, out);
    fp.neighbours.insert(fp.neighbours.end(), out.begin(), out.end());
    if (const auto plane = map.PlaneAt(q)) {
      fp.plane_values.insert(fp.plane_values.end(),
                             {plane->planarity, plane->thickness_m, plane->normal_world.x(),
                              plane->normal_world.y(), plane->normal_world.z()});
    }
  }
  for (const PlaneFit& fit : map.FitPlanes(queries, 0.1)) {
    fp.plane_values.insert(fp.plane_values.end(), {fit.valid ? 1.0 : 0.0, fit.offset, fit.normal_world.x()});
  }
  return fp;
}

TEST(LocalMapDeterminism, IdenticalRunToRunAndAcrossThreadCounts) {
  const MapFingerprint a = RunSequence(2);
  const MapFingerprint b = RunSequence(2);
  const MapFingerprint c = RunSequence(1);
  ASSERT_GT(a.points.size(), 10000u);
  ASSERT_GT(a.neighbours.size(), 1000u);
  ASSERT_GT(a.plane_values.size(), 1000u);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(a == c);
}

TEST(LocalMapDeterminism, SameContentSameLayoutAfterClear) {
  const auto frames = SyntheticFrames(26);
  LocalMap map(LocalMapParams{});
  for (const auto& frame : frames) map.Insert(frame);
  const std::vector<Eigen::Vector3d> first = map.Points();
  map.Clear();
  EXPECT_EQ(map.NumPoints(), 0u);
  EXPECT_EQ(map.NumVoxels(), 0u);
  for (const auto& frame : frames) map.Insert(frame);
  EXPECT_TRUE(map.Points() == first);
}

}  // namespace
}  // namespace pgff::test
