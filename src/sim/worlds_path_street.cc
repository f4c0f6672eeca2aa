// Street scenery along a given path: buildings set back from the road, street trees, lamp poles, parked
// cars or benches, each oriented along the path and kept clear of all of it.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"
#include "worlds_path_internal.h"

namespace pgff::sim::internal {

void AppendTransformed(TriangleMesh& mesh, const TriangleMesh& part, double yaw_rad,
                       const Eigen::Vector3d& offset) {
  const std::size_t first = mesh.vertices.size();
  mesh.Append(part);
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(static_cast<float>(yaw_rad), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const Eigen::Vector3f o = offset.cast<float>();
  for (std::size_t i = first; i < mesh.vertices.size(); ++i) mesh.vertices[i] = R * mesh.vertices[i] + o;
}

PathPlacer::PathPlacer(TriangleMesh& mesh, const HeightGrid& ground, const PathIndex& path,
                       double clearance_m)
    : mesh_(mesh), ground_(ground), path_(path), clearance_m_(clearance_m) {}

bool PathPlacer::Fits(const OrientedRect& f, Layer layer, double gap_m, double clearance_m) const {
  const Footprint bounds = f.Bounds();
  for (const Occupied& o : occupied_) {
    if (!bounds.Overlaps(o.bounds, gap_m)) continue;
    const bool passes_over = (layer == Layer::kCanopy) != (o.layer == Layer::kCanopy) &&
                             layer != Layer::kSolid && o.layer != Layer::kSolid;
    const bool both_crowns = layer == Layer::kCanopy && o.layer == Layer::kCanopy;
    if (!passes_over && !both_crowns && f.Overlaps(o.footprint, gap_m)) return false;
  }
  return path_.DistanceTo(f, clearance_m) >= clearance_m;
}

void PathPlacer::Append(const TriangleMesh& part, const OrientedRect& f) {
  AppendTransformed(mesh_, part, f.YawRad(),
                    Eigen::Vector3d(f.center.x(), f.center.y(), ground_.HeightAt(f.center)));
}

std::pair<double, double> PathPlacer::GroundRange(const OrientedRect& f) const {
  // The ground is piecewise linear on cells of a metre or two: a lattice of 1 m finds its range closely.
  const int nu = 1 + static_cast<int>(std::ceil(2.0 * f.half.x())),
            nv = 1 + static_cast<int>(std::ceil(2.0 * f.half.y()));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const Eigen::Vector2d xy = f.center + f.axis * f.half.x() * (2.0 * i / nu - 1.0) +
                                 f.Across() * f.half.y() * (2.0 * j / nv - 1.0);
      lo = std::min(lo, ground_.HeightAt(xy));
      hi = std::max(hi, ground_.HeightAt(xy));
    }
  }
  return {lo, hi};
}

bool PathPlacer::AddTree(const Eigen::Vector2d& xy, Rng& rng) {
  double crown_radius = 0.0;
  const TriangleMesh tree = MakeTree(rng, &crown_radius);
  const OrientedRect trunk{xy, Eigen::Vector2d::UnitX(), Eigen::Vector2d(0.5, 0.5)};
  const OrientedRect crown{xy, Eigen::Vector2d::UnitX(), Eigen::Vector2d::Constant(crown_radius)};
  if (!Fits(trunk, Layer::kGround, 0.3, clearance_m_) || !Fits(crown, Layer::kCanopy, 0.3, clearance_m_))
    return false;
  Append(tree, trunk);
  Occupy(trunk, Layer::kGround);
  Occupy(crown, Layer::kCanopy);
  return true;
}

bool PathPlacer::AddPole(const Eigen::Vector2d& xy, const Eigen::Vector2d& arm_dir, Rng& rng) {
  const TriangleMesh pole = MakePole(rng, arm_dir);
  const Eigen::Vector2d arm = arm_dir.normalized();
  const OrientedRect f{xy + 0.7 * arm, arm, Eigen::Vector2d(0.8, 0.3)};
  if (!Fits(f, Layer::kGround, 0.3, clearance_m_)) return false;
  Append(pole, {xy, Eigen::Vector2d::UnitX(), Eigen::Vector2d::Zero()});
  Occupy(f, Layer::kGround);
  return true;
}

bool PathPlacer::AddCar(const Eigen::Vector2d& xy, const Eigen::Vector2d& heading, Rng& rng) {
  Eigen::Vector2d half;
  const TriangleMesh car = MakeCar(rng, 0.0, &half);
  const OrientedRect f{xy, heading.normalized(), half};
  if (!Fits(f, Layer::kGround, 0.3, clearance_m_)) return false;
  Append(car, f);
  Occupy(f, Layer::kGround);
  return true;
}

