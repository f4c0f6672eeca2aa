// The mixed world: open ground west of a building, in through its entrance, along its corridor (with a
// degenerate stretch), out through the far entrance and on across open ground to the east.
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

constexpr double kRouteClearanceM = 1.5;
constexpr double kFloorZ = 0.0;
constexpr double kGroundBelowFloorM = 0.02;  // a threshold step, so floor and ground never coincide

constexpr double kOpenCornerRadiusM = 3.0;

// A polyline from `from` that goes first_m along main_dir, then alternates perpendicular and main_dir legs
// until, with its turns rounded, it is length_m long. Monotone along main_dir, so it never crosses itself.
std::vector<Eigen::Vector2d> Staircase(const Eigen::Vector2d& from, const Eigen::Vector2d& main_dir,
                                       double first_m, double length_m, Rng& rng) {
  std::vector<Eigen::Vector2d> pts = {from, from + main_dir * first_m};
  double total = first_m;
  const auto rounded = [&] {
    return total - 0.43 * kOpenCornerRadiusM * static_cast<double>(pts.size() - 1);
  };
  for (bool along = false; rounded() < length_m; along = !along) {
    const Eigen::Vector2d side =
        Eigen::Vector2d(-main_dir.y(), main_dir.x()) * (rng.Uniform() < 0.5 ? 1.0 : -1.0);
    const double leg = along ? rng.Uniform(15.0, 30.0) : rng.Uniform(12.0, 30.0);
    pts.push_back(pts.back() + (along ? main_dir : side) * leg);
    total += leg;
  }
  return pts;
}

Footprint BuildingAround(const CorridorLayout& c, Rng& rng) {
  Footprint f{c.centerline_xy.front(), c.centerline_xy.front()};
  for (const Eigen::Vector2d& p : c.centerline_xy) {
    f.min_xy = f.min_xy.cwiseMin(p);
    f.max_xy = f.max_xy.cwiseMax(p);
  }
  // Rooms behind the corridor walls; the entrances are flush with the west and east facades.
  const double margin_y = c.HalfWidth() + rng.Uniform(2.5, 5.0);
  f.min_xy.y() -= margin_y;
  f.max_xy.y() += margin_y;
  return f;
}

void AddEntranceBuilding(const CorridorLayout& c, const Footprint& f, double top_z,
                         const BuildingStyle& style, TriangleMesh& mesh) {
  const double base_z = kFloorZ - 0.5;
  const double x0 = f.min_xy.x(), x1 = f.max_xy.x(), y0 = f.min_xy.y(), y1 = f.max_xy.y();
  const auto entrance = [&](double center_m) {
    return WallOpening{center_m, c.width_m,     kFloorZ - base_z, kFloorZ + c.height_m - base_z,
                       0.0,      style.material};
  };
  AddWall(mesh, {x0, y0}, {x0, y1}, base_z, top_z, style.material,
          {entrance(c.centerline_xy.front().y() - y0)});
  AddWall(mesh, {x1, y1}, {x1, y0}, base_z, top_z, style.material,
          {entrance(y1 - c.centerline_xy.back().y())});
  AddFacade(mesh, {x0, y1}, {x1, y1}, base_z, kFloorZ, top_z, style);
  AddFacade(mesh, {x1, y0}, {x0, y0}, base_z, kFloorZ, top_z, style);
  AddQuad(mesh, {x0, y0, top_z}, {x1, y0, top_z}, {x1, y1, top_z}, {x0, y1, top_z}, kMatConcrete);
}

Footprint RouteBox(const RoutePlan& plan, const Footprint& building) {
  Footprint box = building;
  for (const RouteCorner& c : plan.corners) {
    box.min_xy = box.min_xy.cwiseMin(c.xy);
    box.max_xy = box.max_xy.cwiseMax(c.xy);
  }
  return box;
}

void FurnishOpenGround(const Footprint& area, const Footprint& building, OutdoorPlacer& placer,
                       std::vector<Footprint>& paved, Rng& rng) {
  placer.Occupy(building.Grown(1.0));
  for (int attempt = 0; attempt < 30; ++attempt) {
    const Eigen::Vector2d c(rng.Uniform(area.min_xy.x(), area.max_xy.x()),
                            rng.Uniform(area.min_xy.y(), area.max_xy.y()));
    const Footprint park = Footprint::Around(c, rng.Uniform(10.0, 18.0), 8.0);
    if (!placer.IsFree(park.Grown(1.0), 0.0)) continue;
    placer.AddCarPark(park, rng);
    paved.push_back(park);
    break;
  }
  const int num_buildings = static_cast<int>(area.Size().prod() / 5000.0);
  for (int k = 0; k < num_buildings; ++k) {
    const Eigen::Vector2d c(rng.Uniform(area.min_xy.x(), area.max_xy.x()),
                            rng.Uniform(area.min_xy.y(), area.max_xy.y()));
    const BuildingStyle style = DrawBuildingStyle(rng);
    const Footprint f = Footprint::Around(c, rng.Uniform(4.0, 12.0), rng.Uniform(4.0, 12.0));
    placer.AddBuildingIfFree(f, style.storey_m * static_cast<double>(1 + rng.UniformIndex(5)), style, 3.0);
  }
  placer.Scatter(area, 2.5, 1.0, 0.8, rng);
}

