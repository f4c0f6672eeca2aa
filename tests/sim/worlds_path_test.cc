// Worlds built along a given path (BuildWorldAlongPath), on synthetic walking and driving paths that turn,
// come back along themselves and cross themselves, checked against brute-force oracles over every triangle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "pgff/common/error.h"
#include "pgff/sim/worlds.h"
#include "worlds_test_util.h"

namespace pgff::sim {
namespace {

// A polyline through the corners with rounded turns, sampled every ~1 m, on a 2 % grade along x.
std::vector<Eigen::Vector3d> RoundedPath(const std::vector<Eigen::Vector2d>& corners, double radius_m) {
  std::vector<Eigen::Vector2d> xy = {corners.front()};
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    const Eigen::Vector2d d_in = (corners[k] - corners[k - 1]).normalized();
    const Eigen::Vector2d d_out = (corners[k + 1] - corners[k]).normalized();
    const double turn = std::acos(std::clamp(d_in.dot(d_out), -1.0, 1.0));
    const double trim = radius_m * std::tan(0.5 * turn);
    const Eigen::Vector2d a = corners[k] - d_in * trim, b = corners[k] + d_out * trim;
    const Eigen::Vector2d from = xy.back();
    const int steps = static_cast<int>(std::ceil((a - from).norm()));
    for (int j = 1; j <= steps; ++j) xy.push_back(from + (a - from) * (double(j) / steps));
    // Quadratic Bezier through the corner: a smooth enough turn for a path.
    for (int j = 1; j <= 12; ++j) {
      const double t = j / 12.0;
      xy.push_back((1 - t) * (1 - t) * a + 2 * (1 - t) * t * corners[k] + t * t * b);
    }
  }
  const Eigen::Vector2d end = corners.back();
  const Eigen::Vector2d from = xy.back();
  const int steps = static_cast<int>(std::ceil((end - from).norm()));
  for (int j = 1; j <= steps; ++j) xy.push_back(from + (end - from) * (double(j) / steps));
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector2d& p : xy) {
    if (!out.empty() && (p - out.back().head<2>()).norm() < 0.05) continue;
    out.emplace_back(p.x(), p.y(), 0.02 * p.x() + 3.0);
  }
  return out;
}

// On foot: along a corridor, a turn, a U-turn back along the same line, then across the first leg.
std::vector<Eigen::Vector3d> WalkingPath() {
  return RoundedPath({{0, 0}, {60, 0}, {60, 40}, {62, 41}, {60, 42}, {60, 20}, {30, 20}, {30, -25}, {0, -25}},
                     1.0);
}

// By car: around a block, down its first street again, then across it.
std::vector<Eigen::Vector3d> DrivingPath() {
  return RoundedPath({{0, 0}, {150, 0}, {150, 120}, {0, 120}, {0, 0}, {80, 0}, {80, -80}}, 10.0);
}

struct PathWorld {
  World world;
  std::vector<Eigen::Vector3d> path;
  std::unique_ptr<test::BruteMesh> brute;
};

const PathWorld& Get(const std::string& kind, bool vehicle, std::uint64_t seed = 1) {
  static std::map<std::tuple<std::string, bool, std::uint64_t>, PathWorld> cache;
  const auto key = std::make_tuple(kind, vehicle, seed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    PathWorld w;
    w.path = vehicle ? DrivingPath() : WalkingPath();
    WorldParams params;
    params.vehicle_mode = vehicle;
    Rng rng(seed);
    w.world = BuildWorldAlongPath(kind, w.path, params, rng);
    w.brute = std::make_unique<test::BruteMesh>(w.world.mesh);
    it = cache.emplace(key, std::move(w)).first;
  }
  return it->second;
}

class PathWorldTest : public ::testing::TestWithParam<std::tuple<std::string, bool>> {
 protected:
  const std::string& Kind() const { return std::get<0>(GetParam()); }
  bool Vehicle() const { return std::get<1>(GetParam()); }
  const PathWorld& World_() const { return Get(Kind(), Vehicle()); }
};

