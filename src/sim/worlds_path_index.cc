// The path a path world is built along: fine samples with smoothed directions, clearance queries, the
// labelled stretches, and the ground that follows the path's height.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"
#include "worlds_path_internal.h"

namespace pgff::sim::internal {

double OrientedRect::YawRad() const {
  return std::atan2(axis.y(), axis.x());
}

Footprint OrientedRect::Bounds() const {
  const Eigen::Vector2d extent = axis.cwiseAbs() * half.x() + Across().cwiseAbs() * half.y();
  return {center - extent, center + extent};
}

double OrientedRect::DistanceTo(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p - center;
  const Eigen::Vector2d local(std::abs(d.dot(axis)), std::abs(d.dot(Across())));
  return (local - half).cwiseMax(Eigen::Vector2d::Zero()).norm();
}

bool OrientedRect::Overlaps(const OrientedRect& other, double gap_m) const {
  const Eigen::Vector2d d = other.center - center;
  for (const Eigen::Vector2d& n : {axis, Across(), other.axis, other.Across()}) {
    const double r_this = half.x() * std::abs(axis.dot(n)) + half.y() * std::abs(Across().dot(n));
    const double r_other =
        other.half.x() * std::abs(other.axis.dot(n)) + other.half.y() * std::abs(other.Across().dot(n));
    if (std::abs(d.dot(n)) >= r_this + r_other + gap_m) return false;
  }
  return true;
}

PathIndex::PathIndex(const std::vector<RouteWaypoint>& route, double step_m, double direction_window_m,
                     double first_s_m)
    : step_m_(step_m) {
  PGFF_CHECK(route.size() >= 2 && step_m > 0.0, "PathIndex needs a route");
  samples_.push_back({route.front().position_world.head<2>(), route.front().position_world.z(), first_s_m,
                      Eigen::Vector2d::UnitX()});
  double s = first_s_m;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector3d a = route[i - 1].position_world, b = route[i].position_world;
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / step_m)));
    for (int j = 1; j <= steps; ++j) {
      const double f = static_cast<double>(j) / steps;
      const Eigen::Vector3d p = a + f * (b - a);
      samples_.push_back({p.head<2>(), p.z(), s + f * (b - a).norm(), Eigen::Vector2d::UnitX()});
    }
    s += (b - a).norm();
  }
  // Direction over a window: jitter of the recorded path must not tilt walls and buildings.
  const int n = static_cast<int>(samples_.size());
  const int window = std::max(1, static_cast<int>(std::lround(direction_window_m / step_m)));
  Eigen::Vector2d previous = (samples_[1].xy - samples_[0].xy).normalized();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d chord =
        samples_[std::min(n - 1, k + window)].xy - samples_[std::max(0, k - window)].xy;
    samples_[k].dir = chord.norm() > 1e-3 ? chord.normalized() : previous;
    previous = samples_[k].dir;
  }
  extent_ = {samples_.front().xy, samples_.front().xy};
  for (const PathSample& p : samples_)
    extent_ = {extent_.min_xy.cwiseMin(p.xy), extent_.max_xy.cwiseMax(p.xy)};
  num_x_ = static_cast<int>(extent_.Size().x() / cell_m_) + 1;
  num_y_ = static_cast<int>(extent_.Size().y() / cell_m_) + 1;
  cells_.resize(static_cast<std::size_t>(num_x_) * num_y_);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d g = (samples_[k].xy - extent_.min_xy) / cell_m_;
    cells_[static_cast<std::size_t>(g.y()) * num_x_ + static_cast<std::size_t>(g.x())].push_back(k);
  }
}

const PathSample& PathIndex::AtS(double s_m) const {
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), s_m,
                                   [](const PathSample& p, double s) { return p.s_m < s; });
  if (it == samples_.end()) return samples_.back();
  if (it == samples_.begin()) return samples_.front();
  return (it->s_m - s_m < s_m - std::prev(it)->s_m) ? *it : *std::prev(it);
}

int PathIndex::Nearest(const Eigen::Vector2d& p, double max_m) const {
  int best = -1;
  double best_d = max_m;
  ForEachIn(Footprint{p, p}.Grown(max_m), [&](int k) {
    const double d = (samples_[k].xy - p).norm();
    if (d <= best_d) {
      best_d = d;
      best = k;
    }
  });
  return best;
}

template <class Dist>
double PathIndex::MinDistance(const Footprint& box, double max_m, Dist&& distance) const {
  double best = max_m + step_m_;
  ForEachIn(box.Grown(max_m + step_m_), [&](int k) { best = std::min(best, distance(samples_[k].xy)); });
  return std::min(max_m, std::max(0.0, best - 0.5 * step_m_));
}

double PathIndex::DistanceTo(const Eigen::Vector2d& p, double max_m) const {
  return MinDistance(Footprint{p, p}, max_m, [&](const Eigen::Vector2d& q) { return (q - p).norm(); });
}

double PathIndex::DistanceTo(const OrientedRect& rect, double max_m) const {
  return MinDistance(rect.Bounds(), max_m, [&](const Eigen::Vector2d& q) { return rect.DistanceTo(q); });
}

double PathIndex::DistanceToSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double max_m) const {
  const Eigen::Vector2d ab = b - a;
  const double length2 = std::max(ab.squaredNorm(), 1e-12);
  return MinDistance(Footprint{a.cwiseMin(b), a.cwiseMax(b)}, max_m, [&](const Eigen::Vector2d& q) {
    const double t = std::clamp((q - a).dot(ab) / length2, 0.0, 1.0);
    return (a + t * ab - q).norm();
  });
}

