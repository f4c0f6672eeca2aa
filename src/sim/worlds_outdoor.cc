// Outdoor building blocks: ground, buildings with windows, trees, poles, cars, benches, and their placement
// with clearance from the route.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

Eigen::Matrix3d Yaw(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// One storey band of a facade from `start` to `end` (front to the left), windows centred and evenly spaced.
void AddFacadeBand(TriangleMesh& mesh, const Eigen::Vector2d& start, const Eigen::Vector2d& end, double z0,
                   double z1, double window_sill_z, const BuildingStyle& style) {
  std::vector<WallOpening> windows;
  const double length = (end - start).norm();
  const double bottom = window_sill_z - z0, top = bottom + style.window_height_m;
  const int count = static_cast<int>(std::floor((length - 1.0) / style.window_spacing_m));
  if (style.windows && count >= 1 && bottom > 0.0 && top <= (z1 - z0) - 0.3) {
    for (int j = 0; j < count; ++j) {
      const double center = 0.5 * length + (j - 0.5 * (count - 1)) * style.window_spacing_m;
      windows.push_back({center, style.window_width_m, bottom, top, 0.12, kMatGlass});
    }
  }
  AddWall(mesh, start, end, z0, z1, style.material, windows);
}

}  // namespace

HeightGrid MakeOutdoorGround(const Footprint& extent, const WorldParams& params, Rng& rng, double base_m,
                             const HeightFunction& flatten) {
  const SmoothNoise2d noise(rng, 30.0, params.ground_roughness_m, 3);
  const double slope_dir = rng.Uniform(-M_PI, M_PI), grade = rng.Uniform(0.0, params.ground_max_slope);
  const Eigen::Vector2d downhill(std::cos(slope_dir), std::sin(slope_dir));
  const Eigen::Vector2d center = extent.Center();
  const HeightFunction height = [&](const Eigen::Vector2d& xy) {
    const double relief = noise(xy) + grade * downhill.dot(xy - center);
    return base_m + (flatten ? flatten(xy) : 1.0) * relief;
  };
  // 2 m cells resolve the shortest noise octave (7.5 m) and keep the mesh a few ten thousand triangles.
  return MakeHeightGrid(extent.min_xy, extent.max_xy, 2.0, height);
}

BuildingStyle DrawBuildingStyle(Rng& rng) {
  BuildingStyle s;
  const double r = rng.Uniform();
  s.material = r < 0.35 ? kMatPlaster : r < 0.6 ? kMatBrick : r < 0.85 ? kMatConcrete : kMatGlass;
  s.windows = s.material != kMatGlass;  // a glass curtain wall has no recessed windows
  s.storey_m = rng.Uniform(3.0, 3.8);
  s.window_width_m = rng.Uniform(1.0, 1.8);
  s.window_height_m = rng.Uniform(1.2, 1.7);
  s.window_spacing_m = s.window_width_m + rng.Uniform(0.8, 2.5);
  return s;
}

void AddFacade(TriangleMesh& mesh, const Eigen::Vector2d& start, const Eigen::Vector2d& end, double base_z,
               double ground_top_z, double top_z, const BuildingStyle& style) {
  PGFF_CHECK(top_z > ground_top_z && ground_top_z >= base_z, "facade heights out of order");
  // Bands: the first from below the ground to the first floor, then one per storey.
  std::vector<double> levels = {base_z};
  for (double z = ground_top_z + style.storey_m; z < top_z - 0.5; z += style.storey_m) levels.push_back(z);
  levels.push_back(top_z);
  for (std::size_t b = 0; b + 1 < levels.size(); ++b) {
    const double floor_z = b == 0 ? ground_top_z : levels[b];
    AddFacadeBand(mesh, start, end, levels[b], levels[b + 1], floor_z + 0.9, style);
  }
}

