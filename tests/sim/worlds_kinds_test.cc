// What each world kind promises: plain, constant-width degenerate corridors and repetitive featured ones,
// turns, true campus revisits and identical-looking distinct intersections; parameters and materials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/sim/worlds.h"
#include "worlds_test_util.h"

namespace pgff::sim {
namespace {

using test::GetWorld;
using test::SampleRoute;

double WrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

Eigen::Vector3d RouteDirection(const std::vector<RouteWaypoint>& route, std::size_t i) {
  const std::size_t a = i > 0 ? i - 1 : 0, b = std::min(i + 1, route.size() - 1);
  Eigen::Vector3d d = route[b].position_world - route[a].position_world;
  d.z() = 0.0;
  return d.normalized();
}

std::vector<double> WaypointDistances(const std::vector<RouteWaypoint>& route) {
  std::vector<double> s(route.size(), 0.0);
  for (std::size_t i = 1; i < route.size(); ++i) {
    s[i] = s[i - 1] + (route[i].position_world - route[i - 1].position_world).norm();
  }
  return s;
}

struct CrossSection {
  double width_m;
  double height_m;
};

// Wall-to-wall width (horizontal rays left and right, 1.5 m up) and floor-to-ceiling height at waypoint i.
std::optional<CrossSection> MeasureCrossSection(const test::Built& b, std::size_t i) {
  const std::vector<RouteWaypoint>& route = b.world.route;
  const Eigen::Vector3d d = RouteDirection(route, i), left(-d.y(), d.x(), 0.0);
  const Eigen::Vector3d origin = route[i].position_world + Eigen::Vector3d(0, 0, 1.5);
  const auto l = b.brute->Cast(origin, left, 20.0), r = b.brute->Cast(origin, -left, 20.0);
  const auto up = b.brute->Cast(origin, Eigen::Vector3d::UnitZ(), 20.0);
  if (!l || !r || !up) return std::nullopt;
  return CrossSection{*l + *r, *up + 1.5};
}

class CorridorKindsTest : public ::testing::TestWithParam<std::tuple<std::string, std::uint64_t>> {
 protected:
  const test::Built& Get() const { return GetWorld(std::get<0>(GetParam()), std::get<1>(GetParam())); }
};

TEST_P(CorridorKindsTest, DegenerateStretchIsLongPlainAndOfCorridorWidth) {
  const test::Built& b = Get();
  const WorldParams defaults;
  const std::vector<double> s = WaypointDistances(b.world.route);
  int long_segments = 0;
  for (const RouteSegment& seg : b.world.segments) {
    if (seg.label != "degenerate") continue;
    ASSERT_GE(seg.end_m - seg.start_m, 50.0);
    ASSERT_GE(seg.end_m - seg.start_m, defaults.degenerate_length_m);
    ++long_segments;
    double w_min = 1e9, w_max = -1e9, h_min = 1e9, h_max = -1e9;
    int measured = 0;
    for (std::size_t i = 1; i + 1 < b.world.route.size(); ++i) {
      if (s[i] < seg.start_m + 1.0 || s[i] > seg.end_m - 1.0) continue;
      const auto cs = MeasureCrossSection(b, i);
      ASSERT_TRUE(cs) << "open to the sky at " << s[i] << " m";
      w_min = std::min(w_min, cs->width_m);
      w_max = std::max(w_max, cs->width_m);
      h_min = std::min(h_min, cs->height_m);
      h_max = std::max(h_max, cs->height_m);
      ++measured;
    }
    EXPECT_GE(measured, 45);
    // Nothing distinguishes one place from another: same width and height everywhere.
    EXPECT_LT(w_max - w_min, 0.01);
    EXPECT_LT(h_max - h_min, 0.01);
    EXPECT_GE(w_min, defaults.corridor_width_min_m - 1e-3);
    EXPECT_LE(w_max, defaults.corridor_width_max_m + 1e-3);
    EXPECT_GE(h_min, defaults.corridor_height_m - 0.2 - 1e-3);
    EXPECT_LE(h_max, defaults.corridor_height_m + 0.3 + 1e-3);
  }
  EXPECT_EQ(long_segments, 1);
}

TEST_P(CorridorKindsTest, FeaturedCorridorHasRepeatingDoorsOrPillars) {
  const test::Built& b = Get();
  const std::vector<double> s = WaypointDistances(b.world.route);
  std::vector<double> widths;
  for (const RouteSegment& seg : b.world.segments) {
    if (seg.label != "corridor") continue;
    for (std::size_t i = 2; i + 2 < b.world.route.size(); ++i) {
      if (s[i] < seg.start_m || s[i] > seg.end_m) continue;
      // Straight stretches only: in a turn the sideways rays would run along the other leg.
      if (RouteDirection(b.world.route, i - 2).dot(RouteDirection(b.world.route, i + 2)) < 0.9999) continue;
      if (const auto cs = MeasureCrossSection(b, i)) widths.push_back(cs->width_m);
    }
  }
  ASSERT_GE(widths.size(), 30u);
  std::vector<double> sorted = widths;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double nominal = sorted[sorted.size() / 2];
  EXPECT_GE(nominal, 2.5 - 1e-3);
  EXPECT_LE(nominal, 4.0 + 1e-3);
  // Door recesses widen the section, pillars narrow it.
  const auto featured =
      std::count_if(widths.begin(), widths.end(), [&](double w) { return std::abs(w - nominal) > 0.1; });
  EXPECT_GE(featured, 5);
}

INSTANTIATE_TEST_SUITE_P(CorridorAndMixed, CorridorKindsTest,
                         ::testing::Combine(::testing::Values("corridor", "mixed"),
                                            ::testing::Values(std::uint64_t{1}, std::uint64_t{2})),
                         test::KindSeedName);

TEST(CorridorWorldTest, TurnsAtLeastTwiceAndHonoursTheLength) {
  WorldParams params;
  params.route_length_m = 220.0;
  Rng rng(9);
  const World w = BuildWorld("corridor", params, rng);
  EXPECT_GE(RouteLength(w.route), 220.0);
  double turning = 0.0;
  for (std::size_t i = 1; i + 1 < w.route.size(); ++i) {
    const Eigen::Vector3d a = RouteDirection(w.route, i - 1), c = RouteDirection(w.route, i + 1);
    turning += std::abs(WrapAngle(std::atan2(c.y(), c.x()) - std::atan2(a.y(), a.x()))) / 2.0;
  }
  EXPECT_GE(turning, 2.0 * 0.95 * M_PI / 2.0);
}

// Revisit events: runs of route points within 5 m of an earlier point from which the route had gone at
// least 50 m away. Each event records whether it repeats an earlier heading or crosses at another.
struct RevisitEvents {
  int count = 0;
  int same_heading = 0;
  int other_heading = 0;
};

RevisitEvents CountRevisits(const std::vector<RouteWaypoint>& route) {
  const auto samples = SampleRoute(route, 1.0);
  const std::size_t n = samples.size();
  std::vector<Eigen::Vector2d> p(n), dir(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = samples[k].first.head<2>();
  for (std::size_t k = 0; k < n; ++k)
    dir[k] = (p[std::min(k + 1, n - 1)] - p[k > 0 ? k - 1 : 0]).normalized();
  std::vector<bool> revisit(n, false), same(n, false), other(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    double farthest = 0.0;
    for (std::size_t k = j + 1; k < n; ++k) {
      const double d = (p[k] - p[j]).norm();
      farthest = std::max(farthest, d);
      if (farthest < 50.0 || d >= 5.0) continue;
      revisit[k] = true;
      const double cos_angle = dir[k].dot(dir[j]);
      if (cos_angle > std::cos(M_PI / 6.0)) same[k] = true;
      if (cos_angle < std::cos(M_PI / 3.0)) other[k] = true;
    }
  }
  RevisitEvents e;
  for (std::size_t k = 0; k < n;) {
    if (!revisit[k]) {
      ++k;
      continue;
    }
    bool s = false, o = false;
    for (; k < n && revisit[k]; ++k) {
      s = s || same[k];
      o = o || other[k];
    }
    ++e.count;
    e.same_heading += s;
    e.other_heading += o;
  }
  return e;
}

class CampusTest : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(CampusTest, RouteTrulyRevisitsPlacesFromSameAndOtherHeadings) {
  const RevisitEvents e = CountRevisits(GetWorld("campus", GetParam()).world.route);
  EXPECT_GE(e.count, 2);
  EXPECT_GE(e.same_heading, 1);
  EXPECT_GE(e.other_heading, 1);
}

struct Corner {
  Eigen::Vector3d apex;
  double heading_in, heading_out;
};

std::vector<Corner> FindCorners(const std::vector<RouteWaypoint>& route) {
  std::vector<double> heading(route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Eigen::Vector3d d = RouteDirection(route, i);
    heading[i] = std::atan2(d.y(), d.x());
  }
  constexpr std::size_t kWindow = 8;  // waypoints, about the length of a rounded street corner
  std::vector<Corner> corners;
  for (std::size_t i = kWindow; i + kWindow < route.size();) {
    if (std::abs(WrapAngle(heading[i + kWindow] - heading[i - kWindow])) < M_PI / 3.0) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end + kWindow < route.size() &&
           std::abs(WrapAngle(heading[end + kWindow] - heading[end - kWindow])) >= M_PI / 3.0) {
      ++end;
    }
    const std::size_t mid = (i + end) / 2;
    corners.push_back({route[mid].position_world, heading[i - kWindow],
                       heading[std::min(end + kWindow, route.size() - 1)]});
    i = end + 1;
  }
  return corners;
}

std::vector<std::optional<double>> Ring(const test::Built& b, const Eigen::Vector3d& at, int rays,
                                        double range) {
  std::vector<std::optional<double>> r;
  for (int k = 0; k < rays; ++k) {
    const double a = 2.0 * M_PI * k / rays;
    r.push_back(
        b.brute->Cast(at + Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(std::cos(a), std::sin(a), 0), range));
  }
  return r;
}

// Share of the rays that hit something in either scan on which both scans agree within 0.3 m.
double Agreement(const std::vector<std::optional<double>>& a, const std::vector<std::optional<double>>& b) {
  int agree = 0, seen = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k] && !b[k]) continue;
    ++seen;
    agree += a[k] && b[k] && std::abs(*a[k] - *b[k]) < 0.3;
  }
  return seen > 0 ? static_cast<double>(agree) / seen : 0.0;
}

