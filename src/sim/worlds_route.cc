// Routes: a polyline of corners becomes waypoints with rounded turns, a feasible speed profile and labels.
#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Turn angle (rad, >= 0) at interior corner k.
double TurnAngle(const RoutePlan& plan, std::size_t k) {
  const Eigen::Vector2d d_in = (plan.corners[k].xy - plan.corners[k - 1].xy).normalized();
  const Eigen::Vector2d d_out = (plan.corners[k + 1].xy - plan.corners[k].xy).normalized();
  return std::atan2(std::abs(Cross(d_in, d_out)), d_in.dot(d_out));
}

// Distance from corner k along each adjacent leg that its rounding arc takes (0 at ends and straight
// corners).
double CornerTrim(const RoutePlan& plan, std::size_t k) {
  if (k == 0 || k + 1 >= plan.corners.size() || plan.corners[k].radius_m <= 0.0) return 0.0;
  const double angle = TurnAngle(plan, k);
  if (angle < 1e-3) return 0.0;
  return plan.corners[k].radius_m * std::tan(0.5 * angle);
}

struct Sample {
  Eigen::Vector2d xy;
  double speed_max_mps;
  double stop_s = -1.0;
  std::string label;
};

class Sampler {
 public:
  explicit Sampler(double spacing_m) : spacing_m_(spacing_m) {}

  void Start(const Eigen::Vector2d& xy, double speed, const std::string& label) {
    samples_.push_back({xy, speed, -1.0, label});
  }
  void StraightTo(const Eigen::Vector2d& end, double speed, const std::string& label) {
    const Eigen::Vector2d from = samples_.back().xy;
    const double length = (end - from).norm();
    if (length < 1e-9) return;
    const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing_m_ - 1e-9)));
    for (int j = 1; j <= steps; ++j)
      samples_.push_back({from + (end - from) * (double(j) / steps), speed, -1.0, label});
  }
  // Arc from the current point around `center` through signed angle `sweep_rad`.
  void Arc(const Eigen::Vector2d& center, double sweep_rad, double speed, const std::string& label) {
    const Eigen::Vector2d r0 = samples_.back().xy - center;
    const double radius = r0.norm(), phi0 = std::atan2(r0.y(), r0.x());
    const double max_step_rad = std::min(spacing_m_ / radius, M_PI / 12.0);
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(sweep_rad) / max_step_rad)));
    for (int j = 1; j <= steps; ++j) {
      const double phi = phi0 + sweep_rad * j / steps;
      samples_.push_back(
          {center + radius * Eigen::Vector2d(std::cos(phi), std::sin(phi)), speed, -1.0, label});
    }
  }
  std::vector<Sample>& samples() { return samples_; }

 private:
  double spacing_m_;
  std::vector<Sample> samples_;
};

void RoundCorner(const RoutePlan& plan, std::size_t k, const RouteSampling& sampling, Sampler& sampler) {
  const RouteCorner& c = plan.corners[k];
  const Eigen::Vector2d d_in = (c.xy - plan.corners[k - 1].xy).normalized();
  const Eigen::Vector2d d_out = (plan.corners[k + 1].xy - c.xy).normalized();
  const double angle = TurnAngle(plan, k);
  PGFF_CHECK(angle < M_PI * 170.0 / 180.0, "route reverses at corner {}", k);
  const double len_in = (c.xy - plan.corners[k - 1].xy).norm(),
               len_out = (plan.corners[k + 1].xy - c.xy).norm();
  const double trim = std::min({CornerTrim(plan, k), 0.45 * len_in, 0.45 * len_out});
  const double radius = trim / std::tan(0.5 * angle);
  const double turn_sign = Cross(d_in, d_out) > 0.0 ? 1.0 : -1.0;
  const Eigen::Vector2d arc_start = c.xy - d_in * trim;
  const Eigen::Vector2d center = arc_start + turn_sign * radius * Eigen::Vector2d(-d_in.y(), d_in.x());
  const double speed = std::min(
      {plan.legs[k - 1].speed_mps, plan.legs[k].speed_mps, std::sqrt(sampling.lateral_accel_mps2 * radius)});
  sampler.StraightTo(arc_start, plan.legs[k - 1].speed_mps, plan.legs[k - 1].label);
  sampler.Arc(center, turn_sign * angle, speed, c.arc_label.empty() ? plan.legs[k - 1].label : c.arc_label);
}

// Forward and backward passes of v^2 <= v_prev^2 + 2 a ds: the fastest profile that respects every cap.
std::vector<double> SpeedProfile(const std::vector<Sample>& samples, double accel_mps2) {
  std::vector<double> v(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    v[i] = samples[i].stop_s >= 0.0 ? 0.0 : samples[i].speed_max_mps;
  v.front() = 0.0;
  v.back() = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double ds = (samples[i].xy - samples[i - 1].xy).norm();
    v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * accel_mps2 * ds));
  }
  for (std::size_t i = v.size() - 1; i-- > 0;) {
    const double ds = (samples[i + 1].xy - samples[i].xy).norm();
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * accel_mps2 * ds));
  }
  return v;
}

std::vector<RouteSegment> Segments(const std::vector<Sample>& samples, const std::vector<double>& s_m) {
  std::vector<RouteSegment> segments;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (segments.empty() || segments.back().label != samples[i].label) {
      if (!segments.empty()) segments.back().end_m = s_m[i];
      segments.push_back({samples[i].label, s_m[i], s_m[i]});
    }
  }
  if (!segments.empty()) segments.back().end_m = s_m.back();
  return segments;
}

}  // namespace

