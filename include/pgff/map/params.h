// Incremental local map (voxel hash with per-voxel plane statistics), FAST-LIO2-like bounds.
#pragma once

#include "pgff/common/params.h"

namespace pgff {

struct LocalMapParams {
  double voxel_size_m = 0.5;      ///< map insertion resolution (FAST-LIO2 filter_size_map)
  int max_points_per_voxel = 20;  ///< density bound
  /// A new point closer than this to a point already in its voxel is dropped (KISS-ICP's rule; its value
  /// sqrt(voxel^2 / max_points) is 0.11 m for the defaults above). 0 keeps every point until the voxel is
  /// full.
  double min_point_spacing_m = 0.1;
  double extent_m = 100.0;                 ///< points farther than this from the sensor are removed
  /// Neighbours for the plane fit. FAST-LIO2's NUM_MATCH_POINTS is 5; 10 with the line test below was
  /// measured better on every simulated sequence tried (20 s mixed HDL-32E, LIO: ATE 0.011 -> 0.003 m,
  /// pose NEES 13493 -> 85; 12 s open VLP-16 driving, LiDAR-only: 0.197 -> 0.016 m), so it is the default;
  /// examples/config/fastlio2-planes.yaml restores FAST-LIO2's plane model exactly.
  int knn = 10;
  double max_neighbour_distance_m = 2.24;  ///< farthest neighbour accepted for a plane (sqrt(5 m^2))
  /// Neighbours that lie along a line (one LiDAR ring on the ground) fit every plane through that line;
  /// FAST-LIO2's esti_plane accepts them and its IMU prior hides the arbitrary normal, but without an IMU
  /// such planes pin the scan to the previous one's rings ("standing still"). A fit is rejected when the
  /// neighbours' middle scatter eigenvalue is below this share of the largest. 0 = FAST-LIO2 (no test).
  double min_plane_spread_ratio = 0.1;

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("voxel_size_m", voxel_size_m, "m", "map voxel size");
    v("max_points_per_voxel", max_points_per_voxel, "points", "points kept per voxel");
    v("min_point_spacing_m", min_point_spacing_m, "m",
      "a new point this close to one in its voxel is dropped");
    v("extent_m", extent_m, "m", "local map radius around the sensor");
    v("knn", knn, "points", "neighbours for the point-to-plane fit");
    v("max_neighbour_distance_m", max_neighbour_distance_m, "m", "farthest neighbour accepted");
    v("min_plane_spread_ratio", min_plane_spread_ratio, "",
      "reject line-like plane neighbourhoods: middle/largest scatter eigenvalue below this (0: off)");
  }
};

}  // namespace pgff
