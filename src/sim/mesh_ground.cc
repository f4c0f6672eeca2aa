// Ground of the outdoor worlds: smooth noise and the heightfield mesh it is sampled into.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"
#include "pgff/sim/mesh_builder.h"

namespace pgff::sim {

namespace {

std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A lattice value in [-1, 1] from a hash, so the noise needs no table and is unbounded in extent.
double LatticeValue(std::uint64_t key, std::int64_t ix, std::int64_t iy) {
  const std::uint64_t h = Mix(key ^ Mix(static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                                        static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL));
  return 2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0;
}

// Quintic fade: zero first and second derivatives at the lattice lines keep the ground C2.
double Fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

}  // namespace

SmoothNoise2d::SmoothNoise2d(Rng& rng, double wavelength_m, double amplitude_m, int num_octaves)
    : wavelength_m_(wavelength_m), amplitude_m_(amplitude_m) {
  PGFF_CHECK(wavelength_m > 0.0 && num_octaves >= 1, "bad noise parameters");
  for (int o = 0; o < num_octaves; ++o) octave_keys_.push_back(rng.NextU64());
}

double SmoothNoise2d::Octave(const Eigen::Vector2d& xy, std::uint64_t key) const {
  const double fx = std::floor(xy.x()), fy = std::floor(xy.y());
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double u = Fade(xy.x() - fx), v = Fade(xy.y() - fy);
  const double v00 = LatticeValue(key, ix, iy), v10 = LatticeValue(key, ix + 1, iy);
  const double v01 = LatticeValue(key, ix, iy + 1), v11 = LatticeValue(key, ix + 1, iy + 1);
  return (v00 * (1 - u) + v10 * u) * (1 - v) + (v01 * (1 - u) + v11 * u) * v;
}

double SmoothNoise2d::operator()(const Eigen::Vector2d& xy_world) const {
  double sum = 0.0, weight_sum = 0.0, weight = 1.0, frequency = 1.0 / wavelength_m_;
  for (std::uint64_t key : octave_keys_) {
    sum += weight * Octave(xy_world * frequency, key);
    weight_sum += weight;
    weight *= 0.5;
    frequency *= 2.0;
  }
  return amplitude_m_ * sum / weight_sum;
}

double HeightGrid::HeightAt(const Eigen::Vector2d& xy_world) const {
  PGFF_CHECK(num_x >= 2 && num_y >= 2, "empty height grid");
  const Eigen::Vector2d g = (xy_world - origin_xy) / cell_m;
  const double gx = std::clamp(g.x(), 0.0, num_x - 1.0), gy = std::clamp(g.y(), 0.0, num_y - 1.0);
  const int i = std::min(static_cast<int>(gx), num_x - 2), j = std::min(static_cast<int>(gy), num_y - 2);
  const double u = gx - i, v = gy - j;
  const double h00 = Vertex(i, j), h10 = Vertex(i + 1, j), h01 = Vertex(i, j + 1), h11 = Vertex(i + 1, j + 1);
  // Same split as AddGround: triangles (00, 10, 11) and (00, 11, 01).
  if (u >= v) return h00 + u * (h10 - h00) + v * (h11 - h10);
  return h00 + v * (h01 - h00) + u * (h11 - h01);
}

namespace {

// The mesh is linear per triangle, so its extremes over a rectangle lie on vertices or the rectangle's
// boundary; sampling both at half-cell steps is exact to the slope times a quarter cell.
template <typename Reduce>
double ReduceOver(const HeightGrid& grid, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double init,
                  Reduce reduce) {
  double r = init;
  const double step = 0.5 * grid.cell_m;
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / step)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / step)));
  for (int a = 0; a <= nx; ++a) {
    for (int b = 0; b <= ny; ++b) {
      const Eigen::Vector2d xy(lo.x() + (hi.x() - lo.x()) * a / nx, lo.y() + (hi.y() - lo.y()) * b / ny);
      r = reduce(r, grid.HeightAt(xy));
    }
  }
  return r;
}

}  // namespace

double HeightGrid::MinHeightIn(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy) const {
  return ReduceOver(*this, min_xy, max_xy, std::numeric_limits<double>::infinity(),
                    [](double a, double b) { return std::min(a, b); });
}

double HeightGrid::MaxHeightIn(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy) const {
  return ReduceOver(*this, min_xy, max_xy, -std::numeric_limits<double>::infinity(),
                    [](double a, double b) { return std::max(a, b); });
}

HeightGrid MakeHeightGrid(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy, double cell_m,
                          const HeightFunction& height_fn) {
  PGFF_CHECK(cell_m > 0.0 && (max_xy - min_xy).minCoeff() > 0.0, "bad height grid extent");
  HeightGrid grid;
  grid.origin_xy = min_xy;
  grid.cell_m = cell_m;
  grid.num_x = static_cast<int>(std::ceil((max_xy.x() - min_xy.x()) / cell_m)) + 1;
  grid.num_y = static_cast<int>(std::ceil((max_xy.y() - min_xy.y()) / cell_m)) + 1;
  grid.height_m.resize(static_cast<std::size_t>(grid.num_x) * grid.num_y);
  for (int j = 0; j < grid.num_y; ++j) {
    for (int i = 0; i < grid.num_x; ++i) {
      grid.height_m[static_cast<std::size_t>(j) * grid.num_x + i] =
          height_fn(min_xy + cell_m * Eigen::Vector2d(i, j));
    }
  }
  return grid;
}

void AddGround(TriangleMesh& mesh, const HeightGrid& grid,
               const std::function<int(const Eigen::Vector2d& xy_world)>& material_at,
               const std::function<bool(const Eigen::Vector2d& xy_world)>& skip_cell) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int j = 0; j < grid.num_y; ++j) {
    for (int i = 0; i < grid.num_x; ++i) {
      const Eigen::Vector2d xy = grid.origin_xy + grid.cell_m * Eigen::Vector2d(i, j);
      mesh.vertices.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                                 static_cast<float>(grid.Vertex(i, j)));
    }
  }
  const auto index = [&](int i, int j) { return base + j * grid.num_x + i; };
  for (int j = 0; j + 1 < grid.num_y; ++j) {
    for (int i = 0; i + 1 < grid.num_x; ++i) {
      const Eigen::Vector2d center = grid.origin_xy + grid.cell_m * Eigen::Vector2d(i + 0.5, j + 0.5);
      if (skip_cell && skip_cell(center)) continue;
      const int material = material_at(center);
      // Counter-clockwise seen from above: normals up.
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i + 1, j + 1));
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j + 1), index(i, j + 1));
      mesh.triangle_material.insert(mesh.triangle_material.end(), 2, material);
    }
  }
}

}  // namespace pgff::sim
