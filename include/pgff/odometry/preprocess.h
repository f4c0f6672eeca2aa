// Scan preprocessing before registration: non-finite and out-of-range points removed (counted), then a
// deterministic voxel downsampling that keeps the first point of each voxel in scan order (KISS-ICP's
// rule), so every kept point keeps its own time, intensity and ring.
#pragma once

#include <cstddef>
#include <vector>

#include "pgff/common/scan.h"

namespace pgff {

struct RangeFilterStats {
  std::size_t input = 0;
  std::size_t non_finite = 0;    ///< NaN or inf coordinates
  std::size_t too_close = 0;     ///< closer than blind_m
  std::size_t too_far = 0;       ///< farther than max_range_m
  std::size_t kept = 0;
};

/// Removes non-finite points and points outside [blind_m, max_range_m] in place.
RangeFilterStats FilterRange(Scan& scan, double blind_m, double max_range_m);

/// Indices of the points kept by a voxel grid of the given size (first point per voxel, in input order).
/// voxel_size_m <= 0 keeps every point.
std::vector<std::size_t> VoxelDownsampleIndices(const std::vector<Eigen::Vector3f>& points, double voxel_size_m);

/// Adds correction_deg to every point's elevation in the LiDAR frame: each point turns in its own vertical
/// plane (range and azimuth kept), as KISS-ICP's KITTI correction turns it about p x z. Points on the z
/// axis are left. 0 leaves the scan untouched.
void CorrectElevation(Scan& scan, double correction_deg);

/// Keeps every stride-th point (stride >= 1) in place.
void KeepEveryNth(Scan& scan, int stride);

}  // namespace pgff
