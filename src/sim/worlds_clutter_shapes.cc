// Shapes of the realism layer (issue 20): scatterers that rays partly penetrate (leaf volumes, grass,
// wire mesh), thin tubes (bicycles, fences), curved bodies (cars, people) and glass panes.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "worlds_clutter_internal.h"

namespace pgff::sim::internal {

namespace {

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d g(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  while (g.squaredNorm() < 1e-12) g = Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  return g.normalized();
}

void PushTriangle(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c, int material) {
  const int first = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(a.cast<float>());
  mesh.vertices.push_back(b.cast<float>());
  mesh.vertices.push_back(c.cast<float>());
  mesh.triangles.emplace_back(first, first + 1, first + 2);
  mesh.triangle_material.push_back(material);
}

// Wheel of a bicycle in the xz-plane: a ring of tube segments (tyre) and four spokes.
void AddWheel(TriangleMesh& mesh, const Eigen::Vector3d& hub, double radius_m) {
  constexpr int kSegments = 16;
  for (int k = 0; k < kSegments; ++k) {
    const double a0 = 2.0 * M_PI * k / kSegments, a1 = 2.0 * M_PI * (k + 1) / kSegments;
    AddTube(mesh, hub + radius_m * Eigen::Vector3d(std::cos(a0), 0.0, std::sin(a0)),
            hub + radius_m * Eigen::Vector3d(std::cos(a1), 0.0, std::sin(a1)), 0.018, kMatRubber);
  }
  for (int k = 0; k < 2; ++k) {
    const double a = M_PI * k / 2.0 + 0.3;
    const Eigen::Vector3d d(std::cos(a), 0.0, std::sin(a));
    AddTube(mesh, hub - radius_m * d, hub + radius_m * d, 0.004, kMatMetal);
  }
}

}  // namespace

void AddTube(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
             int material) {
  const Eigen::Vector3d d = b - a;
  const double length = d.norm();
  if (length < 1e-9) return;
  Eigen::Matrix3d R;
  R.col(0) = d / length;
  const Eigen::Vector3d helper = std::abs(R(2, 0)) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  R.col(1) = helper.cross(R.col(0)).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  AddOrientedBox(mesh, R, 0.5 * (a + b), Eigen::Vector3d(0.5 * length, radius_m, radius_m), material);
}

void AddLeafVolume(TriangleMesh& mesh, const Eigen::Vector3d& center, const Eigen::Vector3d& radii_m,
                   double leaf_density_per_m3, double leaf_size_m, Rng& rng, double leaf_scale) {
  leaf_density_per_m3 /= leaf_scale * leaf_scale;
  leaf_size_m *= leaf_scale;
  const double volume = 4.0 / 3.0 * M_PI * radii_m.prod();
  const int clusters = std::max(1, static_cast<int>(std::lround(leaf_density_per_m3 * volume)));
  for (int k = 0; k < clusters; ++k) {
    // r = u^(1/5) puts most clusters in the outer shell (uniform in volume would be u^(1/3)).
    const Eigen::Vector3d p = center + radii_m.cwiseProduct(RandomUnit(rng) * std::pow(rng.Uniform(), 0.2));
    for (int leaf = 0; leaf < 3; ++leaf) {
      const Eigen::Vector3d e1 = RandomUnit(rng);
      const Eigen::Vector3d g = RandomUnit(rng);
      Eigen::Vector3d e2 = g - g.dot(e1) * e1;
      if (e2.squaredNorm() < 1e-6) e2 = e1.unitOrthogonal();
      const double size = leaf_size_m * rng.Uniform(0.6, 1.2);
      PushTriangle(mesh, p, p + size * e1, p + size * e2.normalized(), kMatFoliage);
    }
  }
}

TriangleMesh MakeLeafTree(Rng& rng, double* crown_radius_m, double leaf_scale) {
  TriangleMesh tree;
  const double trunk_radius = rng.Uniform(0.12, 0.3), trunk_height = rng.Uniform(2.2, 3.8);
  const double rx = rng.Uniform(1.5, 3.2), ry = rx * rng.Uniform(0.85, 1.15), rz = rng.Uniform(1.3, 2.6);
  const Eigen::Vector3d crown_center(0.0, 0.0, trunk_height + 0.6 * rz);
  AddVerticalCylinder(tree, Eigen::Vector3d(0, 0, -0.3), trunk_radius, trunk_height + 0.3 + 0.5 * rz, 8,
                      kMatBark);
  const int limbs = 3 + static_cast<int>(rng.UniformIndex(3));
  for (int k = 0; k < limbs; ++k) {
    const double a = 2.0 * M_PI * (k + rng.Uniform()) / limbs;
    const Eigen::Vector3d tip =
        crown_center + Eigen::Vector3d(0.7 * rx * std::cos(a), 0.7 * ry * std::sin(a), rng.Uniform(0.0, 0.5) * rz);
    AddTube(tree, Eigen::Vector3d(0, 0, trunk_height), tip, 0.4 * trunk_radius, kMatBark);
  }
  AddLeafVolume(tree, crown_center, Eigen::Vector3d(rx, ry, rz), 9.0, 0.2, rng, leaf_scale);
  *crown_radius_m = std::max(rx, ry);
  return tree;
}

TriangleMesh MakeBush(Rng& rng, double* radius_m, double leaf_scale) {
  TriangleMesh bush;
  const double r = rng.Uniform(0.4, 1.1), rz = rng.Uniform(0.35, 0.8);
  AddLeafVolume(bush, Eigen::Vector3d(0, 0, 0.8 * rz), Eigen::Vector3d(r, r * rng.Uniform(0.8, 1.2), rz), 30.0,
                0.12, rng, leaf_scale);
  *radius_m = 1.2 * r;
  return bush;
}

TriangleMesh MakeHedgeRow(Rng& rng, double length_m, double leaf_scale) {
  TriangleMesh hedge;
  const double half_thickness = 0.5 * rng.Uniform(0.8, 1.4), half_height = 0.5 * rng.Uniform(1.0, 2.0);
  // The hedge density of MakeFoliageVolumetric's boxes: rays go a few decimetres in.
  AddLeafVolume(hedge, Eigen::Vector3d(0.5 * length_m, 0.0, half_height),
                Eigen::Vector3d(0.5 * length_m, half_thickness, half_height), 20.0, 0.12, rng, leaf_scale);
  return hedge;
}

TriangleMesh MakeGrassPatch(Rng& rng, double radius_m) {
  TriangleMesh grass;
  const int tufts = std::max(1, static_cast<int>(std::lround(10.0 * radius_m * radius_m)));
  for (int t = 0; t < tufts; ++t) {
    const double a = rng.Uniform(0.0, 2.0 * M_PI), r = radius_m * std::sqrt(rng.Uniform());
    const Eigen::Vector3d base(r * std::cos(a), r * std::sin(a), -0.05);
    const int blades = 5 + static_cast<int>(rng.UniformIndex(5));
    for (int b = 0; b < blades; ++b) {
      const double az = rng.Uniform(0.0, 2.0 * M_PI), lean = rng.Uniform(0.0, 0.15);
      const Eigen::Vector3d side(0.012 * std::cos(az), 0.012 * std::sin(az), 0.0);
      const Eigen::Vector3d tip = base + Eigen::Vector3d(lean * std::cos(az + 1.5), lean * std::sin(az + 1.5),
                                                         rng.Uniform(0.15, 0.45));
      PushTriangle(grass, base - side, base + side, tip, kMatGrass);
    }
  }
  return grass;
}

TriangleMesh MakeBicycle(Rng& rng) {
  TriangleMesh bike;
  const double wheel_r = rng.Uniform(0.31, 0.36);
  const Eigen::Vector3d rear(-0.52, 0, wheel_r), front(0.52, 0, wheel_r);
  AddWheel(bike, rear, wheel_r);
  AddWheel(bike, front, wheel_r);
  const Eigen::Vector3d bracket(0.0, 0, 0.3), seat(-0.15, 0, 0.85), head_top(0.42, 0, 0.92),
      head_bottom(0.45, 0, 0.75);
  for (const auto& [a, b] : {std::pair{rear, bracket}, {bracket, seat}, {seat, rear}, {bracket, head_bottom},
                             {seat, head_top}, {head_bottom, front}, {head_top, head_bottom}}) {
    AddTube(bike, a, b, 0.016, kMatMetal);
  }
  AddTube(bike, Eigen::Vector3d(0.4, -0.27, 1.0), Eigen::Vector3d(0.4, 0.27, 1.0), 0.012, kMatMetal);
  AddTube(bike, head_top, Eigen::Vector3d(0.4, 0, 1.0), 0.012, kMatMetal);
  AddOrientedBox(bike, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.17, 0, 0.9), Eigen::Vector3d(0.12, 0.06, 0.03),
                 kMatRubber);
  return bike;
}

