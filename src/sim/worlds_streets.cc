// Street grids (open and campus worlds) and random walks over their intersections.
#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "pgff/common/error.h"
#include "worlds_internal.h"

namespace pgff::sim::internal {

Footprint StreetGrid::Block(int bx, int by) const {
  return {{x_m[bx] + 0.5 * x_width_m[bx], y_m[by] + 0.5 * y_width_m[by]},
          {x_m[bx + 1] - 0.5 * x_width_m[bx + 1], y_m[by + 1] - 0.5 * y_width_m[by + 1]}};
}

Footprint StreetGrid::Extent() const {
  return {{x_m.front() - 0.5 * x_width_m.front(), y_m.front() - 0.5 * y_width_m.front()},
          {x_m.back() + 0.5 * x_width_m.back(), y_m.back() + 0.5 * y_width_m.back()}};
}

namespace {

// Distance beyond the nearest road edge (negative on the road), inside the grid's extent.
double BeyondRoadEdge(const StreetGrid& g, const Eigen::Vector2d& xy) {
  if (!g.Extent().Contains(xy)) return 1e9;
  double best = 1e9;
  for (std::size_t i = 0; i < g.x_m.size(); ++i)
    best = std::min(best, std::abs(xy.x() - g.x_m[i]) - 0.5 * g.x_width_m[i]);
  for (std::size_t j = 0; j < g.y_m.size(); ++j)
    best = std::min(best, std::abs(xy.y() - g.y_m[j]) - 0.5 * g.y_width_m[j]);
  return best;
}

}  // namespace

bool StreetGrid::OnRoad(const Eigen::Vector2d& xy) const {
  return BeyondRoadEdge(*this, xy) <= 0.0;
}

bool StreetGrid::OnSidewalk(const Eigen::Vector2d& xy) const {
  const double d = BeyondRoadEdge(*this, xy);
  return d > 0.0 && d <= sidewalk_m;
}

StreetGrid MakeStreetGrid(int num_blocks_x, int num_blocks_y, double pitch_min, double pitch_max,
                          double width_min, double width_max, double sidewalk_m, Rng& rng) {
  PGFF_CHECK(num_blocks_x >= 1 && num_blocks_y >= 1 && pitch_min > width_max, "bad street grid");
  StreetGrid g;
  g.sidewalk_m = sidewalk_m;
  const auto lines = [&](int blocks, std::vector<double>& pos, std::vector<double>& width) {
    pos = {0.0};
    for (int b = 0; b < blocks; ++b) pos.push_back(pos.back() + rng.Uniform(pitch_min, pitch_max));
    for (int b = 0; b <= blocks; ++b) width.push_back(rng.Uniform(width_min, width_max));
  };
  lines(num_blocks_x, g.x_m, g.x_width_m);
  lines(num_blocks_y, g.y_m, g.y_width_m);
  return g;
}

int StreetGroundMaterial(const StreetGrid& grid, const Eigen::Vector2d& xy) {
  if (grid.OnRoad(xy)) return kMatAsphalt;
  if (grid.OnSidewalk(xy)) return kMatConcrete;
  return kMatGrass;
}

void ExtendGridWalk(const StreetGrid& grid, const Eigen::Vector2i& lo, const Eigen::Vector2i& hi,
                    double min_length_m, Rng& rng, std::vector<Eigen::Vector2i>& nodes) {
  PGFF_CHECK(!nodes.empty() && (hi - lo).minCoeff() >= 1, "grid walk needs a start and a 2x2 node range");
  const auto node_xy = [&](const Eigen::Vector2i& n) { return grid.Node(n.x(), n.y()); };
  const auto edge_key = [](const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
    const bool ab = std::make_pair(a.x(), a.y()) < std::make_pair(b.x(), b.y());
    const Eigen::Vector2i& p = ab ? a : b;
    const Eigen::Vector2i& q = ab ? b : a;
    return std::array<int, 4>{p.x(), p.y(), q.x(), q.y()};
  };
  std::set<std::array<int, 4>> used;
  double length = 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    used.insert(edge_key(nodes[i - 1], nodes[i]));
    length += (node_xy(nodes[i]) - node_xy(nodes[i - 1])).norm();
  }
  const Eigen::Vector2i steps[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  while (length < min_length_m) {
    const Eigen::Vector2i cur = nodes.back();
    std::vector<std::pair<Eigen::Vector2i, double>> options;
    double total = 0.0;
    for (const Eigen::Vector2i& s : steps) {
      const Eigen::Vector2i next = cur + s;
      if ((next.array() < lo.array()).any() || (next.array() > hi.array()).any()) continue;
      if (nodes.size() >= 2 && next == nodes[nodes.size() - 2]) continue;  // no U-turns
      // Unused streets are preferred, so the walk explores before it repeats itself.
      const double weight = used.count(edge_key(cur, next)) ? 0.15 : 1.0;
      options.emplace_back(next, weight);
      total += weight;
    }
    PGFF_CHECK(!options.empty(), "grid walk is stuck");
    double u = rng.Uniform(0.0, total);
    std::size_t pick = 0;
    while (pick + 1 < options.size() && u > options[pick].second) u -= options[pick++].second;
    used.insert(edge_key(cur, options[pick].first));
    length += (node_xy(options[pick].first) - node_xy(cur)).norm();
    nodes.push_back(options[pick].first);
  }
}

SampledRoute GridRoute(const StreetGrid& grid, const Eigen::Vector2i& lo, const Eigen::Vector2i& hi,
                       double length_m, const WorldParams& params, double corner_radius_m, Rng& walk_rng,
                       Rng& stops_rng, const HeightFunction& ground_z, std::vector<Eigen::Vector2i>& nodes) {
  const double speed = OutdoorSpeed(params);
  SampledRoute route;
  // Rounded corners make the route shorter than its polyline: walk on until the sampled route is long enough.
  for (double target = 0.0; RouteLength(route.waypoints) < length_m;
       target = std::max(target, length_m) + 25.0) {
    if (nodes.size() < 2 || target > 0.0)
      ExtendGridWalk(grid, lo, hi, std::max(target, length_m), walk_rng, nodes);
    RoutePlan plan(grid.Node(nodes[0].x(), nodes[0].y()));
    for (std::size_t k = 1; k < nodes.size(); ++k) {
      plan.LineTo(grid.Node(nodes[k].x(), nodes[k].y()), speed, "open", corner_radius_m);
    }
    route = FinishRoute(plan, params, speed, stops_rng, ground_z);
  }
  return route;
}

}  // namespace pgff::sim::internal