void AddBuilding(TriangleMesh& mesh, const Footprint& f, double base_z, double ground_top_z, double top_z,
                 const BuildingStyle& style) {
  const Eigen::Vector2d p[4] = {
      f.min_xy, {f.max_xy.x(), f.min_xy.y()}, f.max_xy, {f.min_xy.x(), f.max_xy.y()}};
  // Walking the footprint anticlockwise, its outside is on the right: facades run backwards.
  for (int k = 0; k < 4; ++k) AddFacade(mesh, p[(k + 1) % 4], p[k], base_z, ground_top_z, top_z, style);
  const auto at = [&](const Eigen::Vector2d& xy) { return Eigen::Vector3d(xy.x(), xy.y(), top_z); };
  AddQuad(mesh, at(p[0]), at(p[1]), at(p[2]), at(p[3]),
          style.material == kMatGlass ? kMatConcrete : style.material);
}

TriangleMesh MakeTree(Rng& rng, double* crown_radius_m) {
  TriangleMesh tree;
  const double trunk_radius = rng.Uniform(0.12, 0.3), trunk_height = rng.Uniform(2.2, 3.8);
  const double rx = rng.Uniform(1.5, 3.2), ry = rx * rng.Uniform(0.85, 1.15), rz = rng.Uniform(1.3, 2.6);
  const Eigen::Vector3d crown_center(0.0, 0.0, trunk_height + 0.6 * rz);
  AddVerticalCylinder(tree, Eigen::Vector3d(0, 0, -0.3), trunk_radius, trunk_height + 0.3 + 0.5 * rz, 8,
                      kMatBark);
  const std::size_t first = tree.vertices.size();
  AddEllipsoid(tree, crown_center, Eigen::Vector3d(rx, ry, rz), 2, kMatFoliage);
  // Foliage is lumpy, not a smooth ellipsoid.
  constexpr double kLump = 0.12;
  for (std::size_t i = first; i < tree.vertices.size(); ++i) {
    const Eigen::Vector3d v = tree.vertices[i].cast<double>();
    tree.vertices[i] = (crown_center + (v - crown_center) * (1.0 + rng.Uniform(-kLump, kLump))).cast<float>();
  }
  *crown_radius_m = std::max(rx, ry) * (1.0 + kLump);
  return tree;
}

TriangleMesh MakePole(Rng& rng, const Eigen::Vector2d& arm_dir) {
  TriangleMesh pole;
  const double radius = rng.Uniform(0.07, 0.13), height = rng.Uniform(4.5, 8.0);
  AddVerticalCylinder(pole, Eigen::Vector3d(0, 0, -0.3), radius, height + 0.3, 8, kMatMetal);
  const Eigen::Vector2d d = arm_dir.normalized();
  const Eigen::Matrix3d R = Yaw(std::atan2(d.y(), d.x()));
  const Eigen::Vector3d d3(d.x(), d.y(), 0.0);
  AddOrientedBox(pole, R, 0.6 * d3 + Eigen::Vector3d(0, 0, height - 0.1), Eigen::Vector3d(0.6, 0.05, 0.05),
                 kMatMetal);
  AddOrientedBox(pole, R, 1.15 * d3 + Eigen::Vector3d(0, 0, height - 0.22), Eigen::Vector3d(0.3, 0.15, 0.07),
                 kMatMetal);
  return pole;
}

