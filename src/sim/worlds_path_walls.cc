// Corridor walls along a given path: offset curves of the path at the corridor's half width, cut where
// another pass of the path comes too close (so crossings open up) and where the inside of a sharp turn folds,
// simplified into straight runs that carry door recesses and pillars (indoors) or facades (urban canyon).
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "pgff/common/error.h"
#include "worlds_path_internal.h"

namespace pgff::sim::internal {

PathCorridorStyle DrawPathCorridorStyle(const WorldParams& params, Rng& rng) {
  PathCorridorStyle c;
  c.vehicle = params.vehicle_mode;
  if (c.vehicle) {
    c.half_width_m = rng.Uniform(7.0, 10.0);  // facade to facade 14-20 m: lanes, parking, sidewalks
  } else {
    c.half_width_m = 0.5 * rng.Uniform(params.corridor_width_min_m, params.corridor_width_max_m);
  }
  c.height_m = rng.Uniform(params.corridor_height_m - 0.2, params.corridor_height_m + 0.3);
  c.door_width_m = rng.Uniform(0.9, 1.2);
  c.door_height_m = std::min(rng.Uniform(2.0, 2.25), c.height_m - 0.4);
  c.door_depth_m = rng.Uniform(0.12, 0.3);
  c.door_spacing_m = rng.Uniform(4.5, 9.0);
  c.doors_staggered = rng.Uniform() < 0.5;
  c.door_material = rng.Uniform() < 0.6 ? kMatWood : kMatMetal;
  c.pillars = 2.0 * c.half_width_m >= 3.0 && rng.Uniform() < 0.5;  // narrower corridors keep their clearance
  c.pillar_width_m = rng.Uniform(0.35, 0.6);
  c.pillar_depth_m = rng.Uniform(0.15, 0.3);
  c.phase_m = rng.Uniform(0.0, c.door_spacing_m);
  return c;
}

namespace {

constexpr double kWallToleranceM = 0.15;  // walls may come this much closer to the path than the half width

// A straight piece of wall in the direction of travel (a before b) and the path distances it lines.
struct WallRun {
  Eigen::Vector2d a, b;
  double s_a = 0.0, s_b = 0.0;
  double Length() const { return (b - a).norm(); }
  Eigen::Vector2d Dir() const { return (b - a) / Length(); }
  Eigen::Vector2d At(double u_m) const { return a + Dir() * u_m; }
  double SAt(double u_m) const { return s_a + (s_b - s_a) * u_m / Length(); }
};

// Douglas-Peucker: the chain's points that keep every dropped point within tol_m of the runs.
void Simplify(const std::vector<WallRun>& chain, std::size_t first, std::size_t last, double tol_m,
              std::vector<WallRun>& out) {
  // The chain's points: chain[i].a for i < size, chain.back().b for i = size; piece i joins points i, i + 1.
  const auto point = [&](std::size_t i) { return i < chain.size() ? chain[i].a : chain.back().b; };
  const auto s_of = [&](std::size_t i) { return i < chain.size() ? chain[i].s_a : chain.back().s_b; };
  const Eigen::Vector2d a = point(first), b = point(last);
  const Eigen::Vector2d ab = b - a;
  double worst = 0.0;
  std::size_t worst_i = first;
  for (std::size_t i = first + 1; i < last; ++i) {
    const double t = std::clamp((point(i) - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d = (a + t * ab - point(i)).norm();
    if (d > worst) {
      worst = d;
      worst_i = i;
    }
  }
  if (worst <= tol_m) {
    out.push_back({a, b, s_of(first), s_of(last)});
    return;
  }
  Simplify(chain, first, worst_i, tol_m, out);
  Simplify(chain, worst_i, last, tol_m, out);
}

class WallBuilder {
 public:
  WallBuilder(const PathIndex& path, const std::vector<RouteSegment>& segments,
              const PathCorridorStyle& style)
      : path_(path), segments_(segments), style_(style) {}

  // Runs of wall on one side (+1 left, -1 right of travel), grouped into continuous chains.
  std::vector<std::vector<WallRun>> Chains(double side) {
    const auto& samples = path_.Samples();
    const double h = style_.half_width_m;
    const std::size_t step = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround((style_.vehicle ? 1.0 : 0.5) / path_.StepM())));
    std::vector<std::vector<WallRun>> raw(1);
    for (std::size_t j = 0; j + step < samples.size(); j += step) {
      const PathSample &p = samples[j], &q = samples[j + step];
      const WallRun piece{p.xy + side * h * p.Left(), q.xy + side * h * q.Left(), p.s_m, q.s_m};
      const bool keep = IsCorridorLabel(LabelAt(segments_, p.s_m)) &&
                        IsCorridorLabel(LabelAt(segments_, q.s_m)) && piece.Length() > 0.05 &&
                        (piece.b - piece.a).dot(p.dir) > 0.2 * piece.Length() && Clear(piece);
      if (!keep) {
        if (!raw.back().empty()) raw.emplace_back();
        continue;
      }
      raw.back().push_back(piece);
      Remember(piece);
    }
    if (raw.back().empty()) raw.pop_back();
    std::vector<std::vector<WallRun>> chains;
    for (std::vector<WallRun>& chain : raw) {
      if (!chains.empty() && JoinAtCorner(chains.back(), chain)) continue;
      chains.push_back(std::move(chain));
    }
    for (std::vector<WallRun>& chain : chains) {
      std::vector<WallRun> runs;
      Simplify(chain, 0, chain.size(), style_.vehicle ? 0.05 : 0.02, runs);
      chain = std::move(runs);
    }
    return chains;
  }

 private:
  static constexpr double kCellM = 2.0;

  bool Clear(const WallRun& piece) const {
    const double h = style_.half_width_m;
    return path_.DistanceToSegment(piece.a, piece.b, h) >= h - kWallToleranceM && !Repeats(piece);
  }

  // Direction of the chain over its last (or first) metre.
  static Eigen::Vector2d EndDir(const std::vector<WallRun>& chain, bool at_end) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    double length = 0.0;
    for (std::size_t k = 0; k < chain.size() && length < 1.0; ++k) {
      const WallRun& piece = at_end ? chain[chain.size() - 1 - k] : chain[k];
      d += piece.b - piece.a;
      length += piece.Length();
    }
    return d.normalized();
  }

