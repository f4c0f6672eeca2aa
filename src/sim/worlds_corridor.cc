// Corridors: layout (legs, turns, the degenerate stretch), geometry (walls with door recesses, pillars,
// floor, ceiling) and the corridor world itself.
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

constexpr double kMinFeaturedLegM = 15.0;
constexpr double kMaxFeaturedLegM = 35.0;
constexpr double kPillarMinWidthM = 3.0;  // narrower corridors get doors only, keeping ~1.25 m clearance

const Eigen::Vector2d kHeadings[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};

Footprint SegmentBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {a.cwiseMin(b), a.cwiseMax(b)};
}

void DrawFeatures(CorridorLayout& c, Rng& rng) {
  c.door_width_m = rng.Uniform(0.9, 1.2);
  c.door_height_m = std::min(rng.Uniform(2.0, 2.25), c.height_m - 0.4);
  c.door_depth_m = rng.Uniform(0.12, 0.3);
  c.door_spacing_m = rng.Uniform(4.5, 9.0);
  c.doors_staggered = rng.Uniform() < 0.5;
  c.door_material = rng.Uniform() < 0.6 ? kMatWood : kMatMetal;
  c.pillar_width_m = rng.Uniform(0.35, 0.6);
  c.pillar_depth_m = rng.Uniform(0.15, 0.3);
  c.pillar_spacing_m = rng.Uniform(3.5, 6.5);
}

// Leg lengths with the degenerate (plain) leg at an interior index, so it has a turn at both ends.
std::vector<double> DrawLegLengths(const WorldParams& params, const CorridorRequest& request,
                                   double half_width_m, Rng& rng, std::size_t* degenerate_leg) {
  // The labelled stretch excludes the rounding arcs (one half width at each end) and a metre of slack.
  const double degenerate = params.degenerate_length_m * rng.Uniform(1.0, 1.2) + 2.0 * half_width_m + 1.0;
  std::vector<double> lengths;
  double total = degenerate;
  // Each rounded 90-degree turn (radius = half width) is (2 - pi / 2) r shorter than its two straight halves.
  const auto route_length = [&] { return total - 0.43 * half_width_m * static_cast<double>(lengths.size()); };
  while (route_length() < request.min_centerline_m || lengths.size() < 2 ||
         (request.monotone_x && lengths.size() % 2 != 0)) {
    lengths.push_back(rng.Uniform(kMinFeaturedLegM, kMaxFeaturedLegM));
    total += lengths.back();
  }
  *degenerate_leg = 1 + rng.UniformIndex(lengths.size() - 1);
  lengths.insert(lengths.begin() + static_cast<std::ptrdiff_t>(*degenerate_leg), degenerate);
  return lengths;
}

// One attempt at turning the legs into a self-avoiding axis-aligned polyline; empty when it runs into itself.
std::vector<Eigen::Vector2d> TryLayOut(const std::vector<double>& lengths, bool monotone_x,
                                       double clearance_m, Rng& rng) {
  std::vector<Eigen::Vector2d> pts = {Eigen::Vector2d::Zero()};
  int heading = 0;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    std::vector<int> options = {heading};
    if (i > 0) {
      const int turn = rng.Uniform() < 0.5 ? 1 : 3;
      options = monotone_x ? std::vector<int>{heading == 0 ? turn : 0}
                           : std::vector<int>{(heading + turn) % 4, (heading + turn + 2) % 4};
    }
    bool placed = false;
    for (int h : options) {
      const Eigen::Vector2d end = pts.back() + kHeadings[h] * lengths[i];
      const Footprint box = SegmentBox(pts.back(), end).Grown(clearance_m);
      bool free = true;
      for (std::size_t j = 0; j + 1 < i; ++j)
        free = free && !box.Overlaps(SegmentBox(pts[j], pts[j + 1]), 0.0);
      if (!free) continue;
      pts.push_back(end);
      heading = h;
      placed = true;
      break;
    }
    if (!placed) return {};
  }
  return pts;
}

}  // namespace

Eigen::Vector2d CorridorLayout::LegDir(std::size_t leg) const {
  return (centerline_xy[leg + 1] - centerline_xy[leg]).normalized();
}

double CorridorLayout::LegLength(std::size_t leg) const {
  return (centerline_xy[leg + 1] - centerline_xy[leg]).norm();
}

