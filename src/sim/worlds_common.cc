// What every world shares: materials, parameters, the dispatch by kind, and the finishing steps.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"
#include "worlds_clutter_internal.h"
#include "worlds_internal.h"

namespace pgff::sim {

std::vector<Material> StandardMaterials() {
  // Diffuse NIR reflectances from spectral libraries (ASTER/ECOSTRESS, USGS) and LiDAR intensity
  // calibration studies: vegetation is bright in the NIR, asphalt and rubber dark, glass returns little
  // because most light is transmitted or reflected specularly away.
  std::vector<Material> m(kNumMaterials);
  m[kMatConcrete] = {"concrete", 0.35f};
  m[kMatPlaster] = {"plaster_wall", 0.70f};
  m[kMatBrick] = {"brick", 0.40f};
  m[kMatGlass] = {"glass", 0.05f};
  m[kMatAsphalt] = {"asphalt", 0.12f};
  m[kMatGrass] = {"grass", 0.45f};
  m[kMatFoliage] = {"foliage", 0.50f};
  m[kMatBark] = {"bark", 0.30f};
  m[kMatMetal] = {"metal", 0.55f};
  m[kMatCarPaint] = {"car_paint", 0.30f};
  m[kMatRubber] = {"rubber", 0.05f};
  m[kMatWood] = {"painted_wood", 0.45f};
  m[kMatFloorTile] = {"floor_tile", 0.40f};
  m[kMatCeilingTile] = {"ceiling_tile", 0.75f};
  m[kMatClothing] = {"clothing", 0.40f};
  return m;
}

ValidationErrors WorldParams::Validate() const {
  ValidationErrors e;
  Require(e, route_length_m == 0.0 || (route_length_m >= 100.0 && route_length_m <= 5000.0), "route_length_m",
          fmt::format("must be 0 (default) or in [100, 5000] (got {})", route_length_m));
  RequireInRange(e, walking_speed_mps, 0.3, 2.5, "walking_speed_mps");
  RequireInRange(e, outdoor_speed_mps, 0.5, 5.0, "outdoor_speed_mps");
  RequireInRange(e, vehicle_speed_mps, 3.0, 20.0, "vehicle_speed_mps");
  RequireInRange(e, num_stops, 0, 20, "num_stops");
  RequireInRange(e, stop_duration_s, 0.0, 60.0, "stop_duration_s");
  RequireInRange(e, rest_at_ends_s, 0.0, 60.0, "rest_at_ends_s");
  RequireInRange(e, waypoint_spacing_m, 0.2, 2.0, "waypoint_spacing_m");
  RequireInRange(e, ground_roughness_m, 0.0, 1.0, "ground_roughness_m");
  RequireInRange(e, ground_max_slope, 0.0, 0.08, "ground_max_slope");
  RequireInRange(e, corridor_width_min_m, 2.0, 6.0, "corridor_width_min_m");
  RequireInRange(e, corridor_width_max_m, corridor_width_min_m, 6.0, "corridor_width_max_m");
  RequireInRange(e, corridor_height_m, 2.6, 5.0, "corridor_height_m");
  RequireInRange(e, degenerate_length_m, 20.0, 200.0, "degenerate_length_m");
  RequireInRange(e, campus_num_landmarks, 0, 4, "campus_num_landmarks");
  RequireInRange(e, num_dynamic, 0, 200, "num_dynamic");
  RequireInRange(e, dynamic_speed_min_mps, 0.1, 5.0, "dynamic_speed_min_mps");
  RequireInRange(e, dynamic_speed_max_mps, dynamic_speed_min_mps, 5.0, "dynamic_speed_max_mps");
  RequireInRange(e, clutter_level, 0, 2, "clutter_level");
  Require(e, leaf_scale == 0.0 || (leaf_scale >= 0.2 && leaf_scale <= 4.0), "leaf_scale",
          fmt::format("must be 0 (the level's own) or in [0.2, 4] (got {})", leaf_scale));
  RequireInRange(e, clutter_density, 0.0, 5.0, "clutter_density");
  RequireInRange(e, surface_roughness_m, 0.0, 0.2, "surface_roughness_m");
  RequireInRange(e, glass_transmission, 0.0, 1.0, "glass_transmission");
  RequireInRange(e, glass_specular, 0.0, 1.0 - glass_transmission, "glass_specular");
  RequireInRange(e, crowd_dynamic_fraction, 0.0, 0.3, "crowd_dynamic_fraction");
  RequireInRange(e, formation_size, 2, 12, "formation_size");
  RequireInRange(e, formation_share, 0.0, 1.0, "formation_share");
  // Degenerate worlds (issue 20).
  RequireInRange(e, tunnel_length_m, 20.0, 2000.0, "tunnel_length_m");
  RequireInRange(e, field_length_m, 20.0, 2000.0, "field_length_m");
  RequireInRange(e, bays_length_m, 20.0, 2000.0, "bays_length_m");
  RequireInRange(e, bay_pitch_m, 2.0, 20.0, "bay_pitch_m");
  RequireInRange(e, approach_length_m, 20.0, 500.0, "approach_length_m");
  return e;
}

const std::vector<std::string>& WorldKinds() {
  static const std::vector<std::string> kinds = {"corridor", "open", "mixed", "campus"};
  return kinds;
}

double DefaultRouteLength(const std::string& kind) {
  if (kind == "corridor") return 150.0;
  if (kind == "campus") return 450.0;
  return 300.0;
}

World BuildWorld(const std::string& kind, const WorldParams& params, Rng& rng) {
  const ValidationErrors errors = params.Validate();
  if (!errors.empty()) throw InputError(fmt::format("world parameters: {}", fmt::join(errors, "; ")));
  if (kind == "corridor") return BuildCorridorWorld(params, rng);
  if (kind == "open") return BuildOpenWorld(params, rng);
  if (kind == "mixed") return BuildMixedWorld(params, rng);
  if (kind == "campus") return BuildCampusWorld(params, rng);
  const auto& degenerate = DegenerateWorldKinds();
  if (std::find(degenerate.begin(), degenerate.end(), kind) != degenerate.end())
    return BuildDegenerateWorld(kind, params, rng);
  throw InputError(fmt::format("unknown world '{}' (expected one of {}|{})", kind, fmt::join(WorldKinds(), "|"),
                               fmt::join(degenerate, "|")));
}

double RouteLength(const std::vector<RouteWaypoint>& route) {
  double length = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i)
    length += (route[i].position_world - route[i - 1].position_world).norm();
  return length;
}

