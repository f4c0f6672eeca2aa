// The simulator's C2 trajectory: a uniform cubic B-spline on the position and one on the Euler angles
// (roll, pitch, yaw; R_world_body = Rz(yaw) Ry(pitch) Rx(roll)), built from a route (procedural motion) or
// fitted to a real pose sequence. Euler angles rather than a cumulative SO(3) spline because the platforms
// simulated (people, cars) stay far from pitch = +-90 deg, and then every derivative is exact and cheap.
#pragma once

#include <vector>

#include "pgff/common/params.h"
#include "pgff/common/rng.h"
#include "pgff/common/trajectory.h"
#include "pgff/sim/continuous_trajectory.h"
#include "pgff/sim/cubic_bspline.h"
#include "pgff/sim/route_params.h"
#include "pgff/sim/world.h"

namespace pgff::sim {

/// Fit of a pose sequence (FromPoses): penalised least squares, not interpolation, because real ground
/// truth (KITTI: GNSS/INS at 10 Hz) carries jitter that an interpolating spline would turn into
/// accelerations and angular rates no vehicle produces. Defaults on KITTI 00: residuals rms 7 mm, p99 2.8 cm,
/// up to 11 cm at the ground truth's few kinks (GNSS/INS corrections), |a| p99 4.2 m/s^2.
struct PoseSplineParams {
  double knot_spacing_s = 0.1;  ///< s; knots of both splines
  /// Weight of the squared second differences of the control points (m^2 or rad^2) against the squared
  /// residuals at the poses; with 0.1 s knots, 1 m/s^2 of acceleration is a 1 cm second difference.
  double smoothing_weight = 1.0;
  double max_abs_pitch_deg = 80.0;  ///< poses beyond this throw: the world is not z up (Euler singularity)

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("knot_spacing_s", knot_spacing_s, "s", "knot spacing of the position and Euler-angle splines");
    v("smoothing_weight", smoothing_weight, "", "weight of second differences against pose residuals");
    v("max_abs_pitch_deg", max_abs_pitch_deg, "deg", "largest |pitch| accepted in the pose sequence");
  }
};

/// When the route trajectory passes its waypoints and where it stands still (FromRoute).
struct RouteTiming {
  struct Stop {
    int waypoint = 0;      ///< index into the route
    double start_s = 0.0;  ///< the body is exactly at rest on [start_s, end_s]
    double end_s = 0.0;    ///< end_s - start_s = the waypoint's stop_duration_s
  };
  std::vector<double> waypoint_time_s;  ///< closest approach to each waypoint (arrival for stops)
  std::vector<Stop> stops;
};

class SplineTrajectory final : public ContinuousTrajectory {
 public:
  /// position_world: p_world_body(t), m; rpy_rad: (roll, pitch, yaw)(t), rad, unwrapped. The trajectory is
  /// defined where both are.
  SplineTrajectory(UniformCubicBSpline position_world, UniformCubicBSpline rpy_rad);

  /// Procedural motion along the waypoints (route_params.h): starts and ends at rest, time 0 = start.
  /// The route must pass ValidateRoute and params Validate() (checked: a failure is the caller's bug).
  static SplineTrajectory FromRoute(const std::vector<RouteWaypoint>& route,
                                    const RouteTrajectoryParams& params, Rng& rng,
                                    RouteTiming* timing = nullptr);

  /// C2 fit of T_world_body at the poses' stamps (required, increasing), time 0 = the first stamp. The
  /// world must be z up (|pitch| below params.max_abs_pitch_deg, else pgff::InputError).
  static SplineTrajectory FromPoses(const Trajectory& poses, const PoseSplineParams& params = {});

  double StartTime() const override;
  double EndTime() const override;
  BodyKinematics Evaluate(double t_s) const override;

  const UniformCubicBSpline& PositionSpline() const { return position_world_; }
  const UniformCubicBSpline& RpySpline() const { return rpy_rad_; }

 private:
  UniformCubicBSpline position_world_;
  UniformCubicBSpline rpy_rad_;
};

/// Empty when FromRoute accepts the route, else "route[i]: what is wrong" lines: >= 2 waypoints, distinct
/// horizontally, legs below 45 deg of slope, no turn sharper than 179 deg, speeds in [0, 60] m/s, not all 0.
ValidationErrors ValidateRoute(const std::vector<RouteWaypoint>& route);

/// omega_body of R = Rz(yaw) Ry(pitch) Rx(roll) from the Euler angles and their rates (rad, rad/s):
/// omega_body = [r' - y' sin p;  p' cos r + y' sin r cos p;  -p' sin r + y' cos r cos p].
Eigen::Vector3d OmegaBodyFromEulerRates(const Eigen::Vector3d& rpy_rad,
                                        const Eigen::Vector3d& rpy_rate_rad_s);

}  // namespace pgff::sim
