// Geometry of a route (internal to sim_motion): the waypoint polyline with circular fillets at the turns,
// parametrised by arc length s.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pgff::sim::detail {

/// The path at arc length s: c(s), c'(s) (unit) and c''(s) (curvature vector, 1/m).
struct PathPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
  Eigen::Vector3d curvature = Eigen::Vector3d::Zero();
};

/// A straight line (radius 0): origin + s axis_b; or an arc: origin + r (cos u axis_a + sin u axis_b),
/// u = u_start + s / r (origin is the centre).
struct PathPiece {
  double s_start_m = 0.0;
  double length_m = 0.0;
  double radius_m = 0.0;
  double u_start_rad = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_a = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis_b = Eigen::Vector3d::UnitX();

  PathPoint At(double s_local_m) const;
};

class RoutePath {
 public:
  /// Consecutive waypoints must differ and no turn may reverse the direction (ValidateRoute).
  RoutePath(const std::vector<Eigen::Vector3d>& waypoints_world, double max_deviation_m);

  double LengthM() const { return length_m_; }
  /// Clamped to [0, LengthM()].
  PathPoint At(double s_m) const;
  /// Pieces in order; every arc is split at its midpoint, so every anchor is a piece boundary.
  const std::vector<PathPiece>& Pieces() const { return pieces_; }
  /// Arc length of each waypoint's closest point on the path (the fillet midpoint at a turn).
  const std::vector<double>& AnchorS() const { return anchor_s_m_; }

 private:
  void AddLine(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  void AddFillet(const Eigen::Vector3d& corner, const Eigen::Vector3d& d_in, const Eigen::Vector3d& d_out,
                 double radius_m, double turn_rad);

  std::vector<PathPiece> pieces_;
  std::vector<double> anchor_s_m_;
  double length_m_ = 0.0;
};

/// Radius of the fillet at a turn of turn_rad between legs of the given lengths (0 for a straight
/// continuation): the largest radius whose arc stays within max_deviation_m of the
/// corner and whose tangent points stay within half of each leg.
double FilletRadius(double turn_rad, double leg_in_m, double leg_out_m, double max_deviation_m);

}  // namespace pgff::sim::detail