bool PathPlacer::AddBench(const Eigen::Vector2d& xy, const Eigen::Vector2d& along) {
  const OrientedRect f{xy, along.normalized(), Eigen::Vector2d(0.9, 0.22)};
  if (!Fits(f, Layer::kGround, 0.3, clearance_m_)) return false;
  Append(MakeBench(0.0), f);
  Occupy(f, Layer::kGround);
  return true;
}

bool PathPlacer::AddBuilding(const OrientedRect& f, double height_m, const BuildingStyle& style,
                             double clearance_m) {
  if (!Fits(f, Layer::kSolid, 0.5, clearance_m)) return false;
  const auto [ground_lo, ground_hi] = GroundRange(f);
  TriangleMesh building;
  sim::internal::AddBuilding(building, Footprint::Around(Eigen::Vector2d::Zero(), f.half.x(), f.half.y()),
                             ground_lo - 0.3, ground_hi, ground_hi + height_m, style);
  AppendTransformed(mesh_, building, f.YawRad(), Eigen::Vector3d(f.center.x(), f.center.y(), 0.0));
  Occupy(f, Layer::kSolid);
  return true;
}

StreetLayout DrawStreetLayout(const WorldParams& params, Rng& rng) {
  StreetLayout s;
  s.vehicle = params.vehicle_mode;
  if (s.vehicle) {  // two lanes and a parking lane or two: 10-13 m of asphalt
    s.road_half_m = rng.Uniform(5.0, 6.5);
    s.sidewalk_m = rng.Uniform(2.5, 4.0);
    s.clearance_m = 2.5;  // half a car's width and 1.6 m more
  } else {                // a paved footpath through lawns
    s.road_half_m = rng.Uniform(1.2, 2.0);
    s.clearance_m = 1.5;
  }
  return s;
}

namespace {

// What repeats along a street; drawn once for a campus (every block alike), per building otherwise.
struct StreetTemplate {
  double frontage_m = 20.0, depth_m = 14.0, gap_m = 4.0, setback_m = 3.0;
  int storeys = 3;
  BuildingStyle style;
  double tree_spacing_m = 10.0, pole_spacing_m = 30.0;
};

StreetTemplate DrawTemplate(bool vehicle, Rng& rng) {
  StreetTemplate t;
  t.frontage_m = vehicle ? rng.Uniform(14.0, 30.0) : rng.Uniform(10.0, 24.0);  // walkers' paths wind more
  t.depth_m = vehicle ? rng.Uniform(10.0, 20.0) : rng.Uniform(8.0, 16.0);
  t.gap_m = rng.Uniform(2.0, 8.0);
  t.setback_m = rng.Uniform(1.0, 6.0);
  t.storeys = 2 + static_cast<int>(rng.UniformIndex(5));
  t.style = DrawBuildingStyle(rng);
  t.tree_spacing_m = rng.Uniform(8.0, 14.0);
  t.pole_spacing_m = rng.Uniform(25.0, 40.0);
  return t;
}

class StreetSide {
 public:
  StreetSide(const PathIndex& path, const std::vector<RouteSegment>& segments, const StreetLayout& street,
             double side, PathPlacer& placer)
      : path_(path), segments_(segments), street_(street), side_(side), placer_(placer) {}

  bool Open(double s_m) const { return LabelAt(segments_, s_m) == "open"; }
  // A point `lateral_m` to this side of the path at along-route distance s_m.
  Eigen::Vector2d At(double s_m, double lateral_m) const {
    const PathSample& p = path_.AtS(s_m);
    return p.xy + side_ * lateral_m * p.Left();
  }
  Eigen::Vector2d Dir(double s_m) const { return path_.AtS(s_m).dir; }

  void Buildings(const StreetTemplate* same, Rng& rng) {
    const double end = path_.EndS();
    for (double s = path_.StartS() + rng.Uniform(0.0, 10.0); s < end;) {
      const StreetTemplate t = same != nullptr ? *same : DrawTemplate(street_.vehicle, rng);
      const bool empty_lot = same == nullptr && rng.Uniform() < 0.12;
      if (Open(s) && Open(s + 0.5 * t.frontage_m) && Open(s + t.frontage_m)) {
        if (empty_lot) {
          for (int k = 0; k < 3; ++k) {
            placer_.AddTree(
                At(s + rng.Uniform(0.0, t.frontage_m), street_.BuildingLineM() + rng.Uniform(3.0, 15.0)),
                rng);
          }
        } else if (!Building(s, t, t.frontage_m) && same == nullptr) {
          Building(s, t, 0.6 * t.frontage_m);  // a narrower one may fit where the path curves
        }
      }
      s += t.frontage_m + t.gap_m;
    }
  }