TriangleMesh MakeCar(Rng& rng, double yaw_rad, Eigen::Vector2d* half_extent_xy) {
  TriangleMesh car;
  const double length = rng.Uniform(3.9, 4.8), width = rng.Uniform(1.7, 1.9),
               body_h = rng.Uniform(0.55, 0.75);
  const double cabin_l = length * rng.Uniform(0.45, 0.6), cabin_h = rng.Uniform(0.45, 0.6);
  constexpr double kClearance = 0.3;
  const Eigen::Matrix3d R = Yaw(yaw_rad);
  AddOrientedBox(car, R, R * Eigen::Vector3d(0, 0, kClearance + 0.5 * body_h),
                 Eigen::Vector3d(0.5 * length, 0.5 * width, 0.5 * body_h), kMatCarPaint);
  // The cabin is mostly windows: dark to the LiDAR.
  AddOrientedBox(car, R, R * Eigen::Vector3d(-0.05 * length, 0, kClearance + body_h + 0.5 * cabin_h),
                 Eigen::Vector3d(0.5 * cabin_l, 0.5 * width - 0.08, 0.5 * cabin_h), kMatGlass);
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Eigen::Vector3d c(sx * (0.5 * length - 0.75), sy * (0.5 * width - 0.1), kClearance);
      AddOrientedBox(car, R, R * c, Eigen::Vector3d(0.3, 0.11, 0.3), kMatRubber);
    }
  }
  const double cy = std::abs(std::cos(yaw_rad)), sy = std::abs(std::sin(yaw_rad));
  *half_extent_xy =
      Eigen::Vector2d(cy * 0.5 * length + sy * 0.5 * width, sy * 0.5 * length + cy * 0.5 * width);
  return car;
}

TriangleMesh MakeBench(double yaw_rad) {
  TriangleMesh bench;
  const Eigen::Matrix3d R = Yaw(yaw_rad);
  AddOrientedBox(bench, R, Eigen::Vector3d(0, 0, 0.45), Eigen::Vector3d(0.9, 0.22, 0.04), kMatWood);
  for (double sx : {-0.75, 0.75}) {
    AddOrientedBox(bench, R, R * Eigen::Vector3d(sx, 0, 0.1), Eigen::Vector3d(0.05, 0.2, 0.31), kMatConcrete);
  }
  return bench;
}

void AppendTranslated(TriangleMesh& mesh, const TriangleMesh& part, const Eigen::Vector3d& offset) {
  const std::size_t first = mesh.vertices.size();
  mesh.Append(part);
  const Eigen::Vector3f o = offset.cast<float>();
  for (std::size_t i = first; i < mesh.vertices.size(); ++i) mesh.vertices[i] += o;
}

OutdoorPlacer::OutdoorPlacer(TriangleMesh& mesh, const HeightGrid& ground,
                             const std::vector<RouteWaypoint>& route, double route_clearance_m)
    : mesh_(mesh), ground_(ground), route_(route, 0.25), route_clearance_m_(route_clearance_m) {}

bool OutdoorPlacer::Fits(const Footprint& f, Layer layer, double gap_m) const {
  for (const Occupied& o : occupied_) {
    // Crowns are high: they overhang what stands on the ground and mingle with other crowns.
    const bool passes_over = (layer == Layer::kCanopy) != (o.layer == Layer::kCanopy) &&
                             layer != Layer::kSolid && o.layer != Layer::kSolid;
    const bool both_crowns = layer == Layer::kCanopy && o.layer == Layer::kCanopy;
    if (!passes_over && !both_crowns && f.Overlaps(o.footprint, gap_m)) return false;
  }
  return route_.DistanceTo(f, route_clearance_m_) >= route_clearance_m_;
}

void OutdoorPlacer::Append(const TriangleMesh& part, const Eigen::Vector2d& xy) {
  AppendTranslated(mesh_, part, Eigen::Vector3d(xy.x(), xy.y(), ground_.HeightAt(xy)));
}

bool OutdoorPlacer::PlaceOnGround(const TriangleMesh& part, const Footprint& f, const Eigen::Vector2d& xy) {
  if (!Fits(f, Layer::kGround, 0.3)) return false;
  Append(part, xy);
  Occupy(f, Layer::kGround);
  return true;
}

bool OutdoorPlacer::AddTree(const Eigen::Vector2d& xy, Rng& rng) {
  double crown_radius = 0.0;
  const TriangleMesh tree = MakeTree(rng, &crown_radius);
  const Footprint trunk = Footprint::Around(xy, 0.5, 0.5);
  const Footprint crown = Footprint::Around(xy, crown_radius, crown_radius);
  if (!Fits(trunk, Layer::kGround, 0.3) || !Fits(crown, Layer::kCanopy, 0.3)) return false;
  Append(tree, xy);
  Occupy(trunk, Layer::kGround);
  Occupy(crown, Layer::kCanopy);
  return true;
}

