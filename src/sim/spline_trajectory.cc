#include "pgff/sim/spline_trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "pgff/common/error.h"
#include "pgff/lie/so3.h"

namespace pgff::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double Unwrap(double angle_rad, double previous_rad) {
  return previous_rad + std::remainder(angle_rad - previous_rad, 2.0 * std::numbers::pi);
}

// Seconds since the first stamp; the stamps must exist and increase strictly.
std::vector<double> RelativeTimes(const Trajectory& poses) {
  if (poses.Size() < 2 || poses.stamps_ns.size() != poses.Size()) {
    throw InputError(fmt::format("FromPoses needs >= 2 poses with one stamp each (got {} poses, {} stamps)",
                                 poses.Size(), poses.stamps_ns.size()));
  }
  std::vector<double> times_s(poses.Size());
  for (std::size_t k = 0; k < poses.Size(); ++k) {
    if (k > 0 && poses.stamps_ns[k] <= poses.stamps_ns[k - 1]) {
      throw InputError(fmt::format("FromPoses: stamp of pose {} does not increase ({} ns after {} ns)", k,
                                   poses.stamps_ns[k], poses.stamps_ns[k - 1]));
    }
    times_s[k] = NsToSeconds(poses.stamps_ns[k] - poses.stamps_ns.front());
  }
  return times_s;
}

// Roll, pitch, yaw of every pose with roll and yaw unwrapped along the sequence.
std::vector<Eigen::Vector3d> UnwrappedRollPitchYaw(const Trajectory& poses, double max_abs_pitch_deg) {
  std::vector<Eigen::Vector3d> rpy_rad(poses.Size());
  for (std::size_t k = 0; k < poses.Size(); ++k) {
    Eigen::Vector3d rpy = lie::RollPitchYawFromRotation(poses.poses[k].linear());
    if (std::abs(rpy.y()) * kRadToDeg > max_abs_pitch_deg) {
      throw InputError(
          fmt::format("FromPoses: pose {} has pitch {:.1f} deg (limit {} deg): is the world z up?", k,
                      rpy.y() * kRadToDeg, max_abs_pitch_deg));
    }
    if (k > 0) {
      rpy.x() = Unwrap(rpy.x(), rpy_rad[k - 1].x());
      rpy.z() = Unwrap(rpy.z(), rpy_rad[k - 1].z());
    }
    rpy_rad[k] = rpy;
  }
  return rpy_rad;
}

}  // namespace

ValidationErrors PoseSplineParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, knot_spacing_s, 0.005, 5.0, "knot_spacing_s");
  RequireInRange(e, smoothing_weight, 1e-9, 1e9, "smoothing_weight");
  RequireInRange(e, max_abs_pitch_deg, 1.0, 89.0, "max_abs_pitch_deg");
  return e;
}

Eigen::Vector3d OmegaBodyFromEulerRates(const Eigen::Vector3d& rpy_rad,
                                        const Eigen::Vector3d& rpy_rate_rad_s) {
  // omega_body = r' e_x + Rx(r)^T p' e_y + Rx(r)^T Ry(p)^T y' e_z for R = Rz(y) Ry(p) Rx(r).
  const double sr = std::sin(rpy_rad.x()), cr = std::cos(rpy_rad.x());
  const double sp = std::sin(rpy_rad.y()), cp = std::cos(rpy_rad.y());
  const double dr = rpy_rate_rad_s.x(), dp = rpy_rate_rad_s.y(), dy = rpy_rate_rad_s.z();
  return {dr - dy * sp, dp * cr + dy * sr * cp, -dp * sr + dy * cr * cp};
}

SplineTrajectory::SplineTrajectory(UniformCubicBSpline position_world, UniformCubicBSpline rpy_rad)
    : position_world_(std::move(position_world)), rpy_rad_(std::move(rpy_rad)) {
  PGFF_CHECK(StartTime() < EndTime(), "position and Euler-angle splines do not overlap in time");
}

double SplineTrajectory::StartTime() const {
  return std::max(position_world_.StartTime(), rpy_rad_.StartTime());
}

double SplineTrajectory::EndTime() const {
  return std::min(position_world_.EndTime(), rpy_rad_.EndTime());
}

BodyKinematics SplineTrajectory::Evaluate(double t_s) const {
  const double t = std::clamp(t_s, StartTime(), EndTime());
  const CurvePoint p = position_world_.Evaluate(t);
  const CurvePoint e = rpy_rad_.Evaluate(t);
  BodyKinematics k;
  k.R_world_body = lie::RotationFromRollPitchYaw(e.value.x(), e.value.y(), e.value.z());
  k.p_world_body = p.value;
  k.v_world_body = p.first;
  k.a_world_body = p.second;
  k.omega_body = OmegaBodyFromEulerRates(e.value, e.first);
  return k;
}

SplineTrajectory SplineTrajectory::FromPoses(const Trajectory& poses, const PoseSplineParams& params) {
  const ValidationErrors errors = params.Validate();
  PGFF_CHECK(errors.empty(), "invalid PoseSplineParams: {}", fmt::join(errors, "; "));
  const std::vector<double> times_s = RelativeTimes(poses);
  std::vector<Eigen::Vector3d> positions(poses.Size());
  for (std::size_t k = 0; k < poses.Size(); ++k) positions[k] = poses.Position(k);
  const std::vector<Eigen::Vector3d> rpy_rad = UnwrappedRollPitchYaw(poses, params.max_abs_pitch_deg);
  return SplineTrajectory(FitCubicBSpline(times_s, positions, params.knot_spacing_s, params.smoothing_weight),
                          FitCubicBSpline(times_s, rpy_rad, params.knot_spacing_s, params.smoothing_weight));
}

}  // namespace pgff::sim
