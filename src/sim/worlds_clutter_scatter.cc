// Street clutter and vegetation scattered beside the outdoor stretches of a route (issue 20). Works on any
// finished world (procedural or built along a path): it needs only the route, its labels, the ground
// height and the static mesh, which everything placed keeps clear of.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "worlds_clutter_internal.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

constexpr double kStepM = 3.0;              // route distance between placement tries, at density 1
constexpr double kClearanceWalkM = 1.7;     // from the route: the documented 1.5 m plus a margin
constexpr double kClearanceVehicleM = 2.7;  // 2.5 m plus a margin
constexpr double kVehicleVergeM = 7.0;      // in vehicle mode, beyond the road (10-13 m wide)
constexpr double kMaxLateralM = 14.0;
// clutter_level 2 (a street lined like KITTI's residential roads): placement tries twice as often, in
// vehicle mode the verge begins just past the parking lane (4.5-5.5 m) instead of 7 m beyond the
// clearance, where front-garden hedges and street trees stand, and items crowd the verge's near edge
// (lateral offsets ~ u^3 instead of u^1.5): on KITTI 00 frame 94, 22 % of the points lie 0.25-2 m above
// the ground within 10 m of the sensor.
constexpr double kDenseStepFactor = 0.5;
constexpr double kDenseVehicleVergeM = 4.0;
constexpr double kDenseLateralExponent = 3.0;
constexpr double kLateralExponent = 1.5;

// A sphere, in the item frame (z above the ground), that the item keeps clear of everything else.
struct Probe {
  Eigen::Vector3d center;
  double radius_m;
};

struct Item {
  TriangleMesh mesh;
  std::vector<Probe> probes;
  double lateral_min_m = 0.0;  // range of its origin's distance from the route
  double lateral_max_m = 0.0;
  bool along_route = false;    // yaw along the route (fences, parked cars) instead of a random one
};

enum class Kind { kTree, kBush, kGrass, kBicycles, kFence, kCar, kShelter, kHedge };

// clutter_level 2: vegetation dominates (trees, hedge rows, bushes: about 70 % of the tries), as on the
// residential streets of KITTI whose scattered fraction (0.16) comes mostly from foliage.
Kind DrawDenseKind(bool vehicle, double u) {
  if (vehicle) {
    return u < 0.3 ? Kind::kTree : u < 0.5 ? Kind::kHedge : u < 0.7 ? Kind::kBush : u < 0.8 ? Kind::kGrass
           : u < 0.83 ? Kind::kBicycles : u < 0.88 ? Kind::kFence : u < 0.98 ? Kind::kCar : Kind::kShelter;
  }
  return u < 0.25 ? Kind::kTree : u < 0.4 ? Kind::kHedge : u < 0.65 ? Kind::kBush : u < 0.85 ? Kind::kGrass
         : u < 0.9 ? Kind::kBicycles : u < 0.95 ? Kind::kFence : u < 0.98 ? Kind::kCar : Kind::kShelter;
}

Kind DrawKind(int clutter_level, bool vehicle, Rng& rng) {
  // Shares of a verge's clutter; vehicle mode trades grass and bicycles for parked cars.
  const double u = rng.Uniform();
  if (clutter_level >= 2) return DrawDenseKind(vehicle, u);
  if (vehicle) {
    return u < 0.2 ? Kind::kTree : u < 0.4 ? Kind::kBush : u < 0.6 ? Kind::kGrass : u < 0.65 ? Kind::kBicycles
           : u < 0.75 ? Kind::kFence : u < 0.95 ? Kind::kCar : Kind::kShelter;
  }
  return u < 0.15 ? Kind::kTree : u < 0.4 ? Kind::kBush : u < 0.7 ? Kind::kGrass : u < 0.8 ? Kind::kBicycles
         : u < 0.92 ? Kind::kFence : u < 0.96 ? Kind::kCar : Kind::kShelter;
}