  // Where a turn cut the wall, continues both straight walls to where they meet (the square outer corner of a
  // real corridor) if that keeps the clearance; appends `next` to `chain` and returns true then. Gaps between
  // parallel walls (crossings) and on the inside of tight turns (the corner would be on the path) stay open.
  bool JoinAtCorner(std::vector<WallRun>& chain, const std::vector<WallRun>& next) {
    const double reach = 2.0 * style_.half_width_m + 2.0;
    if (next.front().s_a - chain.back().s_b > 2.0 * reach) return false;
    const Eigen::Vector2d a = chain.back().b, b = next.front().a;
    const Eigen::Vector2d da = EndDir(chain, true), db = EndDir(next, false);
    Eigen::Matrix2d m;
    m << da, db;
    if (std::abs(m.determinant()) < std::sin(20.0 * M_PI / 180.0)) return false;
    const Eigen::Vector2d tu = m.colPivHouseholderQr().solve(b - a);  // a + t da = b - u db
    if (tu.x() < 0.0 || tu.y() < 0.0 || tu.x() > reach || tu.y() > reach) return false;
    const Eigen::Vector2d corner = a + tu.x() * da;
    const double s_corner =
        chain.back().s_b + (next.front().s_a - chain.back().s_b) * tu.x() / (tu.x() + tu.y() + 1e-9);
    const WallRun first{a, corner, chain.back().s_b, s_corner}, second{corner, b, s_corner, next.front().s_a};
    for (const WallRun& piece : {first, second}) {
      if (piece.Length() > 0.05 && !Clear(piece)) return false;
    }
    for (const WallRun& piece : {first, second}) {
      if (piece.Length() <= 0.05) continue;
      chain.push_back(piece);
      Remember(piece);
    }
    chain.insert(chain.end(), next.begin(), next.end());
    return true;
  }

  std::pair<long, long> Cell(const Eigen::Vector2d& xy) const {
    return {static_cast<long>(std::floor(xy.x() / kCellM)), static_cast<long>(std::floor(xy.y() / kCellM))};
  }

  // An earlier pass of the path (not this stretch of it) already has a wall here, along the same line.
  bool Repeats(const WallRun& piece) const {
    const Eigen::Vector2d m = 0.5 * (piece.a + piece.b);
    const auto [ci, cj] = Cell(m);
    const double min_gap_s = std::max(10.0, 4.0 * style_.half_width_m);
    for (long i = ci - 1; i <= ci + 1; ++i) {
      for (long j = cj - 1; j <= cj + 1; ++j) {
        const auto it = cells_.find({i, j});
        if (it == cells_.end()) continue;
        for (const WallRun& w : it->second) {
          if (std::abs(w.s_a - piece.s_a) < min_gap_s || std::abs(w.Dir().dot(piece.Dir())) < 0.8) continue;
          const double t = std::clamp((m - w.a).dot(w.Dir()), 0.0, w.Length());
          if ((w.At(t) - m).norm() < 0.5) return true;
        }
      }
    }
    return false;
  }

