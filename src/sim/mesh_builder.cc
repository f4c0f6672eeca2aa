#include "pgff/sim/mesh_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <fstream>
#include <map>
#include <utility>

#include "pgff/common/error.h"

namespace pgff::sim {

namespace {

constexpr double kEps = 1e-9;

int AddVertex(TriangleMesh& mesh, const Eigen::Vector3d& p) {
  mesh.vertices.push_back(p.cast<float>());
  return static_cast<int>(mesh.vertices.size()) - 1;
}

void PushTriangle(TriangleMesh& mesh, int a, int b, int c, int material) {
  mesh.triangles.emplace_back(a, b, c);
  mesh.triangle_material.push_back(material);
}

// Winding is derived from the side the face must be seen from, so callers state intent, not vertex order.
void AddTriangleFacing(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c, const Eigen::Vector3d& facing, int material) {
  const bool flip = (b - a).cross(c - a).dot(facing) < 0.0;
  const int ia = AddVertex(mesh, a), ib = AddVertex(mesh, b), ic = AddVertex(mesh, c);
  if (flip) {
    PushTriangle(mesh, ia, ic, ib, material);
  } else {
    PushTriangle(mesh, ia, ib, ic, material);
  }
}

void AddQuadFacing(TriangleMesh& mesh, const std::array<Eigen::Vector3d, 4>& p, const Eigen::Vector3d& facing,
                   int material) {
  if ((p[1] - p[0]).cross(p[2] - p[0]).dot(facing) < 0.0) {
    AddQuad(mesh, p[3], p[2], p[1], p[0], material);
  } else {
    AddQuad(mesh, p[0], p[1], p[2], p[3], material);
  }
}

// Six faces of a box given by its corners c[ix + 2 iy + 4 iz] and its three axes; `sign` +1 faces out.
void AddBoxFaces(TriangleMesh& mesh, const std::array<Eigen::Vector3d, 8>& c, const Eigen::Matrix3d& axes,
                 double sign, int material) {
  const auto corner = [&](int axis, int side, int u, int v) {
    std::array<int, 3> idx{};
    idx[axis] = side;
    idx[(axis + 1) % 3] = u;
    idx[(axis + 2) % 3] = v;
    return c[idx[0] + 2 * idx[1] + 4 * idx[2]];
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d facing = sign * (side == 0 ? -1.0 : 1.0) * axes.col(axis);
      AddQuadFacing(mesh,
                    {corner(axis, side, 0, 0), corner(axis, side, 1, 0), corner(axis, side, 1, 1),
                     corner(axis, side, 0, 1)},
                    facing, material);
    }
  }
}

std::array<Eigen::Vector3d, 8> AabbCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; ++k) {
    c[k] = Eigen::Vector3d((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
  }
  return c;
}

}  // namespace

void AddQuad(TriangleMesh& mesh, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
             const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, int material) {
  const int i0 = AddVertex(mesh, p0), i1 = AddVertex(mesh, p1), i2 = AddVertex(mesh, p2),
            i3 = AddVertex(mesh, p3);
  PushTriangle(mesh, i0, i1, i2, material);
  PushTriangle(mesh, i0, i2, i3, material);
}

void AddBox(TriangleMesh& mesh, const Eigen::Vector3d& min_world, const Eigen::Vector3d& max_world,
            int material) {
  PGFF_CHECK((max_world - min_world).minCoeff() > 0.0, "box needs positive extents");
  AddBoxFaces(mesh, AabbCorners(min_world, max_world), Eigen::Matrix3d::Identity(), 1.0, material);
}

void AddOrientedBox(TriangleMesh& mesh, const Eigen::Matrix3d& R_world_box,
                    const Eigen::Vector3d& center_world, const Eigen::Vector3d& half_extent_m, int material) {
  PGFF_CHECK(half_extent_m.minCoeff() > 0.0, "box needs positive extents");
  std::array<Eigen::Vector3d, 8> c = AabbCorners(-half_extent_m, half_extent_m);
  for (Eigen::Vector3d& p : c) p = center_world + R_world_box * p;
  AddBoxFaces(mesh, c, R_world_box, 1.0, material);
}