void RoutePlan::LineTo(const Eigen::Vector2d& end_xy, double speed_mps, const std::string& label,
                       double radius_m, const std::string& arc_label) {
  PGFF_CHECK((end_xy - corners.back().xy).norm() > 1e-6, "zero-length route leg");
  legs.push_back({speed_mps, label});
  corners.push_back({end_xy, radius_m, arc_label, -1.0});
}

double RoutePlan::PolylineLength() const {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) length += (corners[i + 1].xy - corners[i].xy).norm();
  return length;
}

void InsertStops(RoutePlan& plan, int count, double duration_s, double margin_m, double end_margin_m,
                 Rng& rng) {
  for (int n = 0; n < count; ++n) {
    std::vector<std::pair<std::size_t, double>> legs;  // leg, usable length
    double total = 0.0;
    const auto margin = [&](std::size_t corner) {
      return corner == 0 || corner + 1 == plan.corners.size() ? end_margin_m : margin_m;
    };
    for (std::size_t i = 0; i < plan.legs.size(); ++i) {
      const double length = (plan.corners[i + 1].xy - plan.corners[i].xy).norm();
      const double usable =
          length - CornerTrim(plan, i) - CornerTrim(plan, i + 1) - margin(i) - margin(i + 1);
      if (usable > 0.0) {
        legs.emplace_back(i, usable);
        total += usable;
      }
    }
    if (total <= 0.0) return;
    double u = rng.Uniform(0.0, total);
    std::size_t pick = 0;
    while (pick + 1 < legs.size() && u > legs[pick].second) u -= legs[pick++].second;
    const std::size_t i = legs[pick].first;
    const Eigen::Vector2d a = plan.corners[i].xy, b = plan.corners[i + 1].xy;
    const double along = CornerTrim(plan, i) + margin(i) + std::min(u, legs[pick].second);
    const Eigen::Vector2d xy = a + (b - a).normalized() * along;
    plan.corners.insert(plan.corners.begin() + static_cast<std::ptrdiff_t>(i) + 1, {xy, 0.0, "", duration_s});
    plan.legs.insert(plan.legs.begin() + static_cast<std::ptrdiff_t>(i) + 1, plan.legs[i]);
  }
}

SampledRoute SampleRoute(const RoutePlan& plan, const RouteSampling& sampling,
                         const HeightFunction& z_world) {
  PGFF_CHECK(plan.legs.size() + 1 == plan.corners.size() && !plan.legs.empty(), "route plan needs legs");
  Sampler sampler(sampling.spacing_m);
  sampler.Start(plan.corners.front().xy, plan.legs.front().speed_mps, plan.legs.front().label);
  for (std::size_t k = 1; k + 1 < plan.corners.size(); ++k) {
    if (CornerTrim(plan, k) > 0.0) {
      RoundCorner(plan, k, sampling, sampler);
      continue;
    }
    sampler.StraightTo(plan.corners[k].xy, plan.legs[k - 1].speed_mps, plan.legs[k - 1].label);
    sampler.samples().back().stop_s = plan.corners[k].stop_s;
  }
  sampler.StraightTo(plan.corners.back().xy, plan.legs.back().speed_mps, plan.legs.back().label);
  std::vector<Sample>& samples = sampler.samples();

  const std::vector<double> speed = SpeedProfile(samples, sampling.longitudinal_accel_mps2);
  SampledRoute route;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    RouteWaypoint w;
    w.position_world = Eigen::Vector3d(samples[i].xy.x(), samples[i].xy.y(), z_world(samples[i].xy));
    w.speed_mps = speed[i];
    w.stop_duration_s = std::max(0.0, samples[i].stop_s);
    route.waypoints.push_back(w);
  }
  // Along-route distances in 3-D, as the platform travels them over uneven ground.
  std::vector<double> s_m(samples.size(), 0.0);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    s_m[i] = s_m[i - 1] + (route.waypoints[i].position_world - route.waypoints[i - 1].position_world).norm();
  }
  route.waypoints.front().stop_duration_s = sampling.rest_at_ends_s;
  route.waypoints.back().stop_duration_s = sampling.rest_at_ends_s;
  route.segments = Segments(samples, s_m);
  return route;
}

SampledRoute FinishRoute(RoutePlan plan, const WorldParams& params, double max_speed_mps, Rng& stops_rng,
                         const HeightFunction& z_world) {
  // Margins keep stops off corners, apart, and away from the rests at the ends; acceleration scales with
  // the speed so a walker takes a few steps and a car some 15 m to stop.
  InsertStops(plan, params.num_stops, params.stop_duration_s, std::max(4.0, 2.0 * max_speed_mps),
              std::max(15.0, 4.0 * max_speed_mps), stops_rng);
  RouteSampling sampling;
  sampling.spacing_m = params.waypoint_spacing_m;
  sampling.rest_at_ends_s = params.rest_at_ends_s;
  sampling.longitudinal_accel_mps2 = std::clamp(0.25 * max_speed_mps, 0.4, 2.0);
  sampling.lateral_accel_mps2 = max_speed_mps > 3.0 ? 2.0 : 1.0;
  return SampleRoute(plan, sampling, z_world);
}

}  // namespace pgff::sim::internal
