// The static part of the realism layer (issue 20): glass optics, volumetric foliage in place of the
// ideal worlds' closed crowns, bumps on ground and roofs, and the order in which they are applied.
#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "worlds_clutter_internal.h"

namespace pgff::sim::internal {

namespace {

int FindRoot(std::vector<int>& parent, int v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

// Foliage triangles grouped into connected shapes (shared vertices), in the order of their first triangle.
std::vector<std::vector<std::size_t>> FoliageShapes(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.triangle_material[t] != kMatFoliage) continue;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    for (int k = 1; k < 3; ++k) parent[FindRoot(parent, tri[k])] = FindRoot(parent, tri[0]);
  }
  std::unordered_map<int, std::size_t> shape_of_root;
  std::vector<std::vector<std::size_t>> shapes;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.triangle_material[t] != kMatFoliage) continue;
    const int root = FindRoot(parent, mesh.triangles[t][0]);
    const auto [it, inserted] = shape_of_root.emplace(root, shapes.size());
    if (inserted) shapes.emplace_back();
    shapes[it->second].push_back(t);
  }
  return shapes;
}

}  // namespace

double LeafScale(const WorldParams& params) {
  if (params.leaf_scale > 0.0) return params.leaf_scale;
  return params.clutter_level >= 2 ? 0.4 : 1.0;
}

void ApplyGlassOptics(World& world, const WorldParams& params) {
  Material& glass = world.materials.at(kMatGlass);
  glass.transmission = static_cast<float>(params.glass_transmission);
  glass.specular = static_cast<float>(params.glass_specular);
}

void MakeFoliageVolumetric(World& world, Rng& rng, double leaf_scale) {
  TriangleMesh& mesh = world.mesh;
  const std::vector<std::vector<std::size_t>> shapes = FoliageShapes(mesh);
  if (shapes.empty()) return;
  TriangleMesh kept;
  kept.vertices = mesh.vertices;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.triangle_material[t] == kMatFoliage) continue;
    kept.triangles.push_back(mesh.triangles[t]);
    kept.triangle_material.push_back(mesh.triangle_material[t]);
  }
  for (const std::vector<std::size_t>& shape : shapes) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
    for (std::size_t t : shape) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v = mesh.vertices[mesh.triangles[t][k]].cast<double>();
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    }
    // A crown (an icosphere, many triangles) is filled as the ellipsoid it was; a hedge (a box, 12) as the
    // ellipsoid through its corners' mid-faces, grown a little so the box's volume stays covered.
    const bool box = shape.size() <= 12;
    const Eigen::Vector3d radii = 0.5 * (hi - lo) * (box ? 1.1 : 1.0);
    AddLeafVolume(kept, 0.5 * (lo + hi), radii, box ? 20.0 : 9.0, box ? 0.12 : 0.2, rng, leaf_scale);
  }
  mesh = std::move(kept);
}

void RoughenHorizontalSurfaces(TriangleMesh& mesh, double amplitude_m, Rng& rng) {
  if (amplitude_m <= 0.0) return;
  // 0: unused, 1: only on outdoor horizontal surfaces, 2: on something else too (a wall, a kerb, an object).
  std::vector<std::uint8_t> use(mesh.vertices.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3f n =
        (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const int m = mesh.triangle_material[t];
    const bool outdoor_ground = m == kMatGrass || m == kMatAsphalt || m == kMatConcrete;
    const bool flat = std::abs(n.z()) > 0.95f * n.norm();
    for (int k = 0; k < 3; ++k) {
      std::uint8_t& u = use[tri[k]];
      u = (outdoor_ground && flat && u != 2) ? 1 : 2;
    }
  }
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (use[v] == 1) mesh.vertices[v].z() += static_cast<float>(amplitude_m * rng.Uniform(-1.0, 1.0));
  }
}

void AddRealism(World& world, const WorldParams& params, const HeightFunction& ground_z, Rng& rng) {
  if (params.clutter_level < 1) return;
  Rng foliage_rng = rng.Split(1), rough_rng = rng.Split(2), clutter_rng = rng.Split(3);
  ApplyGlassOptics(world, params);
  MakeFoliageVolumetric(world, foliage_rng, LeafScale(params));
  RoughenHorizontalSurfaces(world.mesh, params.surface_roughness_m, rough_rng);
  ScatterClutter(world, params, ground_z, clutter_rng);
}

}  // namespace pgff::sim::internal
