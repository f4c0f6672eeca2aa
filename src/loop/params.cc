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
  RequireInRange(e, height_offset_m, 0.0, 100.0, "height_offset_m");
  return e;
}

ValidationErrors LoopVerificationParams::Validate() const {
  ValidationErrors e;
  RequireSpelled(e, method, "method");
  RequirePositive(e, max_correspondence_m, "max_correspondence_m");
  RequireInRange(e, min_fitness, 0.0, 1.0, "min_fitness");
  RequirePositive(e, max_rmse_m, "max_rmse_m");
  RequireInRange(e, submap_radius_keyframes, 0, 1000, "submap_radius_keyframes");
  Require(e, coarse_correspondence_m >= max_correspondence_m, "coarse_correspondence_m",
          fmt::format("must be >= max_correspondence_m (got {})", coarse_correspondence_m));
  RequireInRange(e, max_iterations, 1, 1000, "max_iterations");
  RequirePositive(e, voxel_size_m, "voxel_size_m");
  RequirePositive(e, normal_radius_m, "normal_radius_m");
  RequireInRange(e, max_verifications, 1, 1000, "max_verifications");
  RequireInRange(e, information_scale, 1e-6, 1e6, "information_scale");
  RequireInRange(e, rotation_information_scale, 1e-6, 1e6, "rotation_information_scale");
  RequireInRange(e, odometry_gate_fraction, 0.0, 10.0, "odometry_gate_fraction");
  RequireInRange(e, odometry_gate_min_m, 0.0, 1e6, "odometry_gate_min_m");
  RequireInRange(e, odometry_gate_place_radius_m, 0.0, 1e6, "odometry_gate_place_radius_m");
  RequireInRange(e, odometry_gate_min_deg, 0.0, 180.0, "odometry_gate_min_deg");
  RequireInRange(e, odometry_gate_deg_per_100m, 0.0, 180.0, "odometry_gate_deg_per_100m");
  return e;
}

ValidationErrors HypothesisParams::Validate() const {
  ValidationErrors e;
  RequireSpelled(e, mode, "mode");
  Require(e, tau_commit > 1.0, "tau_commit", fmt::format("must be > 1 (got {})", tau_commit));
  RequireInRange(e, tau_reject, 0.0, 0.5, "tau_reject");
  RequireInRange(e, h_max, 1, 1000, "h_max");
  RequireInRange(e, t_max_frames, 1, 1000000, "t_max_frames");
  RequireInRange(e, prior_scale, 0.0, 1.0, "prior_scale");
  RequireInRange(e, prior_min, 0.0, 0.9, "prior_min");
  Require(e, prior_min > tau_reject, "prior_min",
          fmt::format("must be > tau_reject {} (got {})", tau_reject, prior_min));
  RequireInRange(e, prior_odometry_drift_fraction, 0.0, 10.0, "prior_odometry_drift_fraction");
  RequirePositive(e, prior_odometry_min_m, "prior_odometry_min_m");
  RequireSpelled(e, evidence_model, "evidence_model");
  RequirePositive(e, duplicate_distance_m, "duplicate_distance_m");
  RequirePositive(e, duplicate_angle_deg, "duplicate_angle_deg");
  RequireInRange(e, skip_verification_distance_m, 0.0, 1000.0, "skip_verification_distance_m");
  RequireInRange(e, evidence_points, 1, 1000000, "evidence_points");
  RequirePositive(e, evidence_sigma_m, "evidence_sigma_m");
  Require(e, evidence_outlier_range_m > evidence_sigma_m, "evidence_outlier_range_m",
          fmt::format("must be > evidence_sigma_m (got {})", evidence_outlier_range_m));
  RequirePositive(e, evidence_plane_max_distance_m, "evidence_plane_max_distance_m");
  RequireInRange(e, evidence_inlier_fraction, 0.01, 0.99, "evidence_inlier_fraction");
  RequireInRange(e, evidence_chance_fraction, 0.0, 0.99, "evidence_chance_fraction");
  Require(e, evidence_chance_fraction < evidence_inlier_fraction, "evidence_chance_fraction",
          fmt::format("must be < evidence_inlier_fraction (got {})", evidence_chance_fraction));
  Require(e, evidence_weight >= 0.0, "evidence_weight",
          fmt::format("must be >= 0 (got {})", evidence_weight));
  RequireInRange(e, evidence_footprint_m, 0.0, 1000.0, "evidence_footprint_m");
  RequirePositive(e, evidence_region_radius_m, "evidence_region_radius_m");
  RequireInRange(e, evidence_min_covered_points, 0, 1000000, "evidence_min_covered_points");
  return e;
}

}  // namespace pgff