Item MakeItem(Kind kind, const WorldParams& params, double clearance_m, Rng& rng) {
  Item item;
  const bool vehicle = params.vehicle_mode;
  const double leaf = LeafScale(params);
  const double vehicle_verge = params.clutter_level >= 2 ? kDenseVehicleVergeM : kVehicleVergeM;
  const double verge = clearance_m + (vehicle ? vehicle_verge : 0.0);
  item.lateral_min_m = verge;
  item.lateral_max_m = verge + kMaxLateralM;
  switch (kind) {
    case Kind::kTree: {
      double crown = 0.0;
      item.mesh = MakeLeafTree(rng, &crown, leaf);
      item.probes = {{{0, 0, 1.0}, 0.5}, {{0, 0, 4.5}, crown}};
      break;
    }
    case Kind::kBush: {
      double r = 0.0;
      item.mesh = MakeBush(rng, &r, leaf);
      item.probes = {{{0, 0, r}, r}};
      break;
    }
    case Kind::kGrass: {
      const double r = rng.Uniform(0.6, 1.5);
      item.mesh = MakeGrassPatch(rng, r);
      item.probes = {{{0, 0, 0.2}, r}};
      break;
    }
    case Kind::kBicycles: {
      const int n = 1 + static_cast<int>(rng.UniformIndex(4));
      for (int k = 0; k < n; ++k) AppendPlaced(item.mesh, MakeBicycle(rng), M_PI / 2, {0.65 * k, 0, 0});
      for (int k = 0; k < n; ++k) item.probes.push_back({{0.65 * k, 0, 0.6}, 0.95});
      break;
    }
    case Kind::kFence: {
      const double length = rng.Uniform(6.0, 18.0);
      item.mesh = MakeFence(rng, length);
      for (double x = 0.0; x <= length; x += 1.0) item.probes.push_back({{x, 0, 0.9}, 0.4});
      item.along_route = true;
      item.lateral_min_m = verge + 0.5;
      break;
    }
    case Kind::kCar: {
      Eigen::Vector2d half;
      item.mesh = MakeRoundCar(rng, &half);
      item.probes = {{{-0.5 * half.x(), 0, 0.8}, 1.1}, {{0.5 * half.x(), 0, 0.8}, 1.1}};
      item.along_route = true;
      item.lateral_min_m = vehicle ? 4.5 : verge + 1.0;
      if (vehicle) item.lateral_max_m = 5.5;  // a parking lane at the road's edge
      break;
    }
    case Kind::kHedge: {
      const double length = rng.Uniform(6.0, 20.0);
      item.mesh = MakeHedgeRow(rng, length, leaf);
      for (double x = 0.0; x <= length; x += 1.0) item.probes.push_back({{x, 0, 0.8}, 0.7});
      item.along_route = true;
      item.lateral_min_m = verge + 0.5;
      break;
    }
    case Kind::kShelter:
      item.mesh = MakeGlassShelter(rng);
      item.probes = {{{-0.8, 0, 1.2}, 1.0}, {{0.8, 0, 1.2}, 1.0}};
      item.lateral_min_m = verge + 1.0;
      break;
  }
  return item;
}

bool IsOutdoor(const std::string& label, bool vehicle) {
  return label == "open" || (vehicle && label == "corridor");
}

// The static mesh without the ground under it, so that clearance is measured to walls, trunks and cars.
TriangleMesh Obstacles(const TriangleMesh& mesh, const HeightFunction& ground_z) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d c =
        ((mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.f).cast<double>();
    const Eigen::Vector3f n =
        (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const bool ground = std::abs(n.z()) > 0.9f * n.norm() && std::abs(c.z() - ground_z(c.head<2>())) < 0.3;
    if (ground) continue;
    out.triangles.push_back(tri);
    out.triangle_material.push_back(mesh.triangle_material[t]);
  }
  return out;
}

class Scatterer {
 public:
  Scatterer(const World& world, const WorldParams& params, const HeightFunction& ground_z)
      : ground_z_(ground_z),
        obstacles_(Obstacles(world.mesh, ground_z)),
        clearance_(obstacles_, 2.0),
        route_(world.route, 1.0),
        route_clearance_m_(params.vehicle_mode ? kClearanceVehicleM : kClearanceWalkM) {}