TriangleMesh MakeFence(Rng& rng, double length_m) {
  TriangleMesh fence;
  const double height = rng.Uniform(1.0, 1.8), post_spacing = rng.Uniform(2.0, 2.6);
  const bool wire = rng.Uniform() < 0.5;
  const int posts = std::max(1, static_cast<int>(std::ceil(length_m / post_spacing)));
  for (int k = 0; k <= posts; ++k) {
    const double x = length_m * k / posts;
    AddBox(fence, Eigen::Vector3d(x - 0.03, -0.03, -0.3), Eigen::Vector3d(x + 0.03, 0.03, height), kMatMetal);
  }
  AddTube(fence, Eigen::Vector3d(0, 0, height - 0.05), Eigen::Vector3d(length_m, 0, height - 0.05), 0.02,
          wire ? kMatMetal : kMatWood);
  AddTube(fence, Eigen::Vector3d(0, 0, 0.15), Eigen::Vector3d(length_m, 0, 0.15), 0.02, wire ? kMatMetal : kMatWood);
  if (wire) {
    const double mesh_m = rng.Uniform(0.1, 0.15);
    for (double x = mesh_m; x < length_m; x += mesh_m)
      AddTube(fence, Eigen::Vector3d(x, 0, 0.0), Eigen::Vector3d(x, 0, height - 0.05), 0.004, kMatMetal);
    for (double z = mesh_m; z < height - 0.1; z += mesh_m)
      AddTube(fence, Eigen::Vector3d(0, 0, z), Eigen::Vector3d(length_m, 0, z), 0.004, kMatMetal);
  } else {
    const double pitch = rng.Uniform(0.12, 0.18);
    for (double x = 0.5 * pitch; x < length_m; x += pitch)
      AddBox(fence, Eigen::Vector3d(x - 0.04, 0.03, 0.05), Eigen::Vector3d(x + 0.04, 0.05, height - 0.1), kMatWood);
  }
  return fence;
}