CorridorLayout MakeCorridorLayout(const WorldParams& params, const CorridorRequest& request, Rng& rng) {
  CorridorLayout c;
  c.width_m = rng.Uniform(params.corridor_width_min_m, params.corridor_width_max_m);
  c.height_m = rng.Uniform(params.corridor_height_m - 0.2, params.corridor_height_m + 0.3);
  DrawFeatures(c, rng);
  std::size_t degenerate = 0;
  const std::vector<double> lengths = DrawLegLengths(params, request, c.HalfWidth(), rng, &degenerate);
  // Walls of non-adjacent legs stay at least 1.5 m apart. Free turns can coil into themselves on long
  // corridors; the monotone layout (which still has L, S and U shapes) never does, so it is the fallback.
  for (int attempt = 0; attempt < 100 && c.centerline_xy.empty(); ++attempt) {
    c.centerline_xy = TryLayOut(lengths, request.monotone_x, c.width_m + 1.5, rng);
  }
  if (c.centerline_xy.empty()) c.centerline_xy = TryLayOut(lengths, true, c.width_m + 1.5, rng);
  PGFF_CHECK(!c.centerline_xy.empty(), "monotone corridor layout of {} legs overlaps itself", lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    CorridorLegStyle style;
    if (i != degenerate) {
      const int kind = c.width_m >= kPillarMinWidthM ? static_cast<int>(rng.UniformIndex(3)) : 0;
      style.doors = kind != 1;
      style.pillars = kind != 0;
    }
    c.legs.push_back(style);
    c.leg_phase_m.push_back(rng.Uniform(0.0, style.doors ? c.door_spacing_m : c.pillar_spacing_m));
  }
  return c;
}

namespace {

struct LegFrame {
  Eigen::Vector2d start, dir, left;
  Eigen::Vector2d At(double along_m, double left_m) const { return start + dir * along_m + left * left_m; }
};

// Mitred offset of corner k by `offset_m` to the left: adjacent legs' walls meet exactly.
Eigen::Vector2d OffsetCorner(const CorridorLayout& c, std::size_t k, double offset_m) {
  const std::size_t n = c.legs.size();
  const auto left = [&](std::size_t leg) {
    const Eigen::Vector2d d = c.LegDir(leg);
    return Eigen::Vector2d(-d.y(), d.x());
  };
  if (k == 0) return c.centerline_xy[0] + offset_m * left(0);
  if (k == n) return c.centerline_xy[n] + offset_m * left(n - 1);
  const Eigen::Vector2d a = left(k - 1), b = left(k);
  return c.centerline_xy[k] + offset_m * (a + b) / (1.0 + a.dot(b));
}

struct LegFeatures {
  std::vector<double> doors[2];  // along the centre line; [0] right side, [1] left side
  std::vector<double> pillars[2];
};

LegFeatures PlaceFeatures(const CorridorLayout& c, std::size_t leg, bool closed_ends) {
  const std::size_t n = c.legs.size();
  const double h = c.HalfWidth(), length = c.LegLength(leg);
  const double end_gap = closed_ends ? 0.8 : 1.0;
  const double lo = (leg == 0 ? end_gap : h + 0.6), hi = length - (leg + 1 == n ? end_gap : h + 0.6);
  const CorridorLegStyle& style = c.legs[leg];
  LegFeatures f;
  const double dw = 0.5 * c.door_width_m, pw = 0.5 * c.pillar_width_m;
  if (style.doors) {
    for (double u = lo + dw + c.leg_phase_m[leg]; u + dw <= hi; u += c.door_spacing_m) {
      f.doors[0].push_back(u);
      const double other = c.doors_staggered ? u + 0.5 * c.door_spacing_m : u;
      if (other + dw <= hi) f.doors[1].push_back(other);
    }
  }
  if (!style.pillars) return f;
  const double spacing = style.doors ? c.door_spacing_m : c.pillar_spacing_m;
  const double first =
      style.doors ? lo + dw + c.leg_phase_m[leg] + 0.5 * spacing : lo + pw + c.leg_phase_m[leg];
  for (double u = first; u + pw <= hi; u += spacing) {
    if (u - pw < lo) continue;
    for (int side = 0; side < 2; ++side) {
      bool clear = true;
      for (double d : f.doors[side]) clear = clear && std::abs(d - u) > dw + pw + 0.15;
      if (clear) f.pillars[side].push_back(u);
    }
  }
  return f;
}

void AddLegGeometry(const CorridorLayout& c, std::size_t leg, bool closed_ends, TriangleMesh& mesh) {
  const double h = c.HalfWidth(), H = c.height_m;
  const Eigen::Vector2d L0 = OffsetCorner(c, leg, h), L1 = OffsetCorner(c, leg + 1, h);
  const Eigen::Vector2d R0 = OffsetCorner(c, leg, -h), R1 = OffsetCorner(c, leg + 1, -h);
  const auto at = [](const Eigen::Vector2d& xy, double z) { return Eigen::Vector3d(xy.x(), xy.y(), z); };
  AddQuad(mesh, at(R0, 0), at(R1, 0), at(L1, 0), at(L0, 0), kMatFloorTile);
  AddQuad(mesh, at(L0, H), at(L1, H), at(R1, H), at(R0, H), kMatCeilingTile);

  const LegFrame frame{c.centerline_xy[leg], c.LegDir(leg),
                       Eigen::Vector2d(-c.LegDir(leg).y(), c.LegDir(leg).x())};
  const LegFeatures f = PlaceFeatures(c, leg, closed_ends);
  // Walls face the centre line: the right wall runs with the leg, the left one against it.
  const double right_start = (R0 - frame.start).dot(frame.dir),
               left_start = (L1 - frame.start).dot(frame.dir);
  std::vector<WallOpening> right, left;
  for (double u : f.doors[0])
    right.push_back({u - right_start, c.door_width_m, 0.0, c.door_height_m, c.door_depth_m, c.door_material});
  for (double u : f.doors[1])
    left.push_back({left_start - u, c.door_width_m, 0.0, c.door_height_m, c.door_depth_m, c.door_material});
  AddWall(mesh, R0, R1, 0.0, H, kMatPlaster, right);
  AddWall(mesh, L1, L0, 0.0, H, kMatPlaster, left);
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? -1.0 : 1.0;
    for (double u : f.pillars[side]) {
      const Eigen::Vector2d a = frame.At(u - 0.5 * c.pillar_width_m, s * (h - c.pillar_depth_m));
      const Eigen::Vector2d b = frame.At(u + 0.5 * c.pillar_width_m, s * (h + 0.05));
      AddBox(mesh, at(a.cwiseMin(b), -0.01), at(a.cwiseMax(b), H + 0.01), kMatConcrete);
    }
  }
}

}  // namespace