bool OutdoorPlacer::AddPole(const Eigen::Vector2d& xy, const Eigen::Vector2d& arm_dir, Rng& rng) {
  const TriangleMesh pole = MakePole(rng, arm_dir);
  const Footprint f = Footprint::Around(xy + 0.7 * arm_dir.normalized(), 0.8, 0.8);
  return PlaceOnGround(pole, f, xy);
}

bool OutdoorPlacer::AddCar(const Eigen::Vector2d& xy, double yaw_rad, Rng& rng) {
  Eigen::Vector2d half;
  const TriangleMesh car = MakeCar(rng, yaw_rad, &half);
  return PlaceOnGround(car, Footprint::Around(xy, half.x(), half.y()), xy);
}

bool OutdoorPlacer::AddBench(const Eigen::Vector2d& xy, double yaw_rad) {
  const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
  return PlaceOnGround(MakeBench(yaw_rad), Footprint::Around(xy, 0.9 * c + 0.22 * s, 0.9 * s + 0.22 * c), xy);
}

bool OutdoorPlacer::AddBuildingIfFree(const Footprint& f, double height_m, const BuildingStyle& style,
                                      double gap_m) {
  if (!IsFree(f, gap_m)) return false;
  const double ground_top = ground_.MaxHeightIn(f.min_xy, f.max_xy);
  AddBuilding(mesh_, f, ground_.MinHeightIn(f.min_xy, f.max_xy) - 0.3, ground_top, ground_top + height_m,
              style);
  Occupy(f);
  return true;
}

void OutdoorPlacer::AddCarPark(const Footprint& area, Rng& rng) {
  // Modules of two rows of perpendicular bays (5 m deep, 2.6 m wide) facing a 6 m aisle.
  constexpr double kBayDepth = 5.0, kBayWidth = 2.6, kAisle = 6.0;
  for (double y0 = area.min_xy.y(); y0 + 2.0 * kBayDepth + kAisle <= area.max_xy.y();
       y0 += 2.0 * kBayDepth + kAisle) {
    for (double row_y : {y0 + 0.5 * kBayDepth, y0 + 1.5 * kBayDepth + kAisle}) {
      for (double x = area.min_xy.x() + 0.5 * kBayWidth; x + 0.5 * kBayWidth <= area.max_xy.x();
           x += kBayWidth) {
        if (rng.Uniform() > 0.65) continue;
        const double yaw = (rng.Uniform() < 0.5 ? 0.5 : -0.5) * M_PI + rng.Uniform(-0.05, 0.05);
        AddCar(Eigen::Vector2d(x, row_y), yaw, rng);
      }
    }
  }
}

void OutdoorPlacer::Scatter(const Footprint& area, double trees, double benches, double poles, Rng& rng) {
  const double area_k = area.Size().prod() / 1000.0;
  const auto count = [&](double density) { return static_cast<int>(density * area_k + rng.Uniform()); };
  const auto random_xy = [&]() {
    return Eigen::Vector2d(rng.Uniform(area.min_xy.x(), area.max_xy.x()),
                           rng.Uniform(area.min_xy.y(), area.max_xy.y()));
  };
  for (int i = count(trees); i > 0; --i) AddTree(random_xy(), rng);
  for (int i = count(benches); i > 0; --i) AddBench(random_xy(), rng.Uniform(-M_PI, M_PI));
  for (int i = count(poles); i > 0; --i) {
    const double a = rng.Uniform(-M_PI, M_PI);
    AddPole(random_xy(), Eigen::Vector2d(std::cos(a), std::sin(a)), rng);
  }
}

}  // namespace pgff::sim::internal