TriangleMesh MakeRoundCar(Rng& rng, Eigen::Vector2d* half_extent_xy) {
  TriangleMesh car;
  const double length = rng.Uniform(3.9, 4.8), width = rng.Uniform(1.7, 1.9);
  AddEllipsoid(car, Eigen::Vector3d(0, 0, 0.7), Eigen::Vector3d(0.5 * length, 0.5 * width, 0.45), 2, kMatCarPaint);
  AddEllipsoid(car, Eigen::Vector3d(-0.08 * length, 0, 1.05), Eigen::Vector3d(0.28 * length, 0.44 * width, 0.42), 2,
               kMatGlass);
  for (const double sx : {-0.32, 0.32}) {
    for (const double sy : {-0.5, 0.5}) {
      const Eigen::Vector3d hub(sx * length, sy * (width - 0.1), 0.32);
      AddTube(car, hub - Eigen::Vector3d(0, 0.11, 0), hub + Eigen::Vector3d(0, 0.11, 0), 0.3, kMatRubber);
    }
  }
  *half_extent_xy = Eigen::Vector2d(0.5 * length, 0.5 * width);
  return car;
}

TriangleMesh MakeGlassShelter(Rng& rng) {
  TriangleMesh shelter;
  const double height = rng.Uniform(2.2, 2.5);
  AddBox(shelter, Eigen::Vector3d(-1.5, 0.7, 0.1), Eigen::Vector3d(1.5, 0.72, height - 0.1), kMatGlass);
  for (const double x : {-1.5, 1.48}) {
    AddBox(shelter, Eigen::Vector3d(x, -0.6, 0.1), Eigen::Vector3d(x + 0.02, 0.7, height - 0.1), kMatGlass);
  }
  for (const double x : {-1.52, 1.52}) {
    for (const double y : {-0.72, 0.74}) {
      AddTube(shelter, Eigen::Vector3d(x, y, -0.2), Eigen::Vector3d(x, y, height), 0.03, kMatMetal);
    }
  }
  AddBox(shelter, Eigen::Vector3d(-1.6, -0.8, height), Eigen::Vector3d(1.6, 0.8, height + 0.08), kMatMetal);
  return shelter;
}

TriangleMesh MakePerson(Rng& rng) {
  TriangleMesh person;
  const double s = rng.Uniform(1.55, 1.95) / 1.75;
  const double stride = rng.Uniform(-0.2, 0.2) * s;
  for (const double side : {-1.0, 1.0}) {
    AddTube(person, s * Eigen::Vector3d(0, 0.1 * side, 0.88), Eigen::Vector3d(side * stride, 0.11 * side * s, 0.04),
            0.075 * s, kMatClothing);
    AddTube(person, s * Eigen::Vector3d(0, 0.24 * side, 1.42), s * Eigen::Vector3d(-side * 0.1, 0.27 * side, 0.82),
            0.05 * s, kMatClothing);
  }
  AddEllipsoid(person, s * Eigen::Vector3d(0, 0, 1.17), s * Eigen::Vector3d(0.14, 0.22, 0.32), 1, kMatClothing);
  AddEllipsoid(person, s * Eigen::Vector3d(0, 0, 1.62), s * Eigen::Vector3d(0.1, 0.085, 0.12), 1, kMatWood);
  return person;
}

void AppendPlaced(TriangleMesh& mesh, const TriangleMesh& part, double yaw_rad, const Eigen::Vector3d& offset) {
  const std::size_t first = mesh.vertices.size();
  mesh.Append(part);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(yaw_rad), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const Eigen::Vector3f o = offset.cast<float>();
  for (std::size_t i = first; i < mesh.vertices.size(); ++i) mesh.vertices[i] = R * mesh.vertices[i] + o;
}

}  // namespace pgff::sim::internal
