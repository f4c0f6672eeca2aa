// Speed profile along a route path (internal to sim_motion): the time-optimal profile under a speed limit
// per point and an acceleration bound (forward and backward passes on v^2, piecewise constant
// acceleration), with rests of given duration.
#pragma once

#include <vector>

#include "pgff/sim/world.h"
#include "route_path.h"

namespace pgff::sim::detail {

struct ProfileLimits {
  double max_longitudinal_accel_mps2 = 0.7;
  double max_lateral_accel_mps2 = 0.7;  ///< arcs of radius r are driven at v <= sqrt(a r)
  double initial_dwell_s = 1.0;         ///< rest at the first waypoint before moving
  double final_dwell_s = 1.0;           ///< rest at the last waypoint
  double stop_extra_dwell_s = 0.0;      ///< added to every stop_duration_s (smoothing eats into rests)
  double grid_step_m = 0.05;            ///< longest cell of the speed grid
};

/// Distance along the path, speed and its time derivative at one instant.
struct PlanState {
  double s_m = 0.0;
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};

/// A rest at a stop waypoint, [start_s, end_s] in plan time (includes stop_extra_dwell_s).
struct PlanDwell {
  int waypoint = 0;
  double start_s = 0.0;
  double end_s = 0.0;
};

class RouteProfile {
 public:
  RouteProfile(const RoutePath& path, const std::vector<RouteWaypoint>& route, const ProfileLimits& limits);

  double DurationS() const;
  /// Clamped to [0, DurationS()].
  PlanState At(double t_s) const;
  /// First time at each waypoint's anchor.
  const std::vector<double>& AnchorTimeS() const { return anchor_time_s_; }
  const std::vector<PlanDwell>& StopDwells() const { return stop_dwells_; }

 private:
  struct Node {
    double s_m = 0.0;
    double limit_mps = 0.0;
    int waypoint = -1;  ///< the waypoint anchored here, or -1
  };
  /// Constant acceleration (a rest when speed and acceleration are 0) from t0 for duration.
  struct Cell {
    double t0_s = 0.0;
    double s0_m = 0.0;
    double v0_mps = 0.0;
    double a_mps2 = 0.0;
    double duration_s = 0.0;
  };

  std::vector<Node> BuildGrid(const RoutePath& path, const std::vector<RouteWaypoint>& route,
                              const ProfileLimits& limits) const;
  void AddCell(double s0_m, double v0_mps, double a_mps2, double duration_s);

  std::vector<Cell> cells_;
  std::vector<double> anchor_time_s_;
  std::vector<PlanDwell> stop_dwells_;
};

/// Speed limit of each leg (waypoint i to i+1): the faster of its two waypoints' speeds, so the platform
/// passes waypoint i at (at most) speed_mps and changes speed between waypoints at the acceleration bound.
std::vector<double> LegSpeedLimits(const std::vector<RouteWaypoint>& route);

}  // namespace pgff::sim::detail
