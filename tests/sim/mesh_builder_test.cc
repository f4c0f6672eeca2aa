// Primitives of the mesh builder: closedness and orientation through the divergence theorem, walls and
// recesses by ray casting, the point-triangle distance against dense sampling, the PLY writer.
#include "pgff/sim/mesh_builder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "pgff/common/rng.h"
#include "worlds_test_util.h"

namespace pgff::sim {
namespace {

// Signed volume from the divergence theorem: the true volume for a closed mesh with outward normals,
// its negative for inward normals, and generally wrong for an open one.
double SignedVolume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// A closed mesh stays closed, with the same volume, when moved; an open one changes its signed volume.
double SignedVolumeShifted(TriangleMesh mesh, const Eigen::Vector3f& shift) {
  for (Eigen::Vector3f& v : mesh.vertices) v += shift;
  return SignedVolume(mesh);
}

TEST(MeshBuilderTest, BoxIsClosedWithOutwardNormals) {
  TriangleMesh mesh;
  AddBox(mesh, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(3, 5, 7), 4);
  ASSERT_EQ(mesh.NumTriangles(), 12u);
  EXPECT_NEAR(SignedVolume(mesh), 2.0 * 3.0 * 4.0, 1e-4);
  EXPECT_NEAR(SignedVolumeShifted(mesh, Eigen::Vector3f(10, -4, 2)), 24.0, 1e-3);
  for (int m : mesh.triangle_material) EXPECT_EQ(m, 4);
}

TEST(MeshBuilderTest, OrientedBoxHasItsVolumeWherePlaced) {
  TriangleMesh mesh;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  AddOrientedBox(mesh, R, Eigen::Vector3d(5, 0, 1), Eigen::Vector3d(0.5, 1.0, 1.5), 0);
  EXPECT_NEAR(SignedVolume(mesh), 1.0 * 2.0 * 3.0, 1e-4);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& v : mesh.vertices) centroid += v.cast<double>();
  EXPECT_NEAR((centroid / mesh.vertices.size() - Eigen::Vector3d(5, 0, 1)).norm(), 0.0, 1e-5);
}

TEST(MeshBuilderTest, RoomInteriorFacesInwardsWithItsMaterials) {
  TriangleMesh mesh;
  AddRoomInterior(mesh, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 3, 2.5), 1, 2, 3);
  EXPECT_NEAR(SignedVolume(mesh), -4.0 * 3.0 * 2.5, 1e-4);
  const test::BruteMesh brute(mesh);
  ASSERT_EQ(mesh.NumTriangles(), 12u);
  for (std::size_t t = 0; t < mesh.NumTriangles(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const double z =
        (mesh.vertices[tri[0]].z() + mesh.vertices[tri[1]].z() + mesh.vertices[tri[2]].z()) / 3.0;
    const bool horizontal = mesh.vertices[tri[0]].z() == mesh.vertices[tri[1]].z() &&
                            mesh.vertices[tri[1]].z() == mesh.vertices[tri[2]].z();
    const int expected = !horizontal ? 2 : z < 1.0 ? 1 : 3;
    EXPECT_EQ(mesh.triangle_material[t], expected) << "triangle " << t;
  }
}

TEST(MeshBuilderTest, CylinderAndEllipsoidAreClosedWithTheirVolumes) {
  TriangleMesh cylinder;
  AddVerticalCylinder(cylinder, Eigen::Vector3d(1, 1, 0), 0.5, 2.0, 16, 0);
  const double polygon_area = 0.5 * 16 * 0.25 * std::sin(2.0 * M_PI / 16);
  EXPECT_NEAR(SignedVolume(cylinder), polygon_area * 2.0, 1e-4);
  EXPECT_NEAR(SignedVolumeShifted(cylinder, Eigen::Vector3f(3, 3, 3)), polygon_area * 2.0, 1e-3);

  TriangleMesh ellipsoid;
  AddEllipsoid(ellipsoid, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(2, 1, 1.5), 3, 0);
  EXPECT_EQ(ellipsoid.NumTriangles(), 20u * 64u);
  // An inscribed polyhedron: slightly less than 4/3 pi abc, converging with subdivision.
  const double exact = 4.0 / 3.0 * M_PI * 2.0 * 1.0 * 1.5;
  EXPECT_LT(SignedVolume(ellipsoid), exact);
  EXPECT_GT(SignedVolume(ellipsoid), 0.98 * exact);
}

TEST(MeshBuilderTest, WallRecessAndHoleAreWhereTheyWereAsked) {
  TriangleMesh mesh;
  // Wall along +x at y = 0; its front faces +y (left of the direction of travel).
  AddWall(mesh, Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), 0.0, 3.0, 1,
          {{3.0, 1.0, 0.0, 2.1, 0.25, 7}, {7.0, 2.0, 0.5, 2.5, 0.0, 0}});
  const test::BruteMesh brute(mesh);
  const Eigen::Vector3d toward_wall(0, -1, 0);
  const auto hit = [&](double x, double z) {
    return brute.Cast(Eigen::Vector3d(x, 5, z), toward_wall, 100.0);
  };
  ASSERT_TRUE(hit(1.0, 1.5));
  EXPECT_NEAR(*hit(1.0, 1.5), 5.0, 1e-6);  // plain wall
  ASSERT_TRUE(hit(3.0, 1.0));
  EXPECT_NEAR(*hit(3.0, 1.0), 5.25, 1e-6);  // door leaf, 0.25 m back
  EXPECT_NEAR(*hit(3.0, 2.5), 5.0, 1e-6);   // wall above the door
  EXPECT_FALSE(hit(7.0, 1.5));              // through the hole
  EXPECT_NEAR(*hit(7.0, 0.2), 5.0, 1e-6);   // sill below the hole
  EXPECT_NEAR(*hit(7.0, 2.8), 5.0, 1e-6);   // lintel above it
  // Every face of the recess is seen from the corridor side: their normals point to +y or sideways.
  for (std::size_t t = 0; t < mesh.NumTriangles(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                          c = mesh.vertices[tri[2]].cast<double>();
    EXPECT_GE((b - a).cross(c - a).normalized().y(), -1e-6) << "triangle " << t << " faces into the wall";
  }
}

TEST(MeshBuilderTest, PointTriangleDistanceMatchesDenseSampling) {
  Rng rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d a(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector3d b(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector3d c(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector3d p = 2.0 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    constexpr int kSteps = 300;
    double sampled = 1e9;
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; i + j <= kSteps; ++j) {
        const Eigen::Vector3d q = a + (b - a) * (double(i) / kSteps) + (c - a) * (double(j) / kSteps);
        sampled = std::min(sampled, (q - p).norm());
      }
    }
    const double exact = PointTriangleDistance(p, a, b, c);
    const double spacing = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / kSteps;
    EXPECT_LE(exact, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(exact, sampled - spacing) << "trial " << trial;
  }
}

TEST(MeshBuilderTest, HeightGridInterpolatesExactlyLikeItsMesh) {
  Rng rng(5);
  const SmoothNoise2d noise(rng, 20.0, 0.5);
  const HeightGrid grid = MakeHeightGrid(Eigen::Vector2d(-10, -5), Eigen::Vector2d(30, 25), 2.0,
                                         [&](const Eigen::Vector2d& xy) { return noise(xy); });
  TriangleMesh mesh;
  AddGround(mesh, grid, [](const Eigen::Vector2d&) { return 4; });
  const test::BruteMesh brute(mesh);
  double max_abs = 0.0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d xy(rng.Uniform(-9.5, 29.5), rng.Uniform(-4.5, 24.5));
    const auto hit = brute.Cast(Eigen::Vector3d(xy.x(), xy.y(), 10.0), Eigen::Vector3d(0, 0, -1), 100.0);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(10.0 - *hit, grid.HeightAt(xy), 1e-5);
    max_abs = std::max(max_abs, std::abs(grid.HeightAt(xy)));
  }
  EXPECT_LE(max_abs, 0.5);
  EXPECT_GT(max_abs, 0.05);  // the noise is not flat
  EXPECT_LE(grid.MinHeightIn(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 10)),
            grid.HeightAt(Eigen::Vector2d(5, 5)));
  EXPECT_GE(grid.MaxHeightIn(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 10)),
            grid.HeightAt(Eigen::Vector2d(5, 5)));
}

