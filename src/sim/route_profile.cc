#include "route_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/common/error.h"

namespace pgff::sim::detail {
namespace {

constexpr double kAnchorMatchM = 1e-7;  // anchors are piece boundaries, hence grid nodes, to rounding

bool IsStop(const RouteWaypoint& waypoint) {
  return waypoint.speed_mps == 0.0 && waypoint.stop_duration_s > 0.0;
}

// Forward then backward pass: v_(k+1)^2 <= v_k^2 + 2 a ds both ways, so |dv/dt| <= a in every cell.
void LimitAcceleration(const std::vector<double>& s_m, double accel_mps2, std::vector<double>& v_mps) {
  for (std::size_t k = 1; k < v_mps.size(); ++k) {
    v_mps[k] =
        std::min(v_mps[k], std::sqrt(v_mps[k - 1] * v_mps[k - 1] + 2.0 * accel_mps2 * (s_m[k] - s_m[k - 1])));
  }
  for (std::size_t k = v_mps.size() - 1; k-- > 0;) {
    v_mps[k] =
        std::min(v_mps[k], std::sqrt(v_mps[k + 1] * v_mps[k + 1] + 2.0 * accel_mps2 * (s_m[k + 1] - s_m[k])));
  }
}

}  // namespace

std::vector<double> LegSpeedLimits(const std::vector<RouteWaypoint>& route) {
  std::vector<double> limits(route.size() - 1, 0.0);
  for (std::size_t i = 0; i + 1 < route.size(); ++i)
    limits[i] = std::max(route[i].speed_mps, route[i + 1].speed_mps);
  return limits;
}

std::vector<RouteProfile::Node> RouteProfile::BuildGrid(const RoutePath& path,
                                                        const std::vector<RouteWaypoint>& route,
                                                        const ProfileLimits& limits) const {
  std::vector<Node> nodes;
  for (const PathPiece& piece : path.Pieces()) {
    const double arc_limit = piece.radius_m > 0.0 ? std::sqrt(limits.max_lateral_accel_mps2 * piece.radius_m)
                                                  : std::numeric_limits<double>::infinity();
    const int cells = std::max(2, static_cast<int>(std::ceil(piece.length_m / limits.grid_step_m)));
    for (int c = 0; c <= cells; ++c) {
      const double s_m = piece.s_start_m + piece.length_m * c / cells;
      if (c == 0 && !nodes.empty()) {
        nodes.back().limit_mps = std::min(nodes.back().limit_mps, arc_limit);  // shared boundary node
      } else {
        nodes.push_back({s_m, arc_limit, -1});
      }
    }
  }
  const std::vector<double>& anchors = path.AnchorS();
  const std::vector<double> leg_limits = LegSpeedLimits(route);
  std::size_t leg = 0;
  for (Node& node : nodes) {
    while (leg + 1 < leg_limits.size() && node.s_m > anchors[leg + 1] + kAnchorMatchM) ++leg;
    node.limit_mps = std::min(node.limit_mps, leg_limits[leg]);
  }
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    auto it = std::lower_bound(nodes.begin(), nodes.end(), anchors[i] - kAnchorMatchM,
                               [](const Node& node, double s) { return node.s_m < s; });
    PGFF_CHECK(it != nodes.end() && std::abs(it->s_m - anchors[i]) < kAnchorMatchM, "anchor {} is not a node",
               i);
    it->waypoint = static_cast<int>(i);
    it->limit_mps = std::min(it->limit_mps, route[i].speed_mps);
  }
  nodes.front().limit_mps = 0.0;  // start and end at rest
  nodes.back().limit_mps = 0.0;
  return nodes;
}

RouteProfile::RouteProfile(const RoutePath& path, const std::vector<RouteWaypoint>& route,
                           const ProfileLimits& limits) {
  PGFF_CHECK(path.AnchorS().size() == route.size(), "path and route disagree on the waypoint count");
  const std::vector<Node> nodes = BuildGrid(path, route, limits);
  std::vector<double> s_m(nodes.size()), v_mps(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    s_m[k] = nodes[k].s_m;
    v_mps[k] = nodes[k].limit_mps;
  }
  LimitAcceleration(s_m, limits.max_longitudinal_accel_mps2, v_mps);

  anchor_time_s_.assign(route.size(), 0.0);
  AddCell(0.0, 0.0, 0.0, limits.initial_dwell_s);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const double t_arrive_s = DurationS();
    if (nodes[k].waypoint >= 0) {
      const RouteWaypoint& waypoint = route[static_cast<std::size_t>(nodes[k].waypoint)];
      anchor_time_s_[static_cast<std::size_t>(nodes[k].waypoint)] = t_arrive_s;
      if (IsStop(waypoint)) {
        AddCell(s_m[k], 0.0, 0.0, waypoint.stop_duration_s + limits.stop_extra_dwell_s);
        stop_dwells_.push_back({nodes[k].waypoint, t_arrive_s, DurationS()});
      }
    }
    if (k + 1 == nodes.size()) break;
    PGFF_CHECK(v_mps[k] + v_mps[k + 1] > 0.0, "speed profile stalls between {} m and {} m", s_m[k],
               s_m[k + 1]);
    const double duration_s =
        2.0 * (s_m[k + 1] - s_m[k]) / (v_mps[k] + v_mps[k + 1]);  // constant acceleration
    AddCell(s_m[k], v_mps[k], (v_mps[k + 1] - v_mps[k]) / duration_s, duration_s);
  }
  AddCell(s_m.back(), 0.0, 0.0, limits.final_dwell_s);
}

void RouteProfile::AddCell(double s0_m, double v0_mps, double a_mps2, double duration_s) {
  cells_.push_back({DurationS(), s0_m, v0_mps, a_mps2, duration_s});
}

double RouteProfile::DurationS() const {
  return cells_.empty() ? 0.0 : cells_.back().t0_s + cells_.back().duration_s;
}

PlanState RouteProfile::At(double t_s) const {
  PGFF_CHECK(!cells_.empty(), "empty route profile");
  auto it = std::upper_bound(cells_.begin(), cells_.end(), t_s,
                             [](double t, const Cell& cell) { return t < cell.t0_s; });
  const Cell& cell = it == cells_.begin() ? cells_.front() : *std::prev(it);
  const double tau_s = std::clamp(t_s - cell.t0_s, 0.0, cell.duration_s);
  PlanState state;
  state.s_m = cell.s0_m + cell.v0_mps * tau_s + 0.5 * cell.a_mps2 * tau_s * tau_s;
  state.speed_mps = std::max(0.0, cell.v0_mps + cell.a_mps2 * tau_s);
  state.accel_mps2 = cell.a_mps2;
  return state;
}

}  // namespace pgff::sim::detail
