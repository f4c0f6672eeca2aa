// Geometric primitives appended to a TriangleMesh, a heightfield ground, a point-triangle distance and a
// PLY writer. World frame, z up, metres. Every primitive winds its triangles counter-clockwise seen from
// the free space a ray comes from, so normals point out of solids and into rooms.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pgff/common/rng.h"
#include "pgff/sim/world.h"

namespace pgff::sim {

/// Quad p0 p1 p2 p3 (planar, convex), counter-clockwise seen from its front, as two triangles.
void AddQuad(TriangleMesh& mesh, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
             const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, int material);

/// Closed axis-aligned box [min_world, max_world], normals outwards.
void AddBox(TriangleMesh& mesh, const Eigen::Vector3d& min_world, const Eigen::Vector3d& max_world,
            int material);

/// Closed box with half extents half_extent_m (box frame) centred at center_world, normals outwards.
void AddOrientedBox(TriangleMesh& mesh, const Eigen::Matrix3d& R_world_box,
                    const Eigen::Vector3d& center_world, const Eigen::Vector3d& half_extent_m, int material);

/// The inside of an axis-aligned box (a closed room): floor, ceiling and four walls, normals inwards.
void AddRoomInterior(TriangleMesh& mesh, const Eigen::Vector3d& min_world, const Eigen::Vector3d& max_world,
                     int floor_material, int wall_material, int ceiling_material);

/// Closed vertical prism with num_sides >= 3 sides approximating a cylinder (trunk, pole, tower).
void AddVerticalCylinder(TriangleMesh& mesh, const Eigen::Vector3d& base_center_world, double radius_m,
                         double height_m, int num_sides, int material);

/// Closed ellipsoid from an icosphere subdivided `subdivisions` times (20 * 4^s triangles), axis-aligned
/// radii.
void AddEllipsoid(TriangleMesh& mesh, const Eigen::Vector3d& center_world, const Eigen::Vector3d& radii_m,
                  int subdivisions, int material);

/// A rectangular opening in a wall: a door recess (depth_m > 0: a set-back door leaf with jambs and head)
/// or a through opening (depth_m == 0: a hole, e.g. an entrance).
struct WallOpening {
  double center_m = 0.0;  ///< along the wall from its start point
  double width_m = 1.0;
  double bottom_m = 0.0;  ///< above the wall's base
  double top_m = 2.1;     ///< above the wall's base
  double depth_m = 0.0;   ///< recess depth behind the wall plane; 0 for a hole
  int material = 0;       ///< material of the recess (door leaf, jambs)
};

/// Vertical wall from start_xy to end_xy between z_bottom and z_top. Its front (the side the normal points
/// to) is the left of start -> end seen from above. Openings must lie inside the wall and not overlap.
void AddWall(TriangleMesh& mesh, const Eigen::Vector2d& start_xy, const Eigen::Vector2d& end_xy,
             double z_bottom, double z_top, int material, const std::vector<WallOpening>& openings = {});

/// Smooth (C2) 2-D value noise, a sum of octaves, deterministic for the Rng it was drawn from.
class SmoothNoise2d {
 public:
  /// wavelength_m: lattice spacing of the coarsest octave; amplitude_m: bound of |value|.
  SmoothNoise2d(Rng& rng, double wavelength_m, double amplitude_m, int num_octaves = 3);
  double operator()(const Eigen::Vector2d& xy_world) const;

 private:
  double Octave(const Eigen::Vector2d& xy, std::uint64_t key) const;
  std::vector<std::uint64_t> octave_keys_;
  double wavelength_m_;
  double amplitude_m_;
};

/// Heights on a regular grid; the ground mesh is this grid, each cell split along its (i,j)-(i+1,j+1)
/// diagonal, and HeightAt interpolates exactly as that mesh does.
struct HeightGrid {
  Eigen::Vector2d origin_xy = Eigen::Vector2d::Zero();  ///< world xy of vertex (0, 0)
  double cell_m = 1.0;
  int num_x = 0;  ///< vertices along x
  int num_y = 0;
  std::vector<double> height_m;  ///< num_x * num_y, x fastest

  double Vertex(int i, int j) const { return height_m[static_cast<std::size_t>(j) * num_x + i]; }
  /// Height of the ground mesh at xy (clamped to the grid).
  double HeightAt(const Eigen::Vector2d& xy_world) const;
  /// Lowest / highest ground over an axis-aligned rectangle.
  double MinHeightIn(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy) const;
  double MaxHeightIn(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy) const;
};

using HeightFunction = std::function<double(const Eigen::Vector2d& xy_world)>;

/// Samples height_fn on a grid covering [min_xy, max_xy] with spacing cell_m.
HeightGrid MakeHeightGrid(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy, double cell_m,
                          const HeightFunction& height_fn);

/// Appends the grid as ground, normals up; material_at is evaluated at each cell centre. Cells for which
/// skip_cell returns true (e.g. under a building's floor) are left out.
void AddGround(TriangleMesh& mesh, const HeightGrid& grid,
               const std::function<int(const Eigen::Vector2d& xy_world)>& material_at,
               const std::function<bool(const Eigen::Vector2d& xy_world)>& skip_cell = {});

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

/// Area (m^2) of triangle i of the mesh.
double TriangleArea(const TriangleMesh& mesh, std::size_t i);

/// Binary little-endian PLY: float x y z per vertex; per face the vertex list and an int `material`.
/// Throws pgff::RuntimeError when the file cannot be written.
void WriteMeshPly(const std::string& path, const TriangleMesh& mesh);

}  // namespace pgff::sim
