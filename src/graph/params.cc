#include "pgff/graph/params.h"

namespace pgff {

ValidationErrors KeyframeParams::Validate() const {
  ValidationErrors e;
  RequirePositive(e, distance_m, "distance_m");
  RequireInRange(e, angle_deg, 0.1, 180.0, "angle_deg");
  RequireInRange(e, scan_voxel_size_m, 0.0, 5.0, "scan_voxel_size_m");
  return e;
}

ValidationErrors PoseGraphParams::Validate() const {
  ValidationErrors e;
  RequireOneOf(e, loop_loss, {"cauchy", "huber", "none"}, "loop_loss");
  RequirePositive(e, loop_loss_scale, "loop_loss_scale");
  RequireInRange(e, max_iterations, 1, 10000, "max_iterations");
  return e;
}

}  // namespace pgff
