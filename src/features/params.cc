#include "pgff/features/params.h"

namespace pgff {

ValidationErrors SurpriseParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, k, 3, 200, "k");
  RequireInRange(e, voxel_size_m, 0.01, 10.0, "voxel_size_m");
  RequireInRange(e, region_radius_voxels, 0, 20, "region_radius_voxels");
  Require(e, alpha_s >= 0.0, "alpha_s", fmt::format("must be >= 0 (got {})", alpha_s));
  RequirePositive(e, sigma_r_voxels, "sigma_r_voxels");
  RequireInRange(e, epsilon, 1e-15, 1e-1, "epsilon");
  RequirePositive(e, neighbour_radius_m, "neighbour_radius_m");
  RequireSpelled(e, neighbourhood, "neighbourhood");
  RequireInRange(e, cell_size_m, 0.01, 10.0, "cell_size_m");
  RequireInRange(e, map_refresh_ratio, 0.0, 1.0, "map_refresh_ratio");
  Require(e, neighbourhood != SurpriseNeighbourhood::kMap || region_radius_voxels < 4, "region_radius_voxels",
          fmt::format("must be < 4 with neighbourhood: map (got {})", region_radius_voxels));
  return e;
}

ValidationErrors ConsensusParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, num_particles, 1, 10000, "num_particles");
  RequirePositive(e, tau_c_m, "tau_c_m");
  RequirePositive(e, beta, "beta");
  RequireInRange(e, gamma, 0.0, 1.0, "gamma");
  RequirePositive(e, sigma_d_m, "sigma_d_m");
  Require(e, s_min >= 0.0, "s_min", fmt::format("must be >= 0 (got {})", s_min));
  Require(e, eta >= 0.0, "eta", fmt::format("must be >= 0 (got {})", eta));
  RequireInRange(e, m_min, 1, 10000, "m_min");
  Require(e, m_max >= m_min, "m_max", fmt::format("must be >= m_min = {} (got {})", m_min, m_max));
  Require(e, kappa >= 0.0, "kappa", fmt::format("must be >= 0 (got {})", kappa));
  RequireInRange(e, lazy_fraction, 0.0, 1.0, "lazy_fraction");
  RequireSpelled(e, skipped_consensus, "skipped_consensus");
  RequireInRange(e, min_frame_consensus, 0.0, 1.0, "min_frame_consensus");
  RequireSpelled(e, ablation, "ablation");
  RequirePositive(e, fixed_jitter_rot_rad, "fixed_jitter_rot_rad");
  RequirePositive(e, fixed_jitter_pos_m, "fixed_jitter_pos_m");
  return e;
}

ValidationErrors DegeneracyParams::Validate() const {
  ValidationErrors e;
  RequireSpelled(e, mode, "mode");
  RequireInRange(e, weak_ratio, 1e-6, 1.0, "weak_ratio");
  RequireInRange(e, min_planarity, 0.0, 1.0, "min_planarity");
  return e;
}

}  // namespace pgff
