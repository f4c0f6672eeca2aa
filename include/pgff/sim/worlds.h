// Procedural, seeded worlds of the simulator (issue 3): corridor, open, mixed and campus. Each is a static
// triangle mesh with materials, a route through free space with speeds, stops and labelled segments, and
// optional moving objects. The same seed and parameters give bit-identical worlds.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pgff/common/params.h"
#include "pgff/common/rng.h"
#include "pgff/sim/world.h"

namespace pgff::sim {

/// Indices into StandardMaterials(): the material table every world uses.
enum MaterialId : int {
  kMatConcrete = 0,
  kMatPlaster,
  kMatBrick,
  kMatGlass,
  kMatAsphalt,
  kMatGrass,
  kMatFoliage,
  kMatBark,
  kMatMetal,
  kMatCarPaint,
  kMatRubber,
  kMatWood,
  kMatFloorTile,
  kMatCeilingTile,
  kMatClothing,
  kNumMaterials
};

/// Diffuse reflectance at 850-905 nm (near infrared, where rotating LiDARs work).
std::vector<Material> StandardMaterials();

struct WorldParams {
  double route_length_m = 0.0;     ///< minimum route length; 0 = the kind's default (see DefaultRouteLength)
  double walking_speed_mps = 1.4;  ///< indoors (corridors)
  double outdoor_speed_mps = 1.5;  ///< outdoors when not in vehicle mode
  bool vehicle_mode = false;       ///< open and campus are driven at vehicle_speed_mps
  double vehicle_speed_mps = 8.0;
  int num_stops = 2;  ///< stops inside the route, besides the rests at its ends
  double stop_duration_s = 3.0;
  double rest_at_ends_s = 2.0;  ///< stationary time at the start (IMU initialisation) and the end
  double waypoint_spacing_m = 1.0;
  double ground_roughness_m = 0.15;   ///< amplitude of the smooth ground noise outdoors
  double ground_max_slope = 0.02;     ///< largest overall grade of the outdoor ground (rise over run)
  double corridor_width_min_m = 2.5;  ///< each corridor's width is drawn in [min, max]
  double corridor_width_max_m = 4.0;
  double corridor_height_m = 3.0;     ///< nominal; each corridor is drawn within -0.2 / +0.3 m of it
  double degenerate_length_m = 55.0;  ///< minimum length of the featureless corridor stretch
  int campus_num_landmarks = 3;       ///< unique objects that make true revisits distinguishable
  bool random_yaw = true;             ///< rotate each world by a random yaw so walls are not axis-aligned
  int num_dynamic = 0;                ///< moving objects (the CLI's --dynamic N)
  double dynamic_speed_min_mps = 0.8;
  double dynamic_speed_max_mps = 2.0;
  // --- realism (issue 20; worlds_clutter*.cc, worlds_crowd.cc). clutter_level 0 leaves every world as it
  // was (the `ideal` suite); the rest only acts at clutter_level >= 1. ---
  /// 0: the ideal worlds; 1: what real places have: volumetric tree crowns, bushes, grass tufts, bicycles,
  /// fences, parked cars with curved bodies, glass shelters and glass optics, rough ground, crowds;
  /// 2: level 1 with streets lined like KITTI's: vegetation-dominated verges (hedge rows, street trees)
  /// twice as dense and, in vehicle mode, from the parking lane on, and small-leaved foliage (leaf_scale).
  int clutter_level = 0;
  double clutter_density = 1.0;        ///< scales the number of scatterers per metre of route
  double surface_roughness_m = 0.03;   ///< amplitude of the vertex jitter of ground and roofs (bumps)
  /// Leaf size of the foliage relative to level 1's (crowns 0.2 m, hedges and bushes 0.12 m), with
  /// 1 / leaf_scale^2 times as many leaves (same optical depth); 0: the level's own, 1 at level 1 and 0.4
  /// at level 2 (small leaves scatter a beam's neighbours in depth as real crowns do).
  double leaf_scale = 0.0;
  double glass_transmission = 0.65;    ///< share of rays passing through glass
  double glass_specular = 0.2;         ///< share of rays mirrored by glass (the rest return weakly)
  double crowd_dynamic_fraction = 0.03;  ///< target share of scan points on the crowd (0: no crowd)
  int formation_size = 4;              ///< members of a group moving in formation (fixed offsets, one velocity)
  double formation_share = 0.3;        ///< share of the crowd moving in formations
  // Degenerate worlds (issue 20; DegenerateWorldKinds): a featured approach, the degenerate stretch of
  // exactly this length (labelled with the kind's name), a featured exit.
  double tunnel_length_m = 250.0;    ///< "tunnel": smooth box-section tunnel, no features
  double field_length_m = 200.0;     ///< "field": flat ground and nothing else
  double bays_length_m = 150.0;      ///< "bays": corridor of identical, mirror-symmetric bays
  double bay_pitch_m = 4.0;          ///< "bays": distance between consecutive bays (the aliasing period)
  double approach_length_m = 40.0;   ///< featured stretch before and after the degenerate one

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("route_length_m", route_length_m, "m", "minimum route length (0: the world's default)");
    v("walking_speed_mps", walking_speed_mps, "m/s", "speed in corridors");
    v("outdoor_speed_mps", outdoor_speed_mps, "m/s", "speed outdoors when walking");
    v("vehicle_mode", vehicle_mode, "", "drive the open and campus worlds at vehicle speed");
    v("vehicle_speed_mps", vehicle_speed_mps, "m/s", "speed in vehicle mode");
    v("num_stops", num_stops, "", "stops along the route besides the rests at its ends");
    v("stop_duration_s", stop_duration_s, "s", "duration of each stop");
    v("rest_at_ends_s", rest_at_ends_s, "s", "stationary time at the start and the end of the route");
    v("waypoint_spacing_m", waypoint_spacing_m, "m", "distance between route waypoints");
    v("ground_roughness_m", ground_roughness_m, "m", "amplitude of the outdoor ground noise");
    v("ground_max_slope", ground_max_slope, "", "largest overall grade of the outdoor ground");
    v("corridor_width_min_m", corridor_width_min_m, "m", "narrowest corridor");
    v("corridor_width_max_m", corridor_width_max_m, "m", "widest corridor");
    v("corridor_height_m", corridor_height_m, "m", "nominal corridor height");
    v("degenerate_length_m", degenerate_length_m, "m", "minimum length of the featureless corridor stretch");
    v("campus_num_landmarks", campus_num_landmarks, "", "unique landmarks in the campus world");
    v("random_yaw", random_yaw, "", "rotate the world by a random yaw");
    v("num_dynamic", num_dynamic, "", "number of moving objects");
    v("dynamic_speed_min_mps", dynamic_speed_min_mps, "m/s", "slowest moving object");
    v("dynamic_speed_max_mps", dynamic_speed_max_mps, "m/s", "fastest moving object");
    v("clutter_level", clutter_level, "", "0: ideal worlds; 1: vegetation, clutter, glass, crowds; 2: dense verges");
    v("clutter_density", clutter_density, "", "scale of the number of scatterers per metre of route");
    v("surface_roughness_m", surface_roughness_m, "m", "bumps of ground and roofs (clutter_level >= 1)");
    v("leaf_scale", leaf_scale, "", "foliage leaf size relative to level 1 (0: the level's own)");
    v("glass_transmission", glass_transmission, "", "share of rays passing through glass");
    v("glass_specular", glass_specular, "", "share of rays mirrored by glass");
    v("crowd_dynamic_fraction", crowd_dynamic_fraction, "", "target share of points on the crowd");
    v("formation_size", formation_size, "", "members of a group moving in formation");
    v("formation_share", formation_share, "", "share of the crowd moving in formations");
    v("tunnel_length_m", tunnel_length_m, "m", "featureless tunnel of the tunnel world");
    v("field_length_m", field_length_m, "m", "ground-only stretch of the field world");
    v("bays_length_m", bays_length_m, "m", "stretch of identical bays of the bays world");
    v("bay_pitch_m", bay_pitch_m, "m", "distance between consecutive bays");
    v("approach_length_m", approach_length_m, "m", "featured stretch at each end of a degenerate world");
  }
};

