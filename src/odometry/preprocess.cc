#include "pgff/odometry/preprocess.h"

#include <cmath>
#include <unordered_set>

namespace pgff {

namespace {

struct VoxelKeyHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return static_cast<std::size_t>(k.x()) * 73856093u ^ static_cast<std::size_t>(k.y()) * 19349669u ^
           static_cast<std::size_t>(k.z()) * 83492791u;
  }
};
struct VoxelKeyEqual {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

}  // namespace

void CorrectElevation(Scan& scan, double correction_deg) {
  if (correction_deg == 0.0) return;
  const double c = std::cos(correction_deg * M_PI / 180.0), s = std::sin(correction_deg * M_PI / 180.0);
  for (Eigen::Vector3f& p : scan.points_lidar) {
    const double x = p.x(), y = p.y(), z = p.z();
    const double h = std::hypot(x, y);  // horizontal range
    if (!(h > 0.0)) continue;
    const double h_new = h * c - z * s, z_new = h * s + z * c;  // (h, z) turned by the correction
    p = Eigen::Vector3f(static_cast<float>(x * h_new / h), static_cast<float>(y * h_new / h),
                        static_cast<float>(z_new));
  }
}

RangeFilterStats FilterRange(Scan& scan, double blind_m, double max_range_m) {
  RangeFilterStats stats;
  stats.input = scan.Size();
  std::vector<bool> keep(scan.Size());
  const double blind2 = blind_m * blind_m, max2 = max_range_m * max_range_m;
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    const Eigen::Vector3f& p = scan.points_lidar[i];
    if (!p.allFinite()) {
      ++stats.non_finite;
      continue;
    }
    const double r2 = p.cast<double>().squaredNorm();
    if (r2 < blind2) {
      ++stats.too_close;
    } else if (r2 > max2) {
      ++stats.too_far;
    } else {
      keep[i] = true;
    }
  }
  scan.Filter(keep);
  stats.kept = scan.Size();
  return stats;
}

std::vector<std::size_t> VoxelDownsampleIndices(const std::vector<Eigen::Vector3f>& points, double voxel_size_m) {
  std::vector<std::size_t> kept;
  kept.reserve(points.size() / 4 + 1);
  if (voxel_size_m <= 0.0) {
    for (std::size_t i = 0; i < points.size(); ++i) kept.push_back(i);
    return kept;
  }
  std::unordered_set<Eigen::Vector3i, VoxelKeyHash, VoxelKeyEqual> occupied;
  occupied.reserve(points.size());
  const double inv = 1.0 / voxel_size_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i key = (points[i].cast<double>() * inv).array().floor().cast<int>();
    if (occupied.insert(key).second) kept.push_back(i);
  }
  return kept;
}

void KeepEveryNth(Scan& scan, int stride) {
  if (stride <= 1) return;
  std::vector<bool> keep(scan.Size());
  for (std::size_t i = 0; i < scan.Size(); i += static_cast<std::size_t>(stride)) keep[i] = true;
  scan.Filter(keep);
}

}  // namespace pgff
