// Integer voxel coordinates packed into one 64-bit key whose unsigned order is (ix, iy, iz)
// lexicographic, so sorting by key gives a deterministic, spatially coherent point order. Shared by the
// keyframe scans and the global map (mapping).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>

namespace pgff {

/// 21 bits per axis: +-2^20 voxels, i.e. +-104 km at 0.1 m.
inline constexpr int kVoxelKeyBits = 21;
inline constexpr std::int64_t kVoxelKeyHalfRange = std::int64_t{1} << (kVoxelKeyBits - 1);

using VoxelKey = std::uint64_t;

/// Packs (ix, iy, iz); nullopt when an index is outside [-2^20, 2^20).
inline std::optional<VoxelKey> PackVoxelKey(const Eigen::Matrix<std::int64_t, 3, 1>& index) {
  VoxelKey key = 0;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t biased = index[a] + kVoxelKeyHalfRange;
    if (biased < 0 || biased >= 2 * kVoxelKeyHalfRange) return std::nullopt;
    key = (key << kVoxelKeyBits) | static_cast<VoxelKey>(biased);
  }
  return key;
}

inline Eigen::Matrix<std::int64_t, 3, 1> UnpackVoxelKey(VoxelKey key) {
  Eigen::Matrix<std::int64_t, 3, 1> index;
  const VoxelKey mask = (VoxelKey{1} << kVoxelKeyBits) - 1;
  for (int a = 2; a >= 0; --a) {
    index[a] = static_cast<std::int64_t>(key & mask) - kVoxelKeyHalfRange;
    key >>= kVoxelKeyBits;
  }
  return index;
}

/// Voxel index of p (floor(p / voxel_size)); nullopt for non-finite points or beyond the key range.
inline std::optional<Eigen::Matrix<std::int64_t, 3, 1>> VoxelIndex(const Eigen::Vector3d& p,
                                                                   double voxel_size) {
  Eigen::Matrix<std::int64_t, 3, 1> index;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(p[a] / voxel_size);
    if (!std::isfinite(f) || std::abs(f) > static_cast<double>(kVoxelKeyHalfRange)) return std::nullopt;
    index[a] = static_cast<std::int64_t>(f);
  }
  return index;
}

}  // namespace pgff
