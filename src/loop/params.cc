#include "pgff/loop/params.h"

namespace pgff {

ValidationErrors ScanContextParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, num_rings, 1, 200, "num_rings");
  RequireInRange(e, num_sectors, 4, 720, "num_sectors");
  RequirePositive(e, max_radius_m, "max_radius_m");
  RequireInRange(e, num_candidates, 1, 1000, "num_candidates");
  RequireInRange(e, exclude_recent_keyframes, 0, 1000000, "exclude_recent_keyframes");
  RequireInRange(e, tau_init, 0.0, 1.0, "tau_init");
  return e;
}

ValidationErrors LoopVerificationParams::Validate() const {
  ValidationErrors e;
  RequireOneOf(e, method, {"gicp", "icp"}, "method");
  RequirePositive(e, max_correspondence_m, "max_correspondence_m");
  RequireInRange(e, min_fitness, 0.0, 1.0, "min_fitness");
  RequirePositive(e, max_rmse_m, "max_rmse_m");
  RequireInRange(e, submap_radius_keyframes, 0, 1000, "submap_radius_keyframes");
  return e;
}

ValidationErrors HypothesisParams::Validate() const {
  ValidationErrors e;
  RequireOneOf(e, mode, {"deferred", "immediate", "off"}, "mode");
  Require(e, tau_commit > 1.0, "tau_commit", fmt::format("must be > 1 (got {})", tau_commit));
  RequireInRange(e, tau_reject, 0.0, 0.5, "tau_reject");
  RequireInRange(e, h_max, 1, 1000, "h_max");
  RequireInRange(e, t_max_frames, 1, 1000000, "t_max_frames");
  return e;
}

}  // namespace pgff
