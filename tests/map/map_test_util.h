// Shared helpers for the map tests: seeded clouds and the brute-force k-NN oracle.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

#include "pgff/common/rng.h"
#include "pgff/map/local_map.h"

namespace pgff::test {

/// Squared-distance tolerance of a k-NN answer. The map ranks in float relative to voxel centres
/// (offset and query rounding ~1.5e-7 m each, so d^2 errors ~2 d * 1.5e-7 < 1e-6 m^2 for d <= 3 m): a
/// result may differ from brute force only by picking one of two near-tied points.
inline constexpr double kKnnSquaredTol = 1e-6;

inline Eigen::Vector3d UniformIn(Rng& rng, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return {rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()), rng.Uniform(lo.z(), hi.z())};
}

inline std::vector<Eigen::Vector3d> UniformCloud(Rng& rng, int n, const Eigen::Vector3d& lo,
                                                 const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.push_back(UniformIn(rng, lo, hi));
  return points;
}

/// Points on the plane n . p + offset = 0 (|n| = 1), uniform in a square of half-size `half` around the
/// plane point nearest to `around`, with Gaussian noise along n.
inline std::vector<Eigen::Vector3d> PlaneCloud(Rng& rng, int n, const Eigen::Vector3d& normal, double offset,
                                               const Eigen::Vector3d& around, double half, double noise_m) {
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d w = normal.cross(u);
  const Eigen::Vector3d origin = around - (normal.dot(around) + offset) * normal;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    points.push_back(origin + rng.Uniform(-half, half) * u + rng.Uniform(-half, half) * w +
                     rng.Gaussian(0.0, noise_m) * normal);
  }
  return points;
}

/// Isotropic Gaussian blobs: `clusters` centres in the box, `per_cluster` points each.
inline std::vector<Eigen::Vector3d> ClusterCloud(Rng& rng, int clusters, int per_cluster, double sigma_m,
                                                 const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> points;
  for (int c = 0; c < clusters; ++c) {
    const Eigen::Vector3d centre = UniformIn(rng, lo, hi);
    for (int i = 0; i < per_cluster; ++i) {
      points.push_back(centre + sigma_m * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian()));
    }
  }
  return points;
}

struct BruteNeighbour {
  double squared_distance;
  Eigen::Vector3d point;
};

/// The oracle: every point within max_distance_m (inclusive), sorted, first k.
inline std::vector<BruteNeighbour> BruteForceKnn(const std::vector<Eigen::Vector3d>& points,
                                                 const Eigen::Vector3d& query, int k, double max_distance_m) {
  std::vector<BruteNeighbour> all;
  for (const Eigen::Vector3d& p : points) {
    const double d2 = (p - query).squaredNorm();
    if (d2 <= max_distance_m * max_distance_m) all.push_back({d2, p});
  }
  std::stable_sort(all.begin(), all.end(), [](const BruteNeighbour& a, const BruteNeighbour& b) {
    return a.squared_distance < b.squared_distance;
  });
  if (static_cast<int>(all.size()) > k) all.resize(static_cast<std::size_t>(k));
  return all;
}

using PointKey = std::tuple<double, double, double>;
inline PointKey KeyOf(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}

/// Checks one query against the oracle over map_points (= map.Points()): same count, same sorted
/// distances, every returned point a map point at the distance reported.
inline void ExpectKnnMatchesBruteForce(const LocalMap& map, const std::vector<Eigen::Vector3d>& map_points,
                                       const std::map<PointKey, int>& point_set, const Eigen::Vector3d& query,
                                       int k, double max_distance_m) {
  SCOPED_TRACE(testing::Message() << "query (" << query.transpose() << ") k=" << k
                                  << " max=" << max_distance_m);
  std::vector<Eigen::Vector3d> out;
  std::vector<double> d2;
  const int n = map.KNearest(query, k, max_distance_m, out, &d2);
  const std::vector<BruteNeighbour> expected = BruteForceKnn(map_points, query, k, max_distance_m);
  ASSERT_EQ(n, static_cast<int>(expected.size()));
  ASSERT_EQ(out.size(), expected.size());
  ASSERT_EQ(d2.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(d2[i], expected[i].squared_distance, kKnnSquaredTol) << "neighbour " << i;
    EXPECT_DOUBLE_EQ(d2[i], (out[i] - query).squaredNorm());
    EXPECT_TRUE(point_set.count(KeyOf(out[i])) == 1) << "neighbour " << i << " is not a map point";
    if (i > 0) {
      EXPECT_LE(d2[i - 1], d2[i]);
    }
  }
}

inline std::map<PointKey, int> PointSet(const std::vector<Eigen::Vector3d>& points) {
  std::map<PointKey, int> set;
  for (const Eigen::Vector3d& p : points) ++set[KeyOf(p)];
  return set;
}

/// Points grouped by voxel (the oracle's view of the map's voxels).
inline std::map<std::tuple<int, int, int>, std::vector<Eigen::Vector3d>> GroupByVoxel(
    const LocalMap& map, const std::vector<Eigen::Vector3d>& points) {
  std::map<std::tuple<int, int, int>, std::vector<Eigen::Vector3d>> groups;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3i v = map.VoxelIndexOf(p);
    groups[{v.x(), v.y(), v.z()}].push_back(p);
  }
  return groups;
}

}  // namespace pgff::test