void AddRoomInterior(TriangleMesh& mesh, const Eigen::Vector3d& min_world, const Eigen::Vector3d& max_world,
                     int floor_material, int wall_material, int ceiling_material) {
  PGFF_CHECK((max_world - min_world).minCoeff() > 0.0, "room needs positive extents");
  const std::size_t first = mesh.triangles.size();
  AddBoxFaces(mesh, AabbCorners(min_world, max_world), Eigen::Matrix3d::Identity(), -1.0, wall_material);
  // AddBoxFaces emits faces axis by axis, low side first: the z faces are the last four triangles.
  for (std::size_t t = first + 8; t < first + 10; ++t) mesh.triangle_material[t] = floor_material;
  for (std::size_t t = first + 10; t < first + 12; ++t) mesh.triangle_material[t] = ceiling_material;
}

void AddVerticalCylinder(TriangleMesh& mesh, const Eigen::Vector3d& base_center_world, double radius_m,
                         double height_m, int num_sides, int material) {
  PGFF_CHECK(num_sides >= 3 && radius_m > 0.0 && height_m > 0.0, "bad cylinder {} {} {}", num_sides, radius_m,
             height_m);
  const Eigen::Vector3d up(0.0, 0.0, height_m);
  const auto rim = [&](int i) {
    const double a = 2.0 * M_PI * i / num_sides;
    return Eigen::Vector3d(base_center_world + radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  };
  const Eigen::Vector3d top_center = base_center_world + up;
  for (int i = 0; i < num_sides; ++i) {
    const Eigen::Vector3d a = rim(i), b = rim(i + 1);
    const Eigen::Vector3d outward = (a + b) * 0.5 - base_center_world;
    AddQuadFacing(mesh, {a, b, Eigen::Vector3d(b + up), Eigen::Vector3d(a + up)}, outward, material);
    AddTriangleFacing(mesh, top_center, a + up, b + up, Eigen::Vector3d::UnitZ(), material);
    AddTriangleFacing(mesh, base_center_world, a, b, -Eigen::Vector3d::UnitZ(), material);
  }
}

void AddEllipsoid(TriangleMesh& mesh, const Eigen::Vector3d& center_world, const Eigen::Vector3d& radii_m,
                  int subdivisions, int material) {
  PGFF_CHECK(subdivisions >= 0 && subdivisions <= 5 && radii_m.minCoeff() > 0.0, "bad ellipsoid");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Eigen::Vector3d& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(v.size()));
      if (inserted) v.push_back((v[a] + v[b]).normalized());
      return it->second;
    };
    std::vector<Eigen::Vector3i> next;
    for (const Eigen::Vector3i& tri : f) {
      const int ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]), ca = mid(tri[2], tri[0]);
      next.insert(next.end(), {{tri[0], ab, ca}, {tri[1], bc, ab}, {tri[2], ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  const int base = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3d& p : v) AddVertex(mesh, center_world + radii_m.cwiseProduct(p));
  for (const Eigen::Vector3i& tri : f)
    PushTriangle(mesh, base + tri[0], base + tri[1], base + tri[2], material);
}

namespace {

// Front-facing rectangle of a wall in (along, height) coordinates; the wall's front is its left side.
struct WallFrame {
  Eigen::Vector2d start, dir, normal;
  double z0;
  Eigen::Vector3d At(double along_m, double height_m, double behind_m = 0.0) const {
    const Eigen::Vector2d xy = start + dir * along_m - normal * behind_m;
    return {xy.x(), xy.y(), z0 + height_m};
  }
  Eigen::Vector3d Normal3() const { return {normal.x(), normal.y(), 0.0}; }
  Eigen::Vector3d Dir3() const { return {dir.x(), dir.y(), 0.0}; }
};

void AddWallPanel(TriangleMesh& mesh, const WallFrame& w, double a0, double a1, double h0, double h1,
                  int material) {
  if (a1 - a0 < 1e-6 || h1 - h0 < 1e-6) return;
  AddQuadFacing(mesh, {w.At(a0, h0), w.At(a1, h0), w.At(a1, h1), w.At(a0, h1)}, w.Normal3(), material);
}

void AddRecess(TriangleMesh& mesh, const WallFrame& w, double a0, double a1, const WallOpening& o) {
  const double d = o.depth_m, h0 = o.bottom_m, h1 = o.top_m;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  AddQuadFacing(mesh, {w.At(a0, h0, d), w.At(a1, h0, d), w.At(a1, h1, d), w.At(a0, h1, d)}, w.Normal3(),
                o.material);
  AddQuadFacing(mesh, {w.At(a0, h0), w.At(a0, h0, d), w.At(a0, h1, d), w.At(a0, h1)}, w.Dir3(), o.material);
  AddQuadFacing(mesh, {w.At(a1, h0), w.At(a1, h0, d), w.At(a1, h1, d), w.At(a1, h1)}, -w.Dir3(), o.material);
  AddQuadFacing(mesh, {w.At(a0, h1), w.At(a1, h1), w.At(a1, h1, d), w.At(a0, h1, d)}, -up, o.material);
  AddQuadFacing(mesh, {w.At(a0, h0), w.At(a1, h0), w.At(a1, h0, d), w.At(a0, h0, d)}, up, o.material);
}

}  // namespace

void AddWall(TriangleMesh& mesh, const Eigen::Vector2d& start_xy, const Eigen::Vector2d& end_xy,
             double z_bottom, double z_top, int material, const std::vector<WallOpening>& openings) {
  const double length = (end_xy - start_xy).norm();
  const double height = z_top - z_bottom;
  PGFF_CHECK(length > 1e-6 && height > 0.0, "wall needs positive length and height");
  WallFrame w;
  w.start = start_xy;
  w.dir = (end_xy - start_xy) / length;
  w.normal = Eigen::Vector2d(-w.dir.y(), w.dir.x());
  w.z0 = z_bottom;
  std::vector<WallOpening> sorted = openings;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.center_m < b.center_m; });
  double done = 0.0;
  for (const WallOpening& o : sorted) {
    const double a0 = o.center_m - 0.5 * o.width_m, a1 = o.center_m + 0.5 * o.width_m;
    PGFF_CHECK(a0 >= done - kEps && a1 <= length + kEps && o.bottom_m >= 0.0 && o.top_m <= height + kEps &&
                   o.top_m > o.bottom_m && o.depth_m >= 0.0,
               "wall opening at {:.2f} m (width {:.2f}) does not fit the wall (length {:.2f}, done {:.2f})",
               o.center_m, o.width_m, length, done);
    AddWallPanel(mesh, w, done, a0, 0.0, height, material);
    AddWallPanel(mesh, w, a0, a1, o.top_m, height, material);
    AddWallPanel(mesh, w, a0, a1, 0.0, o.bottom_m, material);
    if (o.depth_m > 0.0) AddRecess(mesh, w, a0, a1, o);
    done = a1;
  }
  AddWallPanel(mesh, w, done, length, 0.0, height, material);
}

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  return (p - ClosestPointOnTriangle(p, a, b, c)).norm();
}

double TriangleArea(const TriangleMesh& mesh, std::size_t i) {
  const Eigen::Vector3i& t = mesh.triangles[i];
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

void WriteMeshPly(const std::string& path, const TriangleMesh& mesh) {
  static_assert(std::endian::native == std::endian::little, "the PLY writer emits the host byte order");
  PGFF_CHECK(mesh.triangle_material.size() == mesh.triangles.size(), "one material per triangle");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw RuntimeError(fmt::format("cannot write mesh file '{}'", path));
  out << "ply\nformat binary_little_endian 1.0\ncomment pgff simulated world, z up, metres\n"
      << "element vertex " << mesh.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n"
      << "property int material\nend_header\n";
  for (const Eigen::Vector3f& v : mesh.vertices)
    out.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(float));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const unsigned char count = 3;
    const std::int32_t material = mesh.triangle_material[i];
    out.write(reinterpret_cast<const char*>(&count), 1);
    out.write(reinterpret_cast<const char*>(mesh.triangles[i].data()), 3 * sizeof(std::int32_t));
    out.write(reinterpret_cast<const char*>(&material), sizeof(material));
  }
  if (!out) throw RuntimeError(fmt::format("failed writing mesh file '{}'", path));
}

}  // namespace pgff::sim
