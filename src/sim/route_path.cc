#include "route_path.h"

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff::sim::detail {
namespace {

constexpr double kStraightTurnRad = 1e-6;  // below this a waypoint is a straight continuation
constexpr double kMinPieceM = 1e-9;  // shorter pieces (a fillet ending where the next begins) are dropped

}  // namespace

PathPoint PathPiece::At(double s_local_m) const {
  PathPoint point;
  if (radius_m == 0.0) {
    point.position = origin + s_local_m * axis_b;
    point.tangent = axis_b;
    return point;
  }
  const double u = u_start_rad + s_local_m / radius_m;
  const Eigen::Vector3d radial = std::cos(u) * axis_a + std::sin(u) * axis_b;
  point.position = origin + radius_m * radial;
  point.tangent = -std::sin(u) * axis_a + std::cos(u) * axis_b;
  point.curvature = -radial / radius_m;
  return point;
}

double FilletRadius(double turn_rad, double leg_in_m, double leg_out_m, double max_deviation_m) {
  if (turn_rad < kStraightTurnRad) return 0.0;
  const double half = 0.5 * turn_rad;
  // The arc's midpoint, its closest point to the corner, lies r (1 / cos(half) - 1) from it.
  const double deviation_radius = max_deviation_m / (1.0 / std::cos(half) - 1.0);
  const double leg_radius = 0.5 * std::min(leg_in_m, leg_out_m) / std::tan(half);
  return std::min(deviation_radius, leg_radius);
}

RoutePath::RoutePath(const std::vector<Eigen::Vector3d>& waypoints_world, double max_deviation_m) {
  PGFF_CHECK(waypoints_world.size() >= 2, "a route needs >= 2 waypoints (got {})", waypoints_world.size());
  anchor_s_m_.push_back(0.0);
  Eigen::Vector3d cursor = waypoints_world.front();
  for (std::size_t i = 1; i + 1 < waypoints_world.size(); ++i) {
    const Eigen::Vector3d leg_in = waypoints_world[i] - waypoints_world[i - 1];
    const Eigen::Vector3d leg_out = waypoints_world[i + 1] - waypoints_world[i];
    PGFF_CHECK(leg_in.norm() > 0.0 && leg_out.norm() > 0.0, "waypoint {} repeats its neighbour", i);
    const Eigen::Vector3d d_in = leg_in.normalized(), d_out = leg_out.normalized();
    const double turn_rad = std::acos(std::clamp(d_in.dot(d_out), -1.0, 1.0));
    const double radius_m = FilletRadius(turn_rad, leg_in.norm(), leg_out.norm(), max_deviation_m);
    if (radius_m == 0.0) {
      AddLine(cursor, waypoints_world[i]);
      anchor_s_m_.push_back(length_m_);
      cursor = waypoints_world[i];
      continue;
    }
    const double tangent_length_m = radius_m * std::tan(0.5 * turn_rad);
    AddLine(cursor, waypoints_world[i] - tangent_length_m * d_in);
    AddFillet(waypoints_world[i], d_in, d_out, radius_m, turn_rad);
    cursor = waypoints_world[i] + tangent_length_m * d_out;
  }
  AddLine(cursor, waypoints_world.back());
  anchor_s_m_.push_back(length_m_);
}

void RoutePath::AddLine(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double length_m = (to - from).norm();
  if (length_m < kMinPieceM) return;
  PathPiece piece;
  piece.s_start_m = length_m_;
  piece.length_m = length_m;
  piece.origin = from;
  piece.axis_b = (to - from) / length_m;
  pieces_.push_back(piece);
  length_m_ += length_m;
}

// Arc tangent to d_in at A = corner - L d_in and to d_out at B = corner + L d_out, centre A + r n1 with n1
// the unit normal of d_in towards d_out (d_out = cos(turn) d_in + sin(turn) n1). Added as two halves
// so the midpoint, the waypoint's anchor, is a piece boundary.
void RoutePath::AddFillet(const Eigen::Vector3d& corner, const Eigen::Vector3d& d_in,
                          const Eigen::Vector3d& d_out, double radius_m, double turn_rad) {
  const Eigen::Vector3d n1 = (d_out - std::cos(turn_rad) * d_in).normalized();
  const Eigen::Vector3d start = corner - radius_m * std::tan(0.5 * turn_rad) * d_in;
  PathPiece piece;
  piece.radius_m = radius_m;
  piece.length_m = 0.5 * radius_m * turn_rad;
  piece.origin = start + radius_m * n1;
  piece.axis_a = -n1;
  piece.axis_b = d_in;
  for (int half = 0; half < 2; ++half) {
    piece.s_start_m = length_m_;
    piece.u_start_rad = 0.5 * turn_rad * half;
    pieces_.push_back(piece);
    length_m_ += piece.length_m;
    if (half == 0) anchor_s_m_.push_back(length_m_);
  }
}

PathPoint RoutePath::At(double s_m) const {
  PGFF_CHECK(!pieces_.empty(), "empty route path");
  const double s = std::clamp(s_m, 0.0, length_m_);
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                             [](double value, const PathPiece& piece) { return value < piece.s_start_m; });
  const PathPiece& piece = it == pieces_.begin() ? pieces_.front() : *std::prev(it);
  return piece.At(std::min(s - piece.s_start_m, piece.length_m));
}

}  // namespace pgff::sim::detail
