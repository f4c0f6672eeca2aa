// The map-mode surprise (SurpriseParams::neighbourhood = map, surprise_map.h) against brute force: a
// voxel's descriptor against the covariance of the map points of its 3 x 3 x 3 voxels, eq 9 against a sum
// over every voxel of the ball, the cache (map_refresh_ratio = 0) against a fresh computation after map
// inserts and removals, the points the map does not know, and thread-count independence.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "pgff/common/rng.h"
#include "pgff/features/surprise_map.h"
#include "pgff/map/local_map.h"

namespace pgff {
namespace {

// A floor, a wall and scattered blobs around `at`, sampled densely enough that map voxels hold several
// points (planar, linear-ish and scattered neighbourhoods, and empty voxels between the blobs).
std::vector<Eigen::Vector3d> Scene(Rng& rng, const Eigen::Vector3d& at, int n) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform(-8.0, 8.0), w = rng.Uniform(-8.0, 8.0);
    pts.push_back(at + Eigen::Vector3d(u, w, -1.8 + rng.Gaussian(0.0, 0.01)));
    if (i % 2 == 0) pts.push_back(at + Eigen::Vector3d(u, 5.0 + rng.Gaussian(0.0, 0.01), 0.5 * w / 4.0));
    if (i % 5 == 0) {
      const Eigen::Vector3d c(std::round(u), std::round(w) * 0.5, 0.0);
      pts.push_back(at + c + 0.3 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian()));
    }
  }
  return pts;
}

SurpriseParams MapParams(double refresh_ratio = 0.0) {
  SurpriseParams p;
  p.neighbourhood = SurpriseNeighbourhood::kMap;
  p.map_refresh_ratio = refresh_ratio;
  return p;
}

// Eqs 3-6 from the map's points, by brute force over Points().
bool BruteForceDescriptor(const LocalMap& map, const std::vector<Eigen::Vector3d>& points,
                          const Eigen::Vector3i& v, double epsilon, Descriptor& out) {
  std::vector<Eigen::Vector3d> near;
  for (const Eigen::Vector3d& p : points) {
    if ((map.VoxelIndexOf(p) - v).cwiseAbs().maxCoeff() <= 1) near.push_back(p);
  }
  if (near.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : near) mean += p;
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : near) C += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C / near.size()).eigenvalues();
  out = DescriptorFromEigenvalues(std::max(l[2], 0.0), std::max(l[1], 0.0), std::max(l[0], 0.0), epsilon);
  return true;
}

// Eq 9 by brute force over every voxel of the ball (the descriptors of occupied voxels, weighted by g and
// the count); false when no voxel of the ball is occupied.
bool BruteForceRegional(const LocalMap& map, const Eigen::Vector3i& v, const SurpriseParams& params,
                        Descriptor& regional) {
  const int rv = params.region_radius_voxels;
  Eigen::Vector3d num = Eigen::Vector3d::Zero();
  double den = 0.0;
  for (int dx = -rv; dx <= rv; ++dx) {
    for (int dy = -rv; dy <= rv; ++dy) {
      for (int dz = -rv; dz <= rv; ++dz) {
        const int d2 = dx * dx + dy * dy + dz * dz;
        const Eigen::Vector3i u = v + Eigen::Vector3i(dx, dy, dz);
        const int count = map.MomentsAt(u).count;
        if (d2 > rv * rv || count == 0) continue;
        Descriptor au(0.0, 0.0, 1.0);
        MapVoxelDescriptor(map, u, params.epsilon, au);
        const double g = std::exp(-d2 / (2.0 * params.sigma_r_voxels * params.sigma_r_voxels)) * count;
        num += g * au;
        den += g;
      }
    }
  }
  if (den <= 0.0) return false;
  regional = num / den;
  return true;
}

// Eq 7 against BruteForceRegional's mean; 0 where the voxel has no descriptor or no region.
double BruteForceSurprise(const LocalMap& map, const Eigen::Vector3i& v, const SurpriseParams& params) {
  Descriptor a, abar;
  if (!MapVoxelDescriptor(map, v, params.epsilon, a) || !BruteForceRegional(map, v, params, abar)) return 0.0;
  return KlSurprise(a, abar, params.epsilon);
}

// Query points: the scene's own distribution plus points off the mapped surfaces.
std::vector<Eigen::Vector3d> Queries(Rng& rng, const Eigen::Vector3d& at, int n) {
  std::vector<Eigen::Vector3d> q = Scene(rng, at, n);
  for (int i = 0; i < n / 4; ++i)
    q.push_back(at + Eigen::Vector3d(rng.Uniform(-9, 9), rng.Uniform(-9, 9), rng.Uniform(-2, 2)));
  return q;
}