TEST_P(CampusTest, DistinctIntersectionsLookAlike) {
  const test::Built& b = GetWorld("campus", GetParam());
  const std::vector<Corner> corners = FindCorners(b.world.route);
  ASSERT_GE(corners.size(), 6u);
  constexpr int kRays = 72;
  double best = 0.0, shifted = 1.0;
  int pairs = 0;
  for (std::size_t a = 0; a < corners.size(); ++a) {
    for (std::size_t c = a + 1; c < corners.size(); ++c) {
      const Corner &x = corners[a], &y = corners[c];
      if ((x.apex - y.apex).head<2>().norm() < 30.0) continue;  // different places only
      if (std::abs(WrapAngle(x.heading_in - y.heading_in)) > 0.35 ||
          std::abs(WrapAngle(x.heading_out - y.heading_out)) > 0.35) {
        continue;
      }
      ++pairs;
      const auto rx = Ring(b, x.apex, kRays, 60.0), ry = Ring(b, y.apex, kRays, 60.0);
      ASSERT_GE(std::count_if(rx.begin(), rx.end(), [](const auto& r) { return r.has_value(); }), kRays / 3);
      if (Agreement(rx, ry) > best) {
        best = Agreement(rx, ry);
        // Control: the same place seen from 6 m further along its incoming street looks different.
        const Eigen::Vector3d along(std::cos(x.heading_in), std::sin(x.heading_in), 0.0);
        shifted = Agreement(rx, Ring(b, x.apex - 6.0 * along, kRays, 60.0));
      }
    }
  }
  ASSERT_GE(pairs, 1);
  // The same turn at two intersections 40 m apart: the horizontal scans nearly coincide.
  EXPECT_GE(best, 0.8);
  EXPECT_LT(shifted, 0.5);
  RecordProperty("aliased_agreement", std::to_string(best));
  RecordProperty("shifted_agreement", std::to_string(shifted));
}

