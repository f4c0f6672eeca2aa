#include "pgff/odometry/params.h"

namespace pgff {

ValidationErrors PreprocessParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, voxel_size_m, 0.0, 10.0, "voxel_size_m");
  RequireInRange(e, point_stride, 1, 100, "point_stride");
  RequireInRange(e, elevation_correction_deg, -5.0, 5.0, "elevation_correction_deg");
  RequireSpelled(e, deskew, "deskew");
  RequireSpelled(e, missing_time, "missing_time");
  return e;
}

ValidationErrors IekfParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, max_iterations, 1, 100, "max_iterations");
  RequirePositive(e, convergence_eps, "convergence_eps");
  RequirePositive(e, plane_threshold_m, "plane_threshold_m");
  RequirePositive(e, point_noise_std_m, "point_noise_std_m");
  RequirePositive(e, max_residual_range_factor, "max_residual_range_factor");
  return e;
}

ValidationErrors GncParams::Validate() const {
  ValidationErrors e;
  RequireSpelled(e, loss, "loss");
  RequirePositive(e, noise_bound_m, "noise_bound_m");
  RequireInRange(e, noise_bound_per_range, 0.0, 1.0, "noise_bound_per_range");
  Require(e, mu_step > 1.0, "mu_step", fmt::format("must be > 1 (got {})", mu_step));
  RequireInRange(e, max_steps, 1, 100, "max_steps");
  RequireInRange(e, guard_min_retained, 0.0, 1.0, "guard_min_retained");
  return e;
}

}  // namespace pgff