TEST_P(PathWorldTest, MeshIsValidAndTheRouteIsThePath) {
  const World& w = World_().world;
  EXPECT_EQ(w.name, Kind());
  ASSERT_GT(w.mesh.NumTriangles(), 1000u);
  ASSERT_EQ(w.mesh.triangle_material.size(), w.mesh.NumTriangles());
  ASSERT_EQ(w.materials.size(), static_cast<std::size_t>(kNumMaterials));
  std::size_t degenerate = 0, bad = 0;
  for (std::size_t t = 0; t < w.mesh.NumTriangles(); ++t) {
    const Eigen::Vector3i& tri = w.mesh.triangles[t];
    bad += tri.minCoeff() < 0 || tri.maxCoeff() >= static_cast<int>(w.mesh.vertices.size()) ||
           w.mesh.triangle_material[t] < 0 || w.mesh.triangle_material[t] >= kNumMaterials;
    degenerate += !(TriangleArea(w.mesh, t) > 1e-6);
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(degenerate, 0u);
  ASSERT_EQ(w.route.size(), World_().path.size());
  for (std::size_t i = 0; i < w.route.size(); ++i) ASSERT_EQ(w.route[i].position_world, World_().path[i]);
  for (const Eigen::Vector3f& v : w.mesh.vertices) {
    ASSERT_TRUE((v.cast<double>().array() >= w.bounds_min.array() - 1e-6).all());
    ASSERT_TRUE((v.cast<double>().array() <= w.bounds_max.array() + 1e-6).all());
  }
}

TEST_P(PathWorldTest, SegmentsTileTheRouteWithTheKindsLabels) {
  const World& w = World_().world;
  ASSERT_FALSE(w.segments.empty());
  EXPECT_EQ(w.segments.front().start_m, 0.0);
  EXPECT_NEAR(w.segments.back().end_m, RouteLength(w.route), 1e-6);
  std::set<std::string> labels;
  for (std::size_t k = 0; k < w.segments.size(); ++k) {
    EXPECT_GT(w.segments[k].end_m, w.segments[k].start_m);
    if (k > 0) {
      EXPECT_EQ(w.segments[k].start_m, w.segments[k - 1].end_m);
    }
    labels.insert(w.segments[k].label);
    if (w.segments[k].label == "degenerate") {
      EXPECT_NEAR(w.segments[k].end_m - w.segments[k].start_m, WorldParams{}.degenerate_length_m, 1e-9);
    }
  }
  const std::set<std::string> expected =
      Kind() == "corridor" ? std::set<std::string>{"corridor", "degenerate"}
      : Kind() == "mixed"  ? std::set<std::string>{"corridor", "degenerate", "open"}
                           : std::set<std::string>{"open"};
  EXPECT_EQ(labels, expected);
}

// Horizontal clearance of everything but the ground, probed above the ground track: walking 0.8 m at 1.0 and
// 1.8 m as the procedural worlds promise; driving, the ground 1.0 and 1.73 m below and nothing within 2.4 m
// at 3 m (the car and its LiDAR at KITTI's 1.73 m).
TEST_P(PathWorldTest, PathKeepsClearOfTheMesh) {
  const PathWorld& w = World_();
  const std::vector<std::pair<double, double>> probes =
      Vehicle() ? std::vector<std::pair<double, double>>{{1.0, 0.95}, {1.73, 1.65}, {3.0, 2.4}}
                : std::vector<std::pair<double, double>>{{1.0, 0.8}, {1.8, 0.8}};
  for (const auto& [p, s] : test::SampleRoute(w.world.route, 0.5)) {
    for (const auto& [height, clearance] : probes) {
      ASSERT_GE(w.brute->Distance(p + Eigen::Vector3d(0, 0, height), clearance), clearance)
          << "at " << s << " m along the path, " << height << " m up";
    }
  }
}

TEST_P(PathWorldTest, GroundFollowsThePathHeight) {
  const PathWorld& w = World_();
  double worst = 0.0;
  for (std::size_t i = 0; i < w.path.size(); i += 3) {
    const auto hit = w.brute->Cast(w.path[i] + Eigen::Vector3d(0, 0, 0.5), -Eigen::Vector3d::UnitZ(), 2.0);
    ASSERT_TRUE(hit) << "no ground under path point " << i;
    worst = std::max(worst, std::abs(*hit - 0.5));
  }
  EXPECT_LT(worst, 0.03);
}

// Scenery stands beside the path: sideways rays at 1.2 m hit something within the kind's reach often (less
// than always: crossings, empty lots, and the inside of turns tighter than a corridor's half width stay
// open).
TEST_P(PathWorldTest, SceneryLinesThePath) {
  const PathWorld& w = World_();
  const double reach = Vehicle() ? 45.0 : (Kind() == "corridor" ? 2.5 : 25.0);
  int rays = 0, hits = 0;
  for (std::size_t i = 2; i + 2 < w.path.size(); i += 4) {
    const Eigen::Vector3d d = (w.path[i + 2] - w.path[i - 2]).normalized();
    const Eigen::Vector3d left = Eigen::Vector3d(-d.y(), d.x(), 0.0).normalized();
    for (const double side : {-1.0, 1.0}) {
      ++rays;
      hits += w.brute->Cast(w.path[i] + Eigen::Vector3d(0, 0, 1.2), side * left, reach).has_value();
    }
  }
  EXPECT_GT(hits, (Kind() == "corridor" ? 0.7 : 0.35) * rays) << hits << " of " << rays;
}

TEST_P(PathWorldTest, SameSeedSameWorld) {
  WorldParams params;
  params.vehicle_mode = Vehicle();
  Rng rng(1);
  const World again = BuildWorldAlongPath(Kind(), World_().path, params, rng);
  const World& w = World_().world;
  ASSERT_EQ(again.mesh.vertices.size(), w.mesh.vertices.size());
  EXPECT_TRUE(std::equal(w.mesh.vertices.begin(), w.mesh.vertices.end(), again.mesh.vertices.begin()));
  const World& other = Get(Kind(), Vehicle(), 2).world;
  EXPECT_FALSE(other.mesh.vertices.size() == w.mesh.vertices.size() &&
               std::equal(w.mesh.vertices.begin(), w.mesh.vertices.end(), other.mesh.vertices.begin()));
}

INSTANTIATE_TEST_SUITE_P(AllKinds, PathWorldTest,
                         ::testing::Combine(::testing::Values("open", "campus", "corridor", "mixed"),
                                            ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<std::string, bool>>& param_info) {
                           return std::get<0>(param_info.param) +
                                  (std::get<1>(param_info.param) ? "_vehicle" : "_walking");
                         });

// Indoors the walls stand at the corridor's half width, also where the path came back along itself, and
// open up where it crosses itself.
TEST(PathCorridorTest, WallsAtHalfWidthAndOpenAtCrossings) {
  const PathWorld& w = Get("corridor", false);
  const WorldParams defaults;
  std::vector<double> widths;
  for (std::size_t i = 5; i + 5 < 55; i += 2) {  // the first leg, along +x
    const Eigen::Vector3d o = w.path[i] + Eigen::Vector3d(0, 0, 1.2);
    const auto l = w.brute->Cast(o, Eigen::Vector3d::UnitY(), 5.0),
               r = w.brute->Cast(o, -Eigen::Vector3d::UnitY(), 5.0);
    if (l && r) widths.push_back(*l + *r);
  }
  ASSERT_GT(widths.size(), 15u);
  std::sort(widths.begin(), widths.end());
  const double median = widths[widths.size() / 2];
  EXPECT_GE(median, defaults.corridor_width_min_m - 1e-3);
  EXPECT_LE(median, defaults.corridor_width_max_m + 1e-3);
  // The last leg (y = -25 back to x = 0) crosses nothing; the path at (30, 0) crosses the first leg: from
  // there one sees down the first leg both ways.
  const Eigen::Vector3d crossing(30.0, 0.0, 0.02 * 30.0 + 3.0 + 1.2);
  EXPECT_FALSE(w.brute->Cast(crossing, Eigen::Vector3d::UnitY(), 2.5).has_value());
  const auto ceiling = w.brute->Cast(crossing, Eigen::Vector3d::UnitZ(), 5.0);
  ASSERT_TRUE(ceiling);
  EXPECT_NEAR(*ceiling + 1.2, defaults.corridor_height_m, 0.35);
}

TEST(PathWorldErrors, BadPathsAndKindsAreNamed) {
  Rng rng(1);
  const WorldParams params;
  EXPECT_THROW(BuildWorldAlongPath("moon", WalkingPath(), params, rng), InputError);
  EXPECT_THROW(BuildWorldAlongPath("open", {Eigen::Vector3d::Zero()}, params, rng), InputError);
  EXPECT_THROW(BuildWorldAlongPath("open", {Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)}, params, rng),
               InputError);  // 1 m: too short
  EXPECT_THROW(
      BuildWorldAlongPath(
          "open", {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(9, 0, 0)}, params, rng),
      InputError);  // a repeated point
}

}  // namespace
}  // namespace pgff::sim