  // Places item with its origin at xy and the given yaw if it fits; appends it to mesh.
  bool TryPlace(const Item& item, const Eigen::Vector2d& xy, double yaw, const Eigen::Vector3d& seen_from,
                TriangleMesh& mesh) {
    const Eigen::Rotation2Dd R(yaw);
    const double z = ground_z_(xy);
    std::vector<Probe> placed;
    for (const Probe& p : item.probes) {
      const Eigen::Vector2d c = xy + R * p.center.head<2>();
      const Eigen::Vector3d c3(c.x(), c.y(), z + p.center.z());
      if (route_.DistanceTo(c, route_clearance_m_ + p.radius_m) < route_clearance_m_ + p.radius_m) return false;
      if (clearance_.Distance(c3, p.radius_m) < p.radius_m) return false;
      for (const Probe& q : taken_) {
        if ((q.center - c3).norm() < q.radius_m + p.radius_m) return false;
      }
      placed.push_back({c3, p.radius_m});
    }
    if (!Visible(seen_from, Eigen::Vector3d(xy.x(), xy.y(), z + 1.0))) return false;
    taken_.insert(taken_.end(), placed.begin(), placed.end());
    AppendPlaced(mesh, item.mesh, yaw, Eigen::Vector3d(xy.x(), xy.y(), z));
    return true;
  }

 private:
  // Nothing of the static mesh between the route and the item: it stands in the route's open space, not
  // behind a wall or inside a building.
  bool Visible(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
    const double length = (to - from).norm();
    for (double s = 0.5; s < length - 1.0; s += 0.75) {
      if (clearance_.Distance(from + (to - from) * (s / length), 0.15) < 0.15) return false;
    }
    return true;
  }

  const HeightFunction& ground_z_;
  TriangleMesh obstacles_;
  MeshClearance clearance_;
  RouteXy route_;
  double route_clearance_m_;
  std::vector<Probe> taken_;
};

std::string LabelAt(const std::vector<RouteSegment>& segments, double s_m) {
  for (const RouteSegment& seg : segments) {
    if (s_m >= seg.start_m && s_m <= seg.end_m) return seg.label;
  }
  return "";
}

}  // namespace

void ScatterClutter(World& world, const WorldParams& params, const HeightFunction& ground_z, Rng& rng) {
  if (params.clutter_density <= 0.0 || world.route.size() < 2) return;
  Scatterer scatterer(world, params, ground_z);
  const double clearance = params.vehicle_mode ? kClearanceVehicleM : kClearanceWalkM;
  const double exponent = params.clutter_level >= 2 ? kDenseLateralExponent : kLateralExponent;
  const double step =
      kStepM / params.clutter_density * (params.clutter_level >= 2 ? kDenseStepFactor : 1.0);
  double s = 0.0, next = 0.5 * step;
  for (std::size_t i = 1; i < world.route.size(); ++i) {
    const Eigen::Vector3d a = world.route[i - 1].position_world, b = world.route[i].position_world;
    const double seg = (b - a).head<2>().norm();
    s += seg;
    if (seg < 1e-6 || s < next) continue;
    next = s + step;
    if (!IsOutdoor(LabelAt(world.segments, s), params.vehicle_mode)) continue;
    const Eigen::Vector2d dir = (b - a).head<2>() / seg, left(-dir.y(), dir.x());
    for (const double side : {1.0, -1.0}) {
      const Kind kind = DrawKind(params.clutter_level, params.vehicle_mode, rng);
      const Item item = MakeItem(kind, params, clearance, rng);
      // Denser near the route, as verges are, and where a sensor sees most of it.
      const double lateral =
          item.lateral_min_m + std::pow(rng.Uniform(), exponent) * (item.lateral_max_m - item.lateral_min_m);
      const double yaw = item.along_route ? std::atan2(dir.y(), dir.x()) : rng.Uniform(-M_PI, M_PI);
      const Eigen::Vector2d xy = b.head<2>() + side * lateral * left;
      scatterer.TryPlace(item, xy, yaw, b + Eigen::Vector3d(0, 0, 1.2), world.mesh);
    }
  }
}

}  // namespace pgff::sim::internal