TEST(MeshBuilderTest, AppendShiftsIndices) {
  TriangleMesh a, b;
  AddBox(a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1);
  AddBox(b, Eigen::Vector3d::Constant(2), Eigen::Vector3d::Constant(3), 2);
  a.Append(b);
  ASSERT_EQ(a.NumTriangles(), 24u);
  EXPECT_NEAR(SignedVolume(a), 2.0, 1e-4);
  for (std::size_t t = 12; t < 24; ++t) {
    EXPECT_EQ(a.triangle_material[t], 2);
    for (int k = 0; k < 3; ++k) EXPECT_GE(a.vertices[a.triangles[t][k]].x(), 2.0f);
  }
}

TEST(MeshBuilderTest, PlyHeaderCountsAndSizeMatchTheMesh) {
  TriangleMesh mesh;
  AddBox(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 3);
  AddVerticalCylinder(mesh, Eigen::Vector3d(2, 0, 0), 0.3, 1.0, 7, 5);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "pgff_mesh_builder_test.ply";
  WriteMeshPly(path.string(), mesh);
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t vertices = 0, faces = 0, header_bytes = 0;
  while (std::getline(in, line)) {
    header_bytes += line.size() + 1;
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
    if (line.rfind("element face ", 0) == 0) faces = std::stoul(line.substr(13));
    if (line == "end_header") break;
  }
  EXPECT_EQ(vertices, mesh.vertices.size());
  EXPECT_EQ(faces, mesh.NumTriangles());
  // float xyz per vertex; uchar count, three int indices and an int material per face.
  EXPECT_EQ(std::filesystem::file_size(path), header_bytes + 12 * vertices + 17 * faces);
  std::filesystem::remove(path);
  EXPECT_THROW(WriteMeshPly("/nonexistent_dir/x.ply", mesh), std::runtime_error);
}

}  // namespace
}  // namespace pgff::sim