INSTANTIATE_TEST_SUITE_P(Seeds, CampusTest, ::testing::Values(std::uint64_t{1}, std::uint64_t{2}));

class VehicleModeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(VehicleModeTest, DrivesFasterSlowsForTurnsAndKeepsClear) {
  WorldParams params;
  params.vehicle_mode = true;
  Rng rng(3);
  const World w = BuildWorld(GetParam(), params, rng);
  double max_speed = 0.0;
  for (const RouteWaypoint& p : w.route) max_speed = std::max(max_speed, p.speed_mps);
  EXPECT_NEAR(max_speed, params.vehicle_speed_mps, 1e-9);
  for (const Corner& c : FindCorners(w.route)) {
    double apex_speed = 1e9;
    for (const RouteWaypoint& p : w.route) {
      if ((p.position_world - c.apex).norm() < 1.0) apex_speed = std::min(apex_speed, p.speed_mps);
    }
    EXPECT_LT(apex_speed, 0.6 * params.vehicle_speed_mps);
  }
  // Wider corners than on foot, and a roof-mounted sensor: clear of everything at 1.8 m, of anything tall
  // by 1.5 m.
  const test::BruteMesh brute(w.mesh);
  for (const auto& [p, s] : SampleRoute(w.route, 1.0)) {
    ASSERT_GE(brute.Distance(p + Eigen::Vector3d(0, 0, 1.8), 0.8), 0.8) << "obstacle near " << s << " m";
    ASSERT_GE(brute.Distance(p + Eigen::Vector3d(0, 0, 2.5), 1.5), 1.5) << "tall obstacle near " << s << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(Outdoor, VehicleModeTest, ::testing::Values("open", "campus"));

TEST(DynamicObjectTest, FollowsItsClosedPathAtSpeedFacingTheWayItGoes) {
  DynamicObject o;
  o.path_world = {{0, 0, 0}, {10, 0, 0}, {10, 5, 1}, {0, 5, 1}};
  o.speed_mps = 2.0;
  o.phase_m = 3.0;
  const double perimeter = 10 + std::sqrt(26.0) + 10 + std::sqrt(26.0);
  const auto pos = [&](double t) { return Eigen::Vector3d(o.T_world_object(t).topRightCorner<3, 1>()); };
  EXPECT_NEAR((pos(0.0) - Eigen::Vector3d(3, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pos(2.0) - Eigen::Vector3d(7, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pos(perimeter / 2.0) - pos(0.0)).norm(), 0.0, 1e-9);   // once round
  EXPECT_NEAR((pos(-perimeter / 2.0) - pos(0.0)).norm(), 0.0, 1e-9);  // and backwards in time
  const Eigen::Matrix4d T = o.T_world_object(7.5);                    // s = 18: on the return leg at y = 5
  EXPECT_NEAR(T(1, 3), 5.0, 1e-9);
  EXPECT_NEAR(T(0, 0), -1.0, 1e-12);                 // facing -x
  const Eigen::Matrix4d T2 = o.T_world_object(4.5);  // s = 12: on the rising side leg
  const Eigen::Vector3d heading = T2.topLeftCorner<3, 3>().col(0);
  EXPECT_NEAR(std::atan2(heading.y(), heading.x()), M_PI / 2.0, 1e-12);
  EXPECT_NEAR(heading.z(), 0.0, 1e-12);  // yaw only, even where the path climbs
}

TEST(WorldParamsTest, DefaultsAreValidAndBadValuesAreNamed) {
  WorldParams params;
  EXPECT_TRUE(params.Validate().empty());
  int fields = 0;
  params.VisitFields([&](const char*, auto&, const char*, const char*) { ++fields; });
  EXPECT_EQ(fields, 34);  // 20, 9 of the realism block (leaf_scale the last) and 5 of the degenerate worlds (issue 20)
  params.corridor_width_min_m = 4.5;  // above the maximum
  params.num_dynamic = -1;
  const ValidationErrors errors = params.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("corridor_width_max_m"), std::string::npos);
  EXPECT_NE(errors[1].find("num_dynamic"), std::string::npos);
  Rng rng(1);
  EXPECT_THROW(BuildWorld("corridor", params, rng), InputError);
  EXPECT_THROW(BuildWorld("forest", WorldParams{}, rng), InputError);
}

TEST(MaterialsTest, ReflectancesArePlausibleForTheNearInfrared) {
  const std::vector<Material> m = StandardMaterials();
  ASSERT_EQ(m.size(), static_cast<std::size_t>(kNumMaterials));
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_FALSE(m[i].name.empty());
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(m[i].name, m[j].name);
  }
  EXPECT_LT(m[kMatGlass].reflectance, 0.1f);
  EXPECT_LT(m[kMatAsphalt].reflectance, m[kMatConcrete].reflectance);
  EXPECT_GT(m[kMatFoliage].reflectance, m[kMatAsphalt].reflectance);
  EXPECT_GT(m[kMatPlaster].reflectance, m[kMatBrick].reflectance);
}

}  // namespace
}  // namespace pgff::sim