/// "corridor", "open", "mixed", "campus".
const std::vector<std::string>& WorldKinds();

/// Route length used when WorldParams::route_length_m is 0: corridor 150, open 300, mixed 300, campus 450.
double DefaultRouteLength(const std::string& kind);

/// "tunnel", "field", "bays": straight worlds built around one degenerate stretch of known length, for
/// evaluating odometry where the geometry leaves a direction unconstrained (BuildDegenerateWorld). They
/// are procedural only (BuildWorldAlongPath does not take them).
///   tunnel  a box-section tunnel (walking 4 x 3.5 m, vehicle 9 x 6 m) of params.tunnel_length_m with flat
///           walls, floor and ceiling: every surface normal is perpendicular to the axis, so nothing
///           constrains motion along it. Portals are walls facing the approaches.
///   field   params.field_length_m of flat ground, nothing else within 100 m of its middle (a LiDAR's
///           range): only z, roll and pitch are observed.
///   bays    a corridor (walking 3 x 3 m, vehicle 8 x 5 m) of params.bays_length_m whose two walls have
///           identical recessed bays every params.bay_pitch_m, mirror-symmetric: a scan matches itself
///           shifted by the pitch.
/// The route runs along the axis at the walking (tunnel, bays), outdoor (field) or vehicle speed; the
/// approaches (params.approach_length_m each; the exit is lengthened to reach route_length_m when that is
/// longer) are open ground with buildings and poles. Segments: "approach", the kind's label, "approach";
/// the degenerate segment is exactly its length. Stops (num_stops) may fall anywhere.
const std::vector<std::string>& DegenerateWorldKinds();
World BuildDegenerateWorld(const std::string& kind, const WorldParams& params, Rng& rng);