  void Furniture(const StreetTemplate* same, Rng& rng) {
    const double start = path_.StartS(), end = path_.EndS();
    const StreetTemplate t = same != nullptr ? *same : DrawTemplate(street_.vehicle, rng);
    const double curb = street_.road_half_m;
    const double tree_lateral = curb + (street_.vehicle ? 1.2 : 1.5);
    for (double s = start + rng.Uniform(0.0, t.tree_spacing_m); s < end; s += t.tree_spacing_m) {
      const double jitter = same != nullptr ? 0.0 : rng.Uniform(-0.8, 0.8);
      if (same == nullptr && rng.Uniform() < 0.25) continue;  // gaps where a tree is missing
      if (Open(s)) placer_.AddTree(At(s + jitter, tree_lateral), rng);
    }
    for (double s = start + rng.Uniform(0.0, t.pole_spacing_m); s < end; s += t.pole_spacing_m) {
      const PathSample& p = path_.AtS(s);
      if (Open(s)) placer_.AddPole(At(s, curb + 0.5), -side_ * p.Left(), rng);
    }
    if (same != nullptr) return;
    if (street_.vehicle) {
      // Parked in the curb lane, mostly facing the traffic of their side (right-hand traffic).
      for (double s = start + rng.Uniform(0.0, 6.0); s < end; s += 6.0) {
        if (rng.Uniform() >= 0.3 || !Open(s)) continue;
        const double facing = (side_ < 0.0) == (rng.Uniform() < 0.85) ? 1.0 : -1.0;
        const double yaw = rng.Uniform(-0.04, 0.04);
        const Eigen::Vector2d d = Eigen::Rotation2Dd(yaw) * (facing * Dir(s));
        placer_.AddCar(At(s, curb - 1.1), d, rng);
      }
    } else {
      for (double s = start + rng.Uniform(5.0, 25.0); s < end; s += rng.Uniform(15.0, 30.0)) {
        if (Open(s) && rng.Uniform() < 0.5) placer_.AddBench(At(s, curb + 0.8), Dir(s));
      }
    }
  }

 private:
  bool Building(double s, const StreetTemplate& t, double frontage_m) {
    const Eigen::Vector2d chord = path_.AtS(s + frontage_m).xy - path_.AtS(s).xy;
    const Eigen::Vector2d along = chord.norm() > 1.0 ? chord.normalized() : Dir(s + 0.5 * frontage_m);
    const Eigen::Vector2d left(-along.y(), along.x());
    const double lateral = street_.BuildingLineM() + t.setback_m + 0.5 * t.depth_m;
    const OrientedRect f{path_.AtS(s + 0.5 * frontage_m).xy + side_ * lateral * left, along,
                         Eigen::Vector2d(0.5 * frontage_m, 0.5 * t.depth_m)};
    const double clearance = std::max(street_.BuildingLineM(), street_.clearance_m);
    return placer_.AddBuilding(f, t.storeys * t.style.storey_m, t.style, clearance);
  }

  const PathIndex& path_;
  const std::vector<RouteSegment>& segments_;
  const StreetLayout& street_;
  double side_;
  PathPlacer& placer_;
};

void AddLandmarksAlongPath(const PathIndex& path, const std::vector<RouteSegment>& segments,
                           const StreetLayout& street, int count, PathPlacer& placer, Rng& rng) {
  std::vector<int> kinds = {0, 1, 2, 3};
  for (int k = 0; k < count; ++k) {
    std::swap(kinds[k], kinds[k + rng.UniformIndex(kinds.size() - k)]);
    double half = 0.0;
    const TriangleMesh landmark = MakeLandmark(kinds[k], rng, &half);
    for (int attempt = 0; attempt < 40; ++attempt) {
      // On the route itself (not its extensions), where the platform passes them.
      const double s = rng.Uniform(0.0, segments.back().end_m), side = rng.Uniform() < 0.5 ? 1.0 : -1.0;
      if (LabelAt(segments, s) != "open") continue;
      const PathSample& p = path.AtS(s);
      const double lateral = street.BuildingLineM() + 1.0 + half;
      const OrientedRect f{p.xy + side * lateral * p.Left(), p.dir, Eigen::Vector2d::Constant(half)};
      if (!placer.Fits(f, PathPlacer::Layer::kSolid, 0.5, street.clearance_m)) continue;
      placer.Append(landmark, f);
      placer.Occupy(f, PathPlacer::Layer::kSolid);
      break;
    }
  }
}

}  // namespace

void FurnishPathStreet(const PathIndex& path, const std::vector<RouteSegment>& segments,
                       const StreetLayout& street, bool identical, int num_landmarks, PathPlacer& placer,
                       Rng& rng) {
  const StreetTemplate same = DrawTemplate(street.vehicle, rng);
  const StreetTemplate* shared = identical ? &same : nullptr;
  // Landmarks and buildings first: street trees fit around buildings, not buildings around tree crowns.
  if (identical) AddLandmarksAlongPath(path, segments, street, num_landmarks, placer, rng);
  for (double side : {-1.0, 1.0}) StreetSide(path, segments, street, side, placer).Buildings(shared, rng);
  for (double side : {-1.0, 1.0}) StreetSide(path, segments, street, side, placer).Furniture(shared, rng);
}

}  // namespace pgff::sim::internal