// West staircase to the entrance, the corridor, east staircase from the exit.
RoutePlan MixedRoutePlan(const CorridorLayout& corridor, const WorldParams& params, double length_m,
                         Rng& rng) {
  // Open stretches on both sides make up the rest of the length (rounded corners cost a little).
  double corridor_m = -0.43 * corridor.HalfWidth() * static_cast<double>(corridor.legs.size() - 1);
  for (std::size_t i = 0; i < corridor.legs.size(); ++i) corridor_m += corridor.LegLength(i);
  const double open_m = std::max(50.0, 0.5 * (length_m - corridor_m) + 5.0);
  std::vector<Eigen::Vector2d> west = Staircase(corridor.centerline_xy.front(), -Eigen::Vector2d::UnitX(),
                                                rng.Uniform(12.0, 20.0), open_m, rng);
  std::reverse(west.begin(), west.end());
  const std::vector<Eigen::Vector2d> east = Staircase(corridor.centerline_xy.back(), Eigen::Vector2d::UnitX(),
                                                      rng.Uniform(12.0, 20.0), open_m, rng);
  const double open_speed = params.outdoor_speed_mps;  // mixed is walked: a vehicle cannot use the corridor
  RoutePlan plan(west.front());
  for (std::size_t k = 1; k < west.size(); ++k) plan.LineTo(west[k], open_speed, "open", kOpenCornerRadiusM);
  AppendCorridorRoute(corridor, params.walking_speed_mps, 0.0, plan);
  for (std::size_t k = 1; k < east.size(); ++k) plan.LineTo(east[k], open_speed, "open", kOpenCornerRadiusM);
  return plan;
}

HeightGrid MixedGround(const Footprint& extent, const Footprint& building, const WorldParams& params,
                       Rng& rng) {
  // No overall grade: the ground must meet the level floor at both entrances, so it flattens towards them.
  WorldParams ground_params = params;
  ground_params.ground_max_slope = 0.0;
  return MakeOutdoorGround(extent, ground_params, rng, kFloorZ - kGroundBelowFloorM,
                           [&](const Eigen::Vector2d& xy) {
                             const double t = std::clamp((building.DistanceTo(xy) - 2.0) / 15.0, 0.0, 1.0);
                             return t * t * (3.0 - 2.0 * t);
                           });
}

void AddMixedGround(const HeightGrid& ground, const Footprint& building, const std::vector<Footprint>& paved,
                    const std::vector<RouteWaypoint>& route, TriangleMesh& mesh) {
  const RouteXy path(route, 0.5);
  const Footprint inside = building.Grown(-1.0 - 1e-6);  // cells entirely under the building are left out
  AddGround(
      mesh, ground,
      [&](const Eigen::Vector2d& xy) -> int {
        for (const Footprint& f : paved) {
          if (f.Contains(xy)) return kMatAsphalt;
        }
        return path.DistanceTo(xy, 2.0) < 2.0 ? kMatConcrete : kMatGrass;  // paved footpaths along the route
      },
      [&](const Eigen::Vector2d& xy) { return inside.Contains(xy); });
}

}  // namespace

}  // namespace pgff::sim::internal

namespace pgff::sim {

World BuildMixedWorld(const WorldParams& params, Rng& rng) {
  using namespace internal;
  WorldStreams streams(rng, "mixed");
  Rng& layout_rng = streams.layout;
  const double length_m = params.route_length_m > 0.0 ? params.route_length_m : DefaultRouteLength("mixed");
  CorridorRequest request;
  request.min_centerline_m = std::max(110.0, 0.4 * length_m);
  request.monotone_x = true;
  const CorridorLayout corridor = MakeCorridorLayout(params, request, layout_rng);
  const Footprint building = BuildingAround(corridor, layout_rng);
  const BuildingStyle style = DrawBuildingStyle(layout_rng);
  const double top_z = kFloorZ + corridor.height_m + layout_rng.Uniform(0.6, 7.0);
  const RoutePlan plan = MixedRoutePlan(corridor, params, length_m, layout_rng);
  const Footprint extent = RouteBox(plan, building).Grown(25.0);
  const HeightGrid ground = MixedGround(extent, building, params, layout_rng);
  const HeightFunction walk_z = [&](const Eigen::Vector2d& xy) {
    return building.Contains(xy) ? kFloorZ : ground.HeightAt(xy);
  };
  const double max_speed = std::max(params.outdoor_speed_mps, params.walking_speed_mps);
  SampledRoute route = FinishRoute(plan, params, max_speed, streams.stops, walk_z);
  PGFF_CHECK(RouteLength(route.waypoints) >= length_m, "mixed route {:.1f} m shorter than {:.1f} m",
             RouteLength(route.waypoints), length_m);

  World world;
  world.name = "mixed";
  AddCorridorGeometry(corridor, false, world.mesh);
  AddEntranceBuilding(corridor, building, top_z, style, world.mesh);
  OutdoorPlacer placer(world.mesh, ground, route.waypoints, kRouteClearanceM + 0.2);
  std::vector<Footprint> paved;
  FurnishOpenGround(extent.Grown(-5.0), building, placer, paved, layout_rng);
  AddMixedGround(ground, building, paved, route.waypoints, world.mesh);
  world.route = std::move(route.waypoints);
  world.segments = std::move(route.segments);
  FinishWorld(world, params, walk_z, streams);
  return world;
}

}  // namespace pgff::sim