/// Builds the world of the given kind. Throws pgff::InputError for an unknown kind or invalid parameters.
/// Layout, stops and moving objects come from separate streams split off rng, so --dynamic N does not
/// change the static world; rng itself is not advanced.
World BuildWorld(const std::string& kind, const WorldParams& params, Rng& rng);

/// Builders of the individual kinds (parameters must be valid).
World BuildCorridorWorld(const WorldParams& params, Rng& rng);
World BuildOpenWorld(const WorldParams& params, Rng& rng);
World BuildMixedWorld(const WorldParams& params, Rng& rng);
World BuildCampusWorld(const WorldParams& params, Rng& rng);

/// Scenery of the given kind lining a given path, for trajectories taken from a poses file (the world is
/// built around the motion instead of the motion through the world). path_world is the ground track: points
/// on the ground under the sensor platform in the order travelled, consecutive points at least 1 mm apart
/// horizontally, world frame z up; it becomes the world's route, one waypoint per point (speeds are left
/// 0: the trajectory, not the route, sets the motion). The world is not rotated. params.vehicle_mode says
/// the scale: a car on a street, or a person on foot.
///   open      a street centred on the path: road (vehicle: 10-13 m of asphalt and 2.5-4 m sidewalks;
///             walking: a 2.4-4 m footpath), buildings set back from it, street trees, lamp poles, parked
///             cars (vehicle) or benches (walking).
///   campus    the same with one building, tree and pole template repeated at a fixed pitch, so distinct
///             places along the path look alike, plus params.campus_num_landmarks unique landmarks.
///   corridor  walking: walls at the corridor width either side of the path (square outer corners), floor,
///             ceiling, repeating door recesses (and, in half the corridors of 3 m or more, pillars); vehicle:
///             an urban canyon of facades 14-20 m apart. A stretch of params.degenerate_length_m is
///             featureless ("degenerate").
///   mixed     the path cut into alternating "open" and "corridor" stretches of the two above.
/// The ground follows the path's height (a local plane fit, exact on a straight slope), flat across the
/// road and rough beyond it, 60 m (vehicle) or 35 m (walking) to either side. Streets and canyons go on
/// 50 m (vehicle) or 15 m (walking) straight beyond both ends of the path; a walking corridor is closed 1 m
/// beyond them. Everything keeps clear of the whole path (all its passes, so walls open where the path
/// crosses itself, and on the inside of turns tighter than the corridor's half width): 1.5 m horizontally
/// walking, 2.5 m for a vehicle, corridor walls at their half width less 0.15 m. params.num_dynamic moving
/// objects walk beside the path as in BuildWorld. Deterministic for the Rng (not advanced). Throws
/// pgff::InputError for an unknown kind, invalid parameters or a path of fewer than 2 points or shorter
/// than 5 m.
World BuildWorldAlongPath(const std::string& kind, const std::vector<Eigen::Vector3d>& path_world,
                          const WorldParams& params, Rng& rng);

/// Length (m) of the route polyline.
double RouteLength(const std::vector<RouteWaypoint>& route);

}  // namespace pgff::sim
