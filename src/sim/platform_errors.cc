#include "pgff/sim/platform_errors.h"

#include <cmath>
#include <numbers>

#include "pgff/lie/so3.h"

namespace pgff::sim {
namespace {

// A direction uniform on the sphere (normalised Gaussian vector).
Eigen::Vector3d RandomDirection(Rng& rng) {
  Eigen::Vector3d d;
  do {
    const double x = rng.Gaussian(), y = rng.Gaussian(), z = rng.Gaussian();
    d = Eigen::Vector3d(x, y, z);
  } while (d.norm() < 1e-9);
  return d.normalized();
}

}  // namespace

PlatformErrorParams PlatformErrorParams::Off() {
  PlatformErrorParams p;
  p.time_offset = p.extrinsic_error = false;
  p.clock_drift_ppm = p.sweep_stamp_jitter_std_s = 0.0;
  return p;
}

ValidationErrors PlatformErrorParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, time_offset_min_s, 0.0, 0.1, "time_offset_min_s");
  RequireInRange(e, time_offset_max_s, time_offset_min_s, 0.1, "time_offset_max_s");
  RequireInRange(e, extrinsic_rotation_min_deg, 0.0, 10.0, "extrinsic_rotation_min_deg");
  RequireInRange(e, extrinsic_rotation_max_deg, extrinsic_rotation_min_deg, 10.0,
                 "extrinsic_rotation_max_deg");
  RequireInRange(e, extrinsic_translation_min_m, 0.0, 0.5, "extrinsic_translation_min_m");
  RequireInRange(e, extrinsic_translation_max_m, extrinsic_translation_min_m, 0.5,
                 "extrinsic_translation_max_m");
  RequireInRange(e, clock_drift_ppm, 0.0, 1000.0, "clock_drift_ppm");
  RequireInRange(e, sweep_stamp_jitter_std_s, 0.0, 0.05, "sweep_stamp_jitter_std_s");
  return e;
}

PlatformErrorTruth DrawPlatformErrors(const PlatformErrorParams& p, Rng& rng) {
  // Every value is drawn whatever the switches say, so each error does not depend on the others' switches.
  const double offset_s = rng.Uniform(p.time_offset_min_s, p.time_offset_max_s);
  const double offset_sign = rng.Uniform() < 0.5 ? -1.0 : 1.0;
  const double angle_rad =
      rng.Uniform(p.extrinsic_rotation_min_deg, p.extrinsic_rotation_max_deg) * std::numbers::pi / 180.0;
  const Eigen::Vector3d axis = RandomDirection(rng);
  const double length_m = rng.Uniform(p.extrinsic_translation_min_m, p.extrinsic_translation_max_m);
  const Eigen::Vector3d direction = RandomDirection(rng);
  PlatformErrorTruth truth;
  if (p.time_offset) truth.lidar_time_offset_s = offset_sign * offset_s;
  if (p.extrinsic_error) {
    truth.T_nominal_true.linear() = lie::ExpSO3(angle_rad * axis);
    truth.T_nominal_true.translation() = length_m * direction;
  }
  // Drawn after the rest so that switching the varying timing on leaves the constant errors as they were.
  if (p.clock_drift_ppm > 0.0) truth.clock_drift = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * p.clock_drift_ppm * 1e-6;
  truth.sweep_stamp_jitter_std_s = p.sweep_stamp_jitter_std_s;
  return truth;
}

double SweepTimeOffset(const PlatformErrorTruth& truth, double t_s, Rng& rng) {
  double offset_s = truth.lidar_time_offset_s + truth.clock_drift * t_s;
  if (truth.sweep_stamp_jitter_std_s > 0.0) offset_s += rng.Gaussian(0.0, truth.sweep_stamp_jitter_std_s);
  return offset_s;
}

}  // namespace pgff::sim
