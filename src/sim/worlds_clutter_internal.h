// Internal to the worlds module: the realism layer of issue 20 (WorldParams::clutter_level >= 1), i.e.
// volumetric vegetation, street clutter, glass optics, rough ground and crowds. Shapes are built in the
// object frame (base centre at the origin, z up, metres). Include only from src/sim/worlds_*.cc.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pgff/common/rng.h"
#include "pgff/sim/mesh_builder.h"
#include "pgff/sim/world.h"
#include "pgff/sim/worlds.h"

namespace pgff::sim::internal {

// ---------------------------------------------------------------- shapes (worlds_clutter_shapes.cc)

/// Closed square-section tube from a to b (bicycle frames, wires, limbs), half width radius_m.
void AddTube(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
             int material);

/// Leaf clusters filling an ellipsoid: each cluster three small triangles of random orientation around a
/// point. Points are biased to the outer shell, as leaves are on real crowns. leaf_density_per_m3
/// clusters per cubic metre set the optical depth: a ray through the middle meets about
/// density * 3 * (mean projected leaf area) * 2 * radius leaves, so it often goes some way in before it
/// returns, and sometimes through.
/// leaf_scale < 1 makes the leaves that much smaller and density / leaf_scale^2 times as many, so the
/// optical depth stays and more leaves share a beam's neighbourhood (clutter_level 2).
void AddLeafVolume(TriangleMesh& mesh, const Eigen::Vector3d& center, const Eigen::Vector3d& radii_m,
                   double leaf_density_per_m3, double leaf_size_m, Rng& rng, double leaf_scale = 1.0);

/// WorldParams::leaf_scale resolved: 1 at clutter_level 1, 0.4 at level 2 when it is 0.
double LeafScale(const WorldParams& params);

/// A tree: trunk, a few limbs, and a crown of leaf clusters. crown_radius_m: horizontal reach.
TriangleMesh MakeLeafTree(Rng& rng, double* crown_radius_m, double leaf_scale = 1.0);
/// A bush: a squashed leaf volume on the ground, horizontal radius in [0.4, 1.1] m.
TriangleMesh MakeBush(Rng& rng, double* radius_m, double leaf_scale = 1.0);
/// A hedge row along +x from 0 to length_m (clutter_level 2): a dense leaf volume 0.8-1.4 m thick and
/// 1.0-2.0 m tall, the front-garden hedge of residential streets.
TriangleMesh MakeHedgeRow(Rng& rng, double length_m, double leaf_scale);
/// A patch of grass tufts (thin leaning blades) of radius_m.
TriangleMesh MakeGrassPatch(Rng& rng, double radius_m);
/// A bicycle along +x (wheels of 16 tube segments, frame, bars, saddle); 1.8 m long.
TriangleMesh MakeBicycle(Rng& rng);
/// A fence along +x from 0 to length_m: posts, rails, and either wire mesh or pickets.
TriangleMesh MakeFence(Rng& rng, double length_m);
/// A parked car along +x with a curved body (ellipsoids), glass cabin and wheels; half extents out.
TriangleMesh MakeRoundCar(Rng& rng, Eigen::Vector2d* half_extent_xy);
/// A glass shelter open to -y: back and side panes of glass in a metal frame, a roof. 3 x 1.5 m.
TriangleMesh MakeGlassShelter(Rng& rng);
/// A person facing +x: legs, torso, arms, head; height in [1.55, 1.95] m.
TriangleMesh MakePerson(Rng& rng);

/// Appends part rotated by yaw about z and shifted by offset.
void AppendPlaced(TriangleMesh& mesh, const TriangleMesh& part, double yaw_rad, const Eigen::Vector3d& offset);

// ---------------------------------------------------------------- layer (worlds_clutter.cc)

/// Sets the glass optics of the world's material table from params (clutter_level >= 1).
void ApplyGlassOptics(World& world, const WorldParams& params);

/// Replaces every closed foliage shape of the static mesh (the ideal worlds' ellipsoid crowns and
/// hedges) by leaf clusters filling its bounding volume.
void MakeFoliageVolumetric(World& world, Rng& rng, double leaf_scale = 1.0);

/// Jitters the vertices that only horizontal surfaces use (ground, roofs, floors) by up to amplitude_m
/// vertically: bumps of the ground's own scale, without cracks (shared vertices move together).
void RoughenHorizontalSurfaces(TriangleMesh& mesh, double amplitude_m, Rng& rng);

/// Scatters bushes, grass, trees, bicycles, fences, parked cars and glass shelters beside the outdoor
/// stretches of the route (labels "open", and "corridor" in vehicle mode), clear of the route and of the
/// static mesh, and visible from the route.
void ScatterClutter(World& world, const WorldParams& params, const HeightFunction& ground_z, Rng& rng);

/// The whole static layer (glass, foliage, roughness, clutter), before moving objects are added.
void AddRealism(World& world, const WorldParams& params, const HeightFunction& ground_z, Rng& rng);

// ---------------------------------------------------------------- crowd (worlds_crowd.cc)

/// People and (outdoors, in vehicle mode) cars moving beside the route, some in formations: the count
/// follows params.crowd_dynamic_fraction through a calibrated density (worlds_crowd.cc).
void AddCrowd(World& world, const WorldParams& params, const HeightFunction& ground_z, Rng& rng);

}  // namespace pgff::sim::internal
