#include "pgff/map/params.h"

namespace pgff {

ValidationErrors LocalMapParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, voxel_size_m, 0.01, 10.0, "voxel_size_m");
  // The per-voxel storage keeps point counts in 16 bits and one block per voxel.
  RequireInRange(e, max_points_per_voxel, 1, 1000, "max_points_per_voxel");
  Require(e, min_point_spacing_m >= 0.0 && min_point_spacing_m < voxel_size_m, "min_point_spacing_m",
          fmt::format("must be in [0, voxel_size_m) (got {})", min_point_spacing_m));
  Require(e, extent_m > voxel_size_m, "extent_m", fmt::format("must exceed voxel_size_m (got {})", extent_m));
  RequireInRange(e, knn, 3, 50, "knn");
  RequirePositive(e, max_neighbour_distance_m, "max_neighbour_distance_m");
  RequireInRange(e, min_plane_spread_ratio, 0.0, 1.0, "min_plane_spread_ratio");
  return e;
}

}  // namespace pgff