void AddCorridorGeometry(const CorridorLayout& layout, bool closed_ends, TriangleMesh& mesh) {
  const std::size_t n = layout.legs.size();
  for (std::size_t leg = 0; leg < n; ++leg) {
    PGFF_CHECK(std::abs(layout.LegDir(leg).x()) > 0.999 || std::abs(layout.LegDir(leg).y()) > 0.999,
               "corridor legs must be axis-aligned");
    AddLegGeometry(layout, leg, closed_ends, mesh);
  }
  if (!closed_ends) return;
  const double h = layout.HalfWidth();
  AddWall(mesh, OffsetCorner(layout, 0, h), OffsetCorner(layout, 0, -h), 0.0, layout.height_m, kMatPlaster);
  AddWall(mesh, OffsetCorner(layout, n, -h), OffsetCorner(layout, n, h), 0.0, layout.height_m, kMatPlaster);
}

void AppendCorridorRoute(const CorridorLayout& layout, double speed_mps, double end_inset_m,
                         RoutePlan& plan) {
  const std::size_t n = layout.legs.size();
  const auto label = [&](std::size_t leg) { return layout.legs[leg].Plain() ? "degenerate" : "corridor"; };
  // A turn rounded with the half width keeps the half width as clearance to the inner wall corner.
  for (std::size_t k = 1; k < n; ++k) {
    plan.LineTo(layout.centerline_xy[k], speed_mps, label(k - 1), layout.HalfWidth(), "corridor");
  }
  plan.LineTo(layout.centerline_xy[n] - layout.LegDir(n - 1) * end_inset_m, speed_mps, label(n - 1));
}

}  // namespace pgff::sim::internal

namespace pgff::sim {

World BuildCorridorWorld(const WorldParams& params, Rng& rng) {
  internal::WorldStreams streams(rng, "corridor");
  const double length_m =
      params.route_length_m > 0.0 ? params.route_length_m : DefaultRouteLength("corridor");
  constexpr double kEndInsetM = 2.0;  // route ends this far from the end walls
  internal::CorridorRequest request;
  request.min_centerline_m = length_m + 2.0 * kEndInsetM + 1.0;
  const internal::CorridorLayout layout = internal::MakeCorridorLayout(params, request, streams.layout);

  World world;
  world.name = "corridor";
  internal::AddCorridorGeometry(layout, true, world.mesh);
  internal::RoutePlan plan(layout.centerline_xy[0] + layout.LegDir(0) * kEndInsetM);
  internal::AppendCorridorRoute(layout, params.walking_speed_mps, kEndInsetM, plan);
  const HeightFunction floor_z = [](const Eigen::Vector2d&) { return 0.0; };
  internal::SampledRoute route =
      internal::FinishRoute(plan, params, params.walking_speed_mps, streams.stops, floor_z);
  world.route = std::move(route.waypoints);
  world.segments = std::move(route.segments);
  PGFF_CHECK(RouteLength(world.route) >= length_m, "corridor route {:.1f} m shorter than {:.1f} m",
             RouteLength(world.route), length_m);
  internal::FinishWorld(world, params, floor_z, streams);
  return world;
}

}  // namespace pgff::sim
