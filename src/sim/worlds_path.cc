// Worlds built along a given path (BuildWorldAlongPath): the route is the path, the scenery lines it.
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "worlds_path_internal.h"

namespace pgff::sim {

namespace {

using internal::IsCorridorLabel;
using internal::LabelAt;
using internal::PathIndex;

std::vector<RouteWaypoint> RouteFromPath(const std::vector<Eigen::Vector3d>& path_world) {
  if (path_world.size() < 2) {
    throw InputError(fmt::format("a world along a path needs >= 2 path points (got {})", path_world.size()));
  }
  std::vector<RouteWaypoint> route;
  for (std::size_t i = 0; i < path_world.size(); ++i) {
    if (!path_world[i].allFinite()) throw InputError(fmt::format("path point {} is not finite", i));
    if (i > 0 && (path_world[i] - path_world[i - 1]).head<2>().norm() < 1e-3) {
      throw InputError(
          fmt::format("path point {} repeats point {} (closer than 1 mm horizontally)", i, i - 1));
    }
    RouteWaypoint w;
    w.position_world = path_world[i];
    w.speed_mps = 0.0;
    route.push_back(w);
  }
  if (RouteLength(route) < 5.0) {
    throw InputError(
        fmt::format("a world along a path needs a path of >= 5 m (got {:.2f} m)", RouteLength(route)));
  }
  return route;
}

// The route with straight extensions of extend_m beyond both ends, on the grade of the route's last metres,
// so that the street goes on where the path starts and ends (the sensor sees 100 m); before_m is the
// extension's length before the start.
std::vector<RouteWaypoint> Extended(const std::vector<RouteWaypoint>& route, double extend_m,
                                    double* before_m) {
  *before_m = 0.0;
  if (extend_m <= 0.0) return route;
  // Out of an end along the chord from the first point 5 m or more away from it (or from the far end).
  const auto ray = [&](auto first, auto last) {
    const Eigen::Vector3d end = first->position_world;
    Eigen::Vector3d chord = end - std::prev(last)->position_world;
    for (auto it = first; it != last; ++it) {
      if ((end - it->position_world).template head<2>().norm() >= 5.0) {
        chord = end - it->position_world;
        break;
      }
    }
    const double run = chord.head<2>().norm();
    const double grade = std::clamp(chord.z() / run, -0.1, 0.1);
    const int steps = static_cast<int>(std::ceil(extend_m));
    std::vector<RouteWaypoint> points;
    for (int j = 1; j <= steps; ++j) {
      const double d = extend_m * j / steps;
      RouteWaypoint w = *first;
      w.position_world += Eigen::Vector3d(chord.x() / run * d, chord.y() / run * d, grade * d);
      points.push_back(w);
    }
    return points;
  };
  const std::vector<RouteWaypoint> before = ray(route.begin(), route.end());
  std::vector<RouteWaypoint> out(before.rbegin(), before.rend());
  out.insert(out.end(), route.begin(), route.end());
  const std::vector<RouteWaypoint> after = ray(route.rbegin(), route.rend());
  out.insert(out.end(), after.begin(), after.end());
  *before_m = RouteLength(before) + (before.front().position_world - route.front().position_world).norm();
  return out;
}

// Ground materials: road or corridor floor near the path, sidewalk, then grass.
int PathGroundMaterial(const PathIndex& path, const std::vector<RouteSegment>& segments,
                       const internal::StreetLayout& street, const internal::PathCorridorStyle& corridor,
                       const Eigen::Vector2d& xy) {
  const double reach = std::max(street.BuildingLineM(), corridor.half_width_m) + 1.0;
  const int k = path.Nearest(xy, reach);
  if (k < 0) return kMatGrass;
  const double d = (path.Samples()[k].xy - xy).norm();
  if (IsCorridorLabel(LabelAt(segments, path.Samples()[k].s_m))) {
    if (!corridor.vehicle) return d <= corridor.half_width_m + 0.5 ? kMatFloorTile : kMatGrass;
    return d <= corridor.half_width_m - 3.0 ? kMatAsphalt : kMatConcrete;
  }
  if (d <= street.road_half_m) return street.vehicle ? kMatAsphalt : kMatConcrete;
  return d <= street.BuildingLineM() ? kMatConcrete : kMatGrass;
}

}  // namespace

World BuildWorldAlongPath(const std::string& kind, const std::vector<Eigen::Vector3d>& path_world,
                          const WorldParams& params, Rng& rng) {
  const ValidationErrors errors = params.Validate();
  if (!errors.empty()) throw InputError(fmt::format("world parameters: {}", fmt::join(errors, "; ")));
  const auto& kinds = WorldKinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    throw InputError(fmt::format("unknown world '{}' (expected one of {})", kind, fmt::join(kinds, "|")));
  }
  World world;
  world.name = kind;
  world.route = RouteFromPath(path_world);
  internal::WorldStreams streams(rng, "path-" + kind);
  Rng& layout = streams.layout;
  const bool vehicle = params.vehicle_mode;
  world.segments = internal::PlanPathSegments(kind, RouteLength(world.route), params, layout);
  // A corridor walked from end to end is closed there; streets and canyons go on beyond the path.
  const double extend_m = kind == "corridor" && !vehicle ? 0.0 : (vehicle ? 50.0 : 15.0);
  double before_m = 0.0;
  const std::vector<RouteWaypoint> extended = Extended(world.route, extend_m, &before_m);
  const PathIndex path(extended, 0.25, vehicle ? 3.0 : 0.5, -before_m);
  const internal::StreetLayout street = internal::DrawStreetLayout(params, layout);
  const internal::PathCorridorStyle corridor = internal::DrawPathCorridorStyle(params, layout);
  const bool has_corridor = kind == "corridor" || kind == "mixed", has_street = kind != "corridor";

  // Flat (no relief) across the road and the corridor; scenery reaches band_m from the path.
  const double flat_half_m =
      std::max(street.BuildingLineM(), has_corridor ? corridor.half_width_m + 0.5 : 0.0);
  const double band_m = vehicle ? 60.0 : 35.0;
  const HeightGrid ground =
      internal::MakePathGround(path, params, flat_half_m, band_m, vehicle ? 2.0 : 1.0, layout);
  internal::PathPlacer placer(world.mesh, ground, path, street.clearance_m);
  if (has_corridor)
    internal::AddPathCorridor(path, world.segments, corridor, ground, placer, world.mesh, layout);
  if (has_street) {
    internal::FurnishPathStreet(path, world.segments, street, kind == "campus", params.campus_num_landmarks,
                                placer, layout);
  }
  AddGround(
      world.mesh, ground,
      [&](const Eigen::Vector2d& xy) {
        return PathGroundMaterial(path, world.segments, street, corridor, xy);
      },
      [&](const Eigen::Vector2d& xy) { return path.DistanceTo(xy, band_m) >= band_m; });
  const HeightFunction ground_z = [&](const Eigen::Vector2d& xy) { return ground.HeightAt(xy); };
  internal::FinishWorldInPlace(world, params, ground_z, streams.dynamic);
  return world;
}

}  // namespace pgff::sim