const std::string& LabelAt(const std::vector<RouteSegment>& segments, double s_m) {
  PGFF_CHECK(!segments.empty(), "no route segments");
  const auto it = std::upper_bound(segments.begin(), segments.end(), s_m,
                                   [](double s, const RouteSegment& seg) { return s < seg.end_m; });
  return it == segments.end() ? segments.back().label : it->label;
}

namespace {

// [0, length] as consecutive stretches of the given lengths, the last one stretched or merged to fit.
std::vector<RouteSegment> Tile(const std::vector<std::pair<std::string, double>>& parts, double length_m) {
  std::vector<RouteSegment> out;
  double s = 0.0;
  for (const auto& [label, part_m] : parts) {
    if (s >= length_m) break;
    const double end = std::min(length_m, s + part_m);
    if (!out.empty() && out.back().label == label) {
      out.back().end_m = end;
    } else {
      out.push_back({label, s, end});
    }
    s = end;
  }
  if (s < length_m) out.back().end_m = length_m;
  return out;
}

}  // namespace

std::vector<RouteSegment> PlanPathSegments(const std::string& kind, double length_m,
                                           const WorldParams& params, Rng& rng) {
  const double degenerate_m = params.degenerate_length_m;
  if (kind == "open" || kind == "campus") return {{"open", 0.0, length_m}};
  if (kind == "corridor") {
    if (length_m < degenerate_m + 20.0) return {{"corridor", 0.0, length_m}};
    const double lo = std::max(10.0, 0.2 * length_m),
                 hi = std::min(length_m - degenerate_m - 10.0, 0.8 * length_m - degenerate_m);
    const double start = lo < hi ? rng.Uniform(lo, hi) : 0.5 * (length_m - degenerate_m);
    return Tile({{"corridor", start}, {"degenerate", degenerate_m}, {"corridor", length_m}}, length_m);
  }
  PGFF_CHECK(kind == "mixed", "unknown path world kind '{}'", kind);
  // Alternating stretches, a car's longer than a walker's; the first corridor long enough gets the
  // degenerate stretch in its middle.
  const double scale = params.vehicle_mode ? 3.0 : 1.0;
  std::vector<std::pair<std::string, double>> parts;
  bool degenerate_done = false;
  for (double s = 0.0; s < length_m;) {
    const double open_m = scale * rng.Uniform(30.0, 80.0), corridor_m = scale * rng.Uniform(50.0, 120.0);
    parts.emplace_back("open", open_m);
    if (!degenerate_done && corridor_m >= degenerate_m + 20.0) {
      parts.emplace_back("corridor", 0.5 * (corridor_m - degenerate_m));
      parts.emplace_back("degenerate", degenerate_m);
      parts.emplace_back("corridor", 0.5 * (corridor_m - degenerate_m));
      degenerate_done = true;
    } else {
      parts.emplace_back("corridor", corridor_m);
    }
    s += open_m + corridor_m;
  }
  return Tile(parts, length_m);
}

namespace {

// Weighted least-squares plane z = a + g . (q - xy) through the path heights near xy, which is distance_m
// from the path; a is the height at xy. Weights fall off with the distance beyond the nearest sample. A small
// ridge on g keeps the slope across a straight path (where the samples are collinear) at zero.
double PlaneFitHeight(const PathIndex& path, const Eigen::Vector2d& xy, double distance_m, double sigma_m,
                      int stride) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const double radius = distance_m + path.StepM() + 3.0 * sigma_m;
  const auto& samples = path.Samples();
  path.ForEachIn(Footprint{xy, xy}.Grown(radius), [&](int k) {
    if (k % stride != 0) return;
    const Eigen::Vector2d d = samples[k].xy - xy;
    const double r = d.norm();
    if (r > radius) return;
    const double beyond = std::max(0.0, r - distance_m);
    const double w = std::exp(-0.5 * beyond * beyond / (sigma_m * sigma_m));
    const Eigen::Vector3d row(1.0, d.x(), d.y());
    normal += w * row * row.transpose();
    rhs += w * samples[k].z * row;
  });
  if (normal(0, 0) < 1e-9) return std::numeric_limits<double>::quiet_NaN();
  const double ridge = 1e-2 * normal(0, 0) * (sigma_m * sigma_m + distance_m * distance_m);
  normal(1, 1) += ridge;
  normal(2, 2) += ridge;
  return normal.ldlt().solve(rhs)(0);
}

}  // namespace

HeightGrid MakePathGround(const PathIndex& path, const WorldParams& params, double flat_half_m, double band_m,
                          double cell_m, Rng& rng) {
  const SmoothNoise2d noise(rng, 30.0, params.ground_roughness_m, 3);
  double mean_z = 0.0;
  for (const PathSample& p : path.Samples()) mean_z += p.z / static_cast<double>(path.Samples().size());
  const int stride = std::max(1, static_cast<int>(std::lround(1.0 / path.StepM())));  // one sample a metre
  Footprint extent{path.Samples().front().xy, path.Samples().front().xy};
  for (const PathSample& p : path.Samples())
    extent = {extent.min_xy.cwiseMin(p.xy), extent.max_xy.cwiseMax(p.xy)};
  extent = extent.Grown(band_m + 2.0 * cell_m);
  return MakeHeightGrid(extent.min_xy, extent.max_xy, cell_m, [&](const Eigen::Vector2d& xy) {
    const double d = path.DistanceTo(xy, band_m + 10.0);
    if (d >= band_m + 10.0) return mean_z;
    // Wider fits farther out blend passes of the path smoothly; on the road the fit is local.
    const double z = PlaneFitHeight(path, xy, d, std::clamp(0.5 * d, 4.0, 15.0), stride);
    const double t = std::clamp((d - flat_half_m) / 8.0, 0.0, 1.0);
    return (std::isfinite(z) ? z : mean_z) + t * t * (3.0 - 2.0 * t) * noise(xy);
  });
}

}  // namespace pgff::sim::internal