namespace internal {

namespace {

// Stream ids spell "wrld" plus a number, unlikely to collide with other modules' splits of the same Rng.
constexpr std::uint64_t kStreamBase = 0x77726c6400000000ULL;
// Streams of the realism layer (clutter_level >= 1), split off without advancing their parents.
constexpr std::uint64_t kRealismStream = kStreamBase + 0x7265616c;  // "real"
constexpr std::uint64_t kCrowdStream = kStreamBase + 0x63726f77;    // "crow"

std::uint64_t StreamId(const std::string& kind, std::uint64_t stream) {
  std::uint32_t h = 2166136261u;  // FNV-1a of the kind
  for (char c : kind) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return kStreamBase + (static_cast<std::uint64_t>(h & 0xffffffu) << 8) + stream;
}

void RotateWorld(World& world, double yaw_rad) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3f Rf = R.cast<float>();
  for (Eigen::Vector3f& v : world.mesh.vertices) v = Rf * v;
  for (RouteWaypoint& w : world.route) w.position_world = R * w.position_world;
  for (DynamicObject& o : world.dynamic_objects) {
    for (Eigen::Vector3d& p : o.path_world) p = R * p;
  }
}

void ComputeBounds(World& world) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Eigen::Vector3f& v : world.mesh.vertices) add(v.cast<double>());
  for (const RouteWaypoint& w : world.route) add(w.position_world);
  for (const DynamicObject& o : world.dynamic_objects) {
    float top = 0.0f;
    for (const Eigen::Vector3f& v : o.mesh_object.vertices) top = std::max(top, v.z());
    for (const Eigen::Vector3d& p : o.path_world) {
      add(p);
      add(p + Eigen::Vector3d(0.0, 0.0, top));
    }
  }
  world.bounds_min = lo;
  world.bounds_max = hi;
}

}  // namespace

WorldStreams::WorldStreams(const Rng& rng, const std::string& kind)
    : layout(rng.Split(StreamId(kind, 1))),
      stops(rng.Split(StreamId(kind, 2))),
      dynamic(rng.Split(StreamId(kind, 3))),
      yaw(rng.Split(StreamId(kind, 4))),
      realism(rng.Split(StreamId(kind, 5))) {}

double OutdoorSpeed(const WorldParams& params) {
  return params.vehicle_mode ? params.vehicle_speed_mps : params.outdoor_speed_mps;
}

void FinishWorld(World& world, const WorldParams& params, const HeightFunction& ground_z,
                 WorldStreams& streams) {
  world.materials = StandardMaterials();
  AddRealism(world, params, ground_z, streams.realism);
  AddDynamicObjects(world, params, ground_z, streams.dynamic);
  Rng crowd_rng = streams.realism.Split(kCrowdStream);
  AddCrowd(world, params, ground_z, crowd_rng);
  const double yaw = streams.yaw.Uniform(-M_PI, M_PI);
  if (params.random_yaw) RotateWorld(world, yaw);
  ComputeBounds(world);
}

void FinishWorldInPlace(World& world, const WorldParams& params, const HeightFunction& ground_z,
                        Rng& dynamic_rng) {
  world.materials = StandardMaterials();
  Rng realism_rng = dynamic_rng.Split(kRealismStream);
  AddRealism(world, params, ground_z, realism_rng);
  AddDynamicObjects(world, params, ground_z, dynamic_rng);
  Rng crowd_rng = realism_rng.Split(kCrowdStream);
  AddCrowd(world, params, ground_z, crowd_rng);
  ComputeBounds(world);
}

}  // namespace internal

}  // namespace pgff::sim