TEST(MapSurprise, DescriptorEqualsBruteForceOfItsNeighbourVoxels) {
  Rng rng(41);
  LocalMap map(LocalMapParams{});
  map.Insert(Scene(rng, Eigen::Vector3d::Zero(), 6000));
  const std::vector<Eigen::Vector3d> points = map.Points();
  const std::vector<Eigen::Vector3d> queries = Queries(rng, Eigen::Vector3d::Zero(), 400);
  MapSurprise surprise(MapParams());
  const SurpriseResult r =
      surprise.Compute(queries, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), map, false);
  int compared = 0, isolated = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Eigen::Vector3i v = map.VoxelIndexOf(queries[i]);
    Descriptor expected = Descriptor::Zero(), uncached = Descriptor::Zero();
    const bool defined = BruteForceDescriptor(map, points, v, 1e-6, expected);
    ASSERT_EQ(MapVoxelDescriptor(map, v, 1e-6, uncached), defined);
    if (!defined) {
      ++isolated;
      EXPECT_EQ(r.surprise[i], 0.0);
      continue;
    }
    ++compared;
    // Moments about voxel centres against world coordinates (|p| ~ 10 m): rounding ~1e-13 relative.
    EXPECT_LT((uncached - expected).norm(), 1e-9) << "voxel " << v.transpose();
    EXPECT_EQ(r.descriptors[i], uncached);  // the cached path runs the same sums
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(isolated, 0);
  EXPECT_EQ(r.points_without_neighbours, static_cast<std::size_t>(isolated));
}

// Eq 9 over every voxel of the ball (the descriptors of occupied voxels, weighted by g and the count).
TEST(MapSurprise, RegionalMeanEqualsBruteForceBallSum) {
  Rng rng(42);
  LocalMap map(LocalMapParams{});
  map.Insert(Scene(rng, Eigen::Vector3d::Zero(), 5000));
  const SurpriseParams params = MapParams();
  const std::vector<Eigen::Vector3d> queries = Queries(rng, Eigen::Vector3d::Zero(), 300);
  MapSurprise surprise(params);
  const SurpriseResult r =
      surprise.Compute(queries, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), map, false);
  int compared = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Eigen::Vector3i v = map.VoxelIndexOf(queries[i]);
    Descriptor a, abar;
    if (!MapVoxelDescriptor(map, v, params.epsilon, a)) continue;
    ASSERT_TRUE(BruteForceRegional(map, v, params, abar));  // the voxel itself is in its ball
    EXPECT_LT((r.regional[i] - abar).norm(), 1e-12);
    EXPECT_NEAR(r.surprise[i], KlSurprise(a, abar, params.epsilon), 1e-12);
    EXPECT_EQ(r.weight[i], 1.0 + params.alpha_s * r.surprise[i]);
    ++compared;
  }
  EXPECT_GT(compared, 200);
}

// Frames of a moving sensor: the map grows and drops far voxels; the cache that followed it equals a
// fresh computation on each frame's map, bit for bit, while computing fewer descriptors.
TEST(MapSurprise, CacheEqualsFreshComputationAfterInsertsAndRemovals) {
  Rng rng(43);
  LocalMapParams map_params;
  map_params.extent_m = 10.0;
  LocalMap map(map_params);
  MapSurprise cached(MapParams(0.0));
  std::size_t cached_descriptors = 0, fresh_descriptors = 0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1.0).normalized()).toRotationMatrix();
  for (int frame = 0; frame < 8; ++frame) {
    const Eigen::Vector3d sensor(1.5 * frame, 0.2 * frame, 0.0);
    const Eigen::Vector3d t = sensor + Eigen::Vector3d(0.1, -0.2, 0.05);
    std::vector<Eigen::Vector3d> queries_imu;
    for (const Eigen::Vector3d& q : Queries(rng, sensor, 500)) queries_imu.push_back(R.transpose() * (q - t));
    for (int repeat = 0; repeat < (frame == 4 ? 2 : 1); ++repeat) {  // frame 4: twice on the same map
      const SurpriseResult a = cached.Compute(queries_imu, R, t, map, true);
      cached_descriptors += cached.LastStats().computed_descriptors;
      if (repeat == 1) {
        EXPECT_EQ(cached.LastStats().computed_descriptors, 0u);
      }
      MapSurprise fresh(MapParams(0.0));
      const SurpriseResult b = fresh.Compute(queries_imu, R, t, map, true);
      fresh_descriptors += fresh.LastStats().computed_descriptors;
      for (std::size_t i = 0; i < a.surprise.size(); ++i) {
        const Eigen::Vector3i v = map.VoxelIndexOf(R * queries_imu[i] + t);
        ASSERT_NEAR(a.surprise[i], BruteForceSurprise(map, v, MapParams()), 1e-12)
            << "frame " << frame << " " << i;
      }
      ASSERT_EQ(a.surprise, b.surprise) << "frame " << frame;
      ASSERT_EQ(a.descriptors, b.descriptors);
      ASSERT_EQ(a.regional, b.regional);
      ASSERT_EQ(a.normals, b.normals);
      EXPECT_EQ(a.points_without_neighbours, b.points_without_neighbours);
      EXPECT_EQ(a.points_outside_map_voxels, b.points_outside_map_voxels);
    }
    // Insert only part of the view: the rest of the cache stays valid.
    std::vector<Eigen::Vector3d> scan = Scene(rng, sensor + Eigen::Vector3d(4.0, 0, 0), 800);
    map.Insert(scan);
    map.RemoveFar(sensor);
  }
  EXPECT_LT(cached_descriptors, fresh_descriptors);
}

