// Brute-force oracles over every triangle of a mesh, for the world tests: no acceleration structure that
// could share a bug with the code under test.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pgff/sim/mesh_builder.h"
#include "pgff/sim/world.h"
#include "pgff/sim/worlds.h"

namespace pgff::sim::test {

/// Ray-triangle intersection (Moller-Trumbore, both faces); distance along the unit direction.
inline std::optional<double> RayTriangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-12) return std::nullopt;
  const Eigen::Vector3d s = origin - a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = dir.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) / det;
  if (t <= 1e-9) return std::nullopt;
  return t;
}

/// Every triangle of a mesh with its bounding box, sorted into spatially coherent chunks that carry their
/// own boxes. Distances are exact; a box only skips what it proves to be farther than the best so far.
class BruteMesh {
 public:
  explicit BruteMesh(const TriangleMesh& mesh) {
    for (const Eigen::Vector3i& t : mesh.triangles) {
      Tri tri;
      for (int k = 0; k < 3; ++k) tri.p[k] = mesh.vertices[t[k]].cast<double>();
      tri.lo = tri.p[0].cwiseMin(tri.p[1]).cwiseMin(tri.p[2]);
      tri.hi = tri.p[0].cwiseMax(tri.p[1]).cwiseMax(tri.p[2]);
      tris_.push_back(tri);
    }
    // Row-major 10 m cells of the triangles' centres keep neighbours together.
    const auto key = [](const Tri& t) {
      const Eigen::Vector3d c = (t.lo + t.hi) / 20.0;
      return std::make_pair(std::floor(c.y()), std::floor(c.x()));
    };
    std::sort(tris_.begin(), tris_.end(), [&](const Tri& a, const Tri& b) { return key(a) < key(b); });
    for (std::size_t i = 0; i < tris_.size(); i += kChunk) {
      Chunk c{tris_[i].lo, tris_[i].hi, i, std::min(tris_.size(), i + kChunk)};
      for (std::size_t j = c.begin; j < c.end; ++j) {
        c.lo = c.lo.cwiseMin(tris_[j].lo);
        c.hi = c.hi.cwiseMax(tris_[j].hi);
      }
      chunks_.push_back(c);
    }
  }

  /// Exact distance to the mesh, or `cap` if every triangle is farther.
  double Distance(const Eigen::Vector3d& x, double cap = std::numeric_limits<double>::infinity()) const {
    double best = cap;
    for (const Chunk& c : chunks_) {
      if (BoxDistance(x, c.lo, c.hi) >= best) continue;
      for (std::size_t j = c.begin; j < c.end; ++j) {
        const Tri& t = tris_[j];
        if (BoxDistance(x, t.lo, t.hi) >= best) continue;
        best = std::min(best, PointTriangleDistance(x, t.p[0], t.p[1], t.p[2]));
      }
    }
    return best;
  }

  /// Nearest hit along a unit direction within max_range, or nullopt. Only triangles whose z-range
  /// contains the origin can be hit by a horizontal ray.
  std::optional<double> Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                             double max_range) const {
    std::optional<double> best;
    const bool horizontal = std::abs(dir.z()) < 1e-12;
    for (const Tri& t : tris_) {
      if (horizontal && (origin.z() < t.lo.z() || origin.z() > t.hi.z())) continue;
      const std::optional<double> hit = RayTriangle(origin, dir, t.p[0], t.p[1], t.p[2]);
      if (hit && *hit <= max_range && (!best || *hit < *best)) best = hit;
    }
    return best;
  }

 private:
  static constexpr std::size_t kChunk = 32;
  struct Tri {
    Eigen::Vector3d p[3];
    Eigen::Vector3d lo, hi;
  };
  struct Chunk {
    Eigen::Vector3d lo, hi;
    std::size_t begin, end;
  };
  // Distance from x to a box: a lower bound of the distance to anything inside it.
  static double BoxDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (lo - x).cwiseMax(x - hi).cwiseMax(Eigen::Vector3d::Zero()).norm();
  }
  std::vector<Tri> tris_;
  std::vector<Chunk> chunks_;
};

constexpr int kNumDynamic = 4;

struct Built {
  World world;
  std::unique_ptr<BruteMesh> brute;
};

/// Worlds take a moment to build and serve many tests: each (kind, seed, moving objects) is built once.
inline const Built& GetWorld(const std::string& kind, std::uint64_t seed, int num_dynamic = kNumDynamic) {
  static std::map<std::tuple<std::string, std::uint64_t, int>, Built> cache;
  const auto key = std::make_tuple(kind, seed, num_dynamic);
  auto it = cache.find(key);
  if (it == cache.end()) {
    WorldParams params;
    params.num_dynamic = num_dynamic;
    Rng rng(seed);
    Built b;
    b.world = BuildWorld(kind, params, rng);
    b.brute = std::make_unique<BruteMesh>(b.world.mesh);
    it = cache.emplace(key, std::move(b)).first;
  }
  return it->second;
}

/// Route positions every step_m along the waypoint polyline, with their along-route distance.
inline std::vector<std::pair<Eigen::Vector3d, double>> SampleRoute(const std::vector<RouteWaypoint>& route,
                                                                   double step_m) {
  std::vector<std::pair<Eigen::Vector3d, double>> out = {{route.front().position_world, 0.0}};
  double s = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector3d a = route[i - 1].position_world, b = route[i].position_world;
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
    for (int j = 1; j <= steps; ++j)
      out.push_back({a + (b - a) * (double(j) / steps), s + (b - a).norm() * j / steps});
    s += (b - a).norm();
  }
  return out;
}

/// Test names like "campus_seed2" for suites parameterised by (kind, seed).
inline std::string KindSeedName(
    const ::testing::TestParamInfo<std::tuple<std::string, std::uint64_t>>& param_info) {
  return std::get<0>(param_info.param) + "_seed" + std::to_string(std::get<1>(param_info.param));
}

}  // namespace pgff::sim::test