  void Remember(const WallRun& piece) { cells_[Cell(0.5 * (piece.a + piece.b))].push_back(piece); }

  const PathIndex& path_;
  const std::vector<RouteSegment>& segments_;
  const PathCorridorStyle& style_;
  std::map<std::pair<long, long>, std::vector<WallRun>> cells_;
};

std::pair<double, double> GroundAlong(const HeightGrid& ground, const WallRun& run) {
  const int n = 1 + static_cast<int>(std::ceil(run.Length()));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i <= n; ++i) {
    const double z = ground.HeightAt(run.At(run.Length() * i / n));
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  return {lo, hi};
}

class CorridorEmitter {
 public:
  CorridorEmitter(const std::vector<RouteSegment>& segments, const PathCorridorStyle& style,
                  const HeightGrid& ground, PathPlacer& placer, TriangleMesh& mesh)
      : segments_(segments), style_(style), ground_(ground), placer_(placer), mesh_(mesh) {}

  // An indoor wall run with door recesses and pillars at the world's spacing (none on the degenerate
  // stretch).
  void Indoor(const WallRun& run, double side) {
    const double L = run.Length(), dw = 0.5 * style_.door_width_m, pw = 0.5 * style_.pillar_width_m;
    const auto [lo, hi] = GroundAlong(ground_, run);
    const double base = lo - 0.3, top = hi + style_.height_m + 0.05;
    const double offset = side > 0.0 && style_.doors_staggered ? 0.5 * style_.door_spacing_m : 0.0;
    std::vector<WallOpening> doors;
    std::vector<double> door_u;
    ForEachFeature(run, style_.phase_m + offset, dw + 0.4, [&](double u) {
      const double bottom = ground_.HeightAt(run.At(u)) - base;
      doors.push_back({side < 0.0 ? u : L - u, style_.door_width_m, bottom, bottom + style_.door_height_m,
                       style_.door_depth_m, style_.door_material});
      door_u.push_back(u);
    });
    // The wall's front (the left of start -> end) faces the path.
    const Eigen::Vector2d start = side < 0.0 ? run.a : run.b, end = side < 0.0 ? run.b : run.a;
    AddWall(mesh_, start, end, base, top, kMatPlaster, doors);
    if (style_.pillars) {
      const Eigen::Vector2d e = run.Dir(), inward = -side * Eigen::Vector2d(-e.y(), e.x());
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(std::atan2(e.y(), e.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      ForEachFeature(run, style_.phase_m + offset + 0.5 * style_.door_spacing_m, pw + 0.1, [&](double u) {
        for (double d : door_u) {
          if (std::abs(d - u) < dw + pw + 0.15) return;
        }
        const Eigen::Vector2d c = run.At(u) + inward * 0.5 * (style_.pillar_depth_m - 0.05);
        AddOrientedBox(mesh_, R, Eigen::Vector3d(c.x(), c.y(), 0.5 * (base + top)),
                       Eigen::Vector3d(pw, 0.5 * (style_.pillar_depth_m + 0.05), 0.5 * (top - base)),
                       kMatConcrete);
      });
    }
    Occupy(run);
  }

  // One side's chain of an urban canyon: facades of buildings 12-35 m long, now and then an alley between.
  void Canyon(const std::vector<WallRun>& chain, double side, Rng& rng) {
    for (const WallRun& run : chain) {
      for (double u = 0.0; u < run.Length() - 1e-6;) {
        if (building_left_m_ <= 0.0) NextBuilding(run.SAt(u), rng);
        double piece = std::min(building_left_m_, run.Length() - u);
        if (run.Length() - u - piece < 0.5) piece = run.Length() - u;  // no slivers at the run's end
        const WallRun part{run.At(u), run.At(u + piece), run.SAt(u), run.SAt(u + piece)};
        if (!in_alley_) Facade(part, side);
        u += piece;
        building_left_m_ -= piece;
      }
    }
  }

 private:
  // f(u) at u = phase + k spacing (along-route) inside the run, margin_m from its ends, off the degenerate
  // stretch.
  template <class F>
  void ForEachFeature(const WallRun& run, double phase_m, double margin_m, F&& f) const {
    const double spacing = style_.door_spacing_m, L = run.Length();
    if (L < 2.0 * margin_m || run.s_b <= run.s_a) return;
    for (double s = phase_m + spacing * std::ceil((run.s_a - phase_m) / spacing); s < run.s_b; s += spacing) {
      const double u = (s - run.s_a) / (run.s_b - run.s_a) * L;
      if (u < margin_m || u > L - margin_m || LabelAt(segments_, s) == "degenerate") continue;
      f(u);
    }
  }

  void NextBuilding(double s_m, Rng& rng) {
    if (LabelAt(segments_, s_m) == "degenerate") {  // one plain wall: nothing to tell one place from another
      in_alley_ = false;
      style_now_ = BuildingStyle{};
      style_now_.material = kMatConcrete;
      style_now_.windows = false;
      height_now_m_ = 12.0;
      building_left_m_ = 5.0;
      return;
    }
    in_alley_ = !in_alley_ && rng.Uniform() < 0.1;
    building_left_m_ = in_alley_ ? rng.Uniform(3.0, 6.0) : rng.Uniform(12.0, 35.0);
    style_now_ = DrawBuildingStyle(rng);
    height_now_m_ = style_now_.storey_m * static_cast<double>(3 + rng.UniformIndex(5));
  }

  void Facade(const WallRun& part, double side) {
    const auto [lo, hi] = GroundAlong(ground_, part);
    const Eigen::Vector2d start = side < 0.0 ? part.a : part.b, end = side < 0.0 ? part.b : part.a;
    AddFacade(mesh_, start, end, lo - 0.3, hi, hi + height_now_m_, style_now_);
    Occupy(part);
  }

  void Occupy(const WallRun& run) {
    placer_.Occupy({0.5 * (run.a + run.b), run.Dir(), Eigen::Vector2d(0.5 * run.Length(), 0.35)},
                   PathPlacer::Layer::kSolid);
  }

  const std::vector<RouteSegment>& segments_;
  const PathCorridorStyle& style_;
  const HeightGrid& ground_;
  PathPlacer& placer_;
  TriangleMesh& mesh_;
  double building_left_m_ = 0.0;
  bool in_alley_ = false;
  BuildingStyle style_now_;
  double height_now_m_ = 10.0;
};

// The ceiling: the ground raised by the corridor height over the cells near corridor stretches, facing down.
void AddCeiling(const PathIndex& path, const std::vector<RouteSegment>& segments,
                const PathCorridorStyle& style, const HeightGrid& ground, TriangleMesh& mesh) {
  HeightGrid ceiling = ground;
  for (double& z : ceiling.height_m) z += style.height_m;
  const double reach = style.half_width_m + 0.6;
  TriangleMesh part;
  AddGround(
      part, ceiling, [](const Eigen::Vector2d&) { return static_cast<int>(kMatCeilingTile); },
      [&](const Eigen::Vector2d& xy) {
        const int k = path.Nearest(xy, reach);
        return k < 0 || !IsCorridorLabel(LabelAt(segments, path.Samples()[k].s_m));
      });
  for (Eigen::Vector3i& t : part.triangles) std::swap(t[1], t[2]);
  mesh.Append(part);
}

// Walls across the corridor 1 m beyond both ends of the path, unless the path passes there.
void AddEndWalls(const PathIndex& path, const PathCorridorStyle& style, const HeightGrid& ground,
                 PathPlacer& placer, TriangleMesh& mesh) {
  const double h = style.half_width_m;
  for (const bool at_start : {true, false}) {
    const PathSample& p = at_start ? path.Samples().front() : path.Samples().back();
    const Eigen::Vector2d out = at_start ? -p.dir : p.dir, n(-out.y(), out.x());
    const Eigen::Vector2d c = p.xy + out;
    // start -> end along n puts the front (its left) towards -out: facing the path.
    const WallRun run{c - n * h, c + n * h, 0.0, 1.0};
    if (path.DistanceToSegment(run.a, run.b, 1.0) < 0.9) continue;
    const auto [lo, hi] = GroundAlong(ground, run);
    AddWall(mesh, run.a, run.b, lo - 0.3, hi + style.height_m + 0.05, kMatPlaster);
    placer.Occupy({c, n, Eigen::Vector2d(h, 0.35)}, PathPlacer::Layer::kSolid);
  }
}

}  // namespace

void AddPathCorridor(const PathIndex& path, const std::vector<RouteSegment>& segments,
                     const PathCorridorStyle& style, const HeightGrid& ground, PathPlacer& placer,
                     TriangleMesh& mesh, Rng& rng) {
  WallBuilder builder(path, segments, style);
  CorridorEmitter emit(segments, style, ground, placer, mesh);
  for (const double side : {-1.0, 1.0}) {
    for (const std::vector<WallRun>& chain : builder.Chains(side)) {
      if (style.vehicle) {
        emit.Canyon(chain, side, rng);
      } else {
        for (const WallRun& run : chain) emit.Indoor(run, side);
      }
    }
  }
  if (style.vehicle) return;
  AddCeiling(path, segments, style, ground, mesh);
  if (IsCorridorLabel(segments.front().label) && IsCorridorLabel(segments.back().label)) {
    AddEndWalls(path, style, ground, placer, mesh);
  }
}

}  // namespace pgff::sim::internal