// map_refresh_ratio > 0 keeps values while the surroundings grew by less than that share: the same
// result on an unchanged map, and on a slightly grown one values close to, not equal to, the fresh ones.
TEST(MapSurprise, RefreshRatioKeepsValuesUntilTheMapGrewByThatShare) {
  Rng rng(44);
  LocalMap map(LocalMapParams{});
  map.Insert(Scene(rng, Eigen::Vector3d::Zero(), 6000));
  const std::vector<Eigen::Vector3d> queries = Queries(rng, Eigen::Vector3d::Zero(), 300);
  MapSurprise lazy(MapParams(0.5));
  const SurpriseResult before =
      lazy.Compute(queries, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), map, false);
  map.Insert(Scene(rng, Eigen::Vector3d::Zero(), 300));  // a few % more points
  const SurpriseResult after =
      lazy.Compute(queries, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), map, false);
  EXPECT_EQ(after.surprise, before.surprise);
  MapSurprise exact(MapParams(0.0));
  const SurpriseResult fresh =
      exact.Compute(queries, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), map, false);
  EXPECT_NE(fresh.surprise, before.surprise);
}

// Points far from every map point: S = 0, counted; a point in an empty voxel next to mapped ones: the
// descriptor of those, counted as outside the map's voxels.
TEST(MapSurprise, PointsTheMapDoesNotKnow) {
  LocalMap map(LocalMapParams{});
  std::vector<Eigen::Vector3d> wall;
  for (double y = 0.05; y < 3.0; y += 0.11)
    for (double z = 0.05; z < 3.0; z += 0.11) wall.push_back({0.25, y, z});
  map.Insert(wall);
  const std::vector<Eigen::Vector3d> queries = {{50.0, 50.0, 50.0}, {0.75, 1.25, 1.25}, {0.25, 1.3, 1.3}};
  MapSurprise surprise(MapParams());
  const SurpriseResult r =
      surprise.Compute(queries, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), map, true);
  EXPECT_EQ(r.points_without_neighbours, 1u);
  EXPECT_EQ(r.points_outside_map_voxels, 2u);  // the far point's voxel is empty too
  EXPECT_EQ(r.surprise[0], 0.0);
  EXPECT_EQ(r.weight[0], 1.0);
  EXPECT_GT(r.descriptors[1][1], 0.9);  // the wall next to it: planar
  EXPECT_GT(std::abs(r.normals[1].x()), 0.999);
  EXPECT_EQ(r.descriptors[0], Descriptor(0.0, 0.0, 1.0));
  // Both voxels' 27 neighbours hold the same wall points (combined about different centres).
  EXPECT_LT((r.descriptors[1] - r.descriptors[2]).norm(), 1e-9);
}

TEST(MapSurprise, SameBytesWhateverTheThreads) {
  const auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    Rng rng(45);
    LocalMap map(LocalMapParams{});
    MapSurprise surprise(MapParams(0.1));
    std::vector<double> s;
    for (int frame = 0; frame < 4; ++frame) {
      const Eigen::Vector3d at(2.0 * frame, 0, 0);
      map.Insert(Scene(rng, at, 3000));
      const SurpriseResult r = surprise.Compute(Queries(rng, at, 400), Eigen::Matrix3d::Identity(),
                                                Eigen::Vector3d::Zero(), map, true);
      s.insert(s.end(), r.surprise.begin(), r.surprise.end());
      for (const Eigen::Vector3d& n : r.normals) s.insert(s.end(), {n.x(), n.y(), n.z()});
    }
    return s;
  };
  EXPECT_EQ(run(1), run(2));
}

}  // namespace
}  // namespace pgff
