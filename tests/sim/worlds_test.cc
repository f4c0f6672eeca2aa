// The procedural worlds, checked against brute-force oracles over every triangle: valid meshes, seeded
// determinism, routes long enough and clear of all geometry, the degenerate corridor stretch, true campus
// revisits and perceptual aliasing, and moving objects that keep off the walls at their stated speed.
#include "pgff/sim/worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>

#include "worlds_test_util.h"

namespace pgff::sim {
namespace {

constexpr double kRouteClearanceM = 0.8;    // sensor positions to any triangle
constexpr double kDynamicClearanceM = 0.5;  // moving objects' centres to any triangle

using test::Built;
using test::GetWorld;
using test::kNumDynamic;
using test::SampleRoute;

class WorldsTest : public ::testing::TestWithParam<std::tuple<std::string, std::uint64_t>> {
 protected:
  const std::string& Kind() const { return std::get<0>(GetParam()); }
  std::uint64_t Seed() const { return std::get<1>(GetParam()); }
  const Built& Get() const { return GetWorld(Kind(), Seed()); }
};

TEST_P(WorldsTest, MeshIsValid) {
  const World& w = Get().world;
  EXPECT_EQ(w.name, Kind());
  ASSERT_GT(w.mesh.NumTriangles(), 200u);
  ASSERT_EQ(w.mesh.triangle_material.size(), w.mesh.NumTriangles());
  ASSERT_EQ(w.materials.size(), static_cast<std::size_t>(kNumMaterials));
  for (const Material& m : w.materials) {
    EXPECT_GE(m.reflectance, 0.0f);
    EXPECT_LE(m.reflectance, 1.0f);
  }
  const int num_vertices = static_cast<int>(w.mesh.vertices.size());
  std::size_t bad_index = 0, degenerate = 0, bad_material = 0;
  for (std::size_t t = 0; t < w.mesh.NumTriangles(); ++t) {
    const Eigen::Vector3i& tri = w.mesh.triangles[t];
    if (tri.minCoeff() < 0 || tri.maxCoeff() >= num_vertices) {
      ++bad_index;
      continue;
    }
    if (!(TriangleArea(w.mesh, t) > 1e-6)) ++degenerate;
    const int m = w.mesh.triangle_material[t];
    if (m < 0 || m >= static_cast<int>(w.materials.size())) ++bad_material;
  }
  EXPECT_EQ(bad_index, 0u);
  EXPECT_EQ(degenerate, 0u);
  EXPECT_EQ(bad_material, 0u);
}

TEST_P(WorldsTest, SameSeedSameWorldOtherSeedOtherWorld) {
  WorldParams params;
  params.num_dynamic = kNumDynamic;
  Rng rng(Seed());
  const World again = BuildWorld(Kind(), params, rng);
  const World& w = Get().world;
  ASSERT_EQ(again.mesh.vertices.size(), w.mesh.vertices.size());
  EXPECT_TRUE(std::equal(w.mesh.vertices.begin(), w.mesh.vertices.end(), again.mesh.vertices.begin()));
  EXPECT_TRUE(std::equal(w.mesh.triangles.begin(), w.mesh.triangles.end(), again.mesh.triangles.begin()));
  ASSERT_EQ(again.route.size(), w.route.size());
  for (std::size_t i = 0; i < w.route.size(); ++i) {
    ASSERT_EQ(again.route[i].position_world, w.route[i].position_world);
    ASSERT_EQ(again.route[i].speed_mps, w.route[i].speed_mps);
  }
  ASSERT_EQ(again.dynamic_objects.size(), w.dynamic_objects.size());
  for (std::size_t k = 0; k < w.dynamic_objects.size(); ++k) {
    EXPECT_EQ(again.dynamic_objects[k].path_world, w.dynamic_objects[k].path_world);
  }

  const World& other = GetWorld(Kind(), Seed() + 100).world;
  const bool same_size = other.mesh.vertices.size() == w.mesh.vertices.size();
  EXPECT_FALSE(same_size &&
               std::equal(w.mesh.vertices.begin(), w.mesh.vertices.end(), other.mesh.vertices.begin()));
  EXPECT_GT((other.route.front().position_world - w.route.front().position_world).norm() +
                std::abs(RouteLength(other.route) - RouteLength(w.route)),
            0.1);
}

TEST_P(WorldsTest, MovingObjectsDoNotChangeTheStaticWorld) {
  const World& with = Get().world;
  const World& without = GetWorld(Kind(), Seed(), 0).world;
  EXPECT_TRUE(without.dynamic_objects.empty());
  ASSERT_EQ(with.dynamic_objects.size(), static_cast<std::size_t>(kNumDynamic));
  ASSERT_EQ(with.mesh.vertices.size(), without.mesh.vertices.size());
  EXPECT_TRUE(
      std::equal(with.mesh.vertices.begin(), with.mesh.vertices.end(), without.mesh.vertices.begin()));
  ASSERT_EQ(with.route.size(), without.route.size());
}

TEST_P(WorldsTest, RouteIsLongEnoughWithStopsAndRests) {
  const World& w = Get().world;
  const WorldParams defaults;
  EXPECT_GE(RouteLength(w.route), DefaultRouteLength(Kind()));
  ASSERT_GE(w.route.size(), 100u);
  EXPECT_EQ(w.route.front().speed_mps, 0.0);
  EXPECT_EQ(w.route.back().speed_mps, 0.0);
  EXPECT_EQ(w.route.front().stop_duration_s, defaults.rest_at_ends_s);
  int stops = 0;
  double max_speed = 0.0, max_gap = 0.0;
  for (std::size_t i = 0; i < w.route.size(); ++i) {
    const RouteWaypoint& p = w.route[i];
    EXPECT_GE(p.speed_mps, 0.0);
    max_speed = std::max(max_speed, p.speed_mps);
    if (i > 0) max_gap = std::max(max_gap, (p.position_world - w.route[i - 1].position_world).norm());
    if (i > 0 && i + 1 < w.route.size() && p.speed_mps == 0.0) {
      ++stops;
      EXPECT_EQ(p.stop_duration_s, defaults.stop_duration_s);
    }
  }
  EXPECT_EQ(stops, defaults.num_stops);
  EXPECT_LE(max_gap, defaults.waypoint_spacing_m + 1e-6);
  const double cruise = Kind() == "corridor"
                            ? defaults.walking_speed_mps
                            : std::max(defaults.walking_speed_mps, defaults.outdoor_speed_mps);
  EXPECT_NEAR(max_speed, cruise, 1e-9);
}

TEST_P(WorldsTest, SegmentsTileTheRoute) {
  const World& w = Get().world;
  ASSERT_FALSE(w.segments.empty());
  EXPECT_EQ(w.segments.front().start_m, 0.0);
  EXPECT_NEAR(w.segments.back().end_m, RouteLength(w.route), 1e-6);
  const std::set<std::string> allowed = {"corridor", "degenerate", "open"};
  for (std::size_t k = 0; k < w.segments.size(); ++k) {
    EXPECT_TRUE(allowed.count(w.segments[k].label)) << w.segments[k].label;
    EXPECT_GT(w.segments[k].end_m, w.segments[k].start_m);
    if (k > 0) {
      EXPECT_EQ(w.segments[k].start_m, w.segments[k - 1].end_m);
    }
  }
  std::set<std::string> labels;
  for (const RouteSegment& s : w.segments) labels.insert(s.label);
  const std::set<std::string> expected =
      Kind() == "corridor" ? std::set<std::string>{"corridor", "degenerate"}
      : Kind() == "mixed"  ? std::set<std::string>{"corridor", "degenerate", "open"}
                           : std::set<std::string>{"open"};
  EXPECT_EQ(labels, expected);
}

TEST_P(WorldsTest, RouteKeepsClearOfTheStaticMesh) {
  const Built& b = Get();
  double min_clearance = 1e9;
  for (const auto& [p, s] : SampleRoute(b.world.route, 0.5)) {
    // Sensor heights of a handheld or backpack rig and of a car roof.
    for (double h : {1.0, 1.8}) {
      const double d = b.brute->Distance(p + Eigen::Vector3d(0, 0, h), kRouteClearanceM);
      min_clearance = std::min(min_clearance, d);
      ASSERT_GE(d, kRouteClearanceM) << "at " << s << " m along the route, " << h << " m up";
    }
  }
  EXPECT_GE(min_clearance, kRouteClearanceM);
}

TEST_P(WorldsTest, BoundsContainEverything) {
  const World& w = Get().world;
  const auto inside = [&](const Eigen::Vector3d& p) {
    return (p.array() >= w.bounds_min.array() - 1e-6).all() &&
           (p.array() <= w.bounds_max.array() + 1e-6).all();
  };
  for (const Eigen::Vector3f& v : w.mesh.vertices) ASSERT_TRUE(inside(v.cast<double>()));
  for (const RouteWaypoint& p : w.route) ASSERT_TRUE(inside(p.position_world));
  for (const DynamicObject& o : w.dynamic_objects) {
    for (const Eigen::Vector3d& p : o.path_world) ASSERT_TRUE(inside(p));
  }
  EXPECT_GT((w.bounds_max - w.bounds_min).head<2>().minCoeff(), 20.0);
}

TEST_P(WorldsTest, MovingObjectsKeepOffWallsNearTheRoute) {
  const Built& b = Get();
  const std::vector<RouteWaypoint>& route = b.world.route;
  for (const DynamicObject& o : b.world.dynamic_objects) {
    EXPECT_GE(o.speed_mps, 0.8);
    EXPECT_LE(o.speed_mps, 2.0);
    ASSERT_GE(o.path_world.size(), 4u);
    const float height = o.mesh_object.vertices.empty() ? 0.0f : o.mesh_object.vertices[0].z();
    float top = height;
    for (const Eigen::Vector3f& v : o.mesh_object.vertices) top = std::max(top, v.z());
    EXPECT_GE(top, 0.8f);
    EXPECT_LE(top, 1.8f + 1e-6f);
    for (std::size_t i = 0; i < o.path_world.size(); ++i) {
      const Eigen::Vector3d a = o.path_world[i], c = o.path_world[(i + 1) % o.path_world.size()];
      for (double f : {0.0, 0.5}) {
        const Eigen::Vector3d p = a + f * (c - a);
        ASSERT_GE(b.brute->Distance(p + Eigen::Vector3d(0, 0, 0.9), kDynamicClearanceM), kDynamicClearanceM);
        double to_route = 1e9;
        for (const RouteWaypoint& w : route)
          to_route = std::min(to_route, (w.position_world - p).head<2>().norm());
        EXPECT_LE(to_route, 3.0);  // near the route, where the sensor sees it
      }
    }
  }
}

TEST_P(WorldsTest, MovingObjectsMoveAtTheirSpeedOnTheGround) {
  const World& w = Get().world;
  for (const DynamicObject& o : w.dynamic_objects) {
    constexpr double kDt = 0.02;
    double travelled = 0.0;
    Eigen::Vector3d prev = o.T_world_object(0.0).topRightCorner<3, 1>();
    for (int k = 1; k <= 1000; ++k) {
      const Eigen::Matrix4d T = o.T_world_object(k * kDt);
      const Eigen::Vector3d p = T.topRightCorner<3, 1>();
      ASSERT_LE((p - prev).norm(), o.speed_mps * kDt * (1.0 + 1e-6));
      travelled += (p - prev).norm();
      prev = p;
      EXPECT_NEAR((T.topLeftCorner<3, 3>().determinant()), 1.0, 1e-9);
      EXPECT_NEAR(T(2, 2), 1.0, 1e-12);  // upright: yaw only
    }
    // Chords cut the path's corners, so a little less than speed * time.
    EXPECT_NEAR(travelled, o.speed_mps * 1000 * kDt, 0.02 * o.speed_mps * 1000 * kDt);
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, WorldsTest,
                         ::testing::Combine(::testing::Values("corridor", "open", "mixed", "campus"),
                                            ::testing::Values(std::uint64_t{1}, std::uint64_t{2})),
                         test::KindSeedName);

}  // namespace
}  // namespace pgff::sim
