// Streaming voxel averaging with bounded memory: one accumulator per occupied voxel (centroid, and the
// mean of each attribute channel over the points where it is known), stored as arrays behind a key ->
// slot hash. Coarsening doubles the voxel size and merges the 2x2x2 children exactly, so the result equals
// averaging directly at the coarser size (up to float rounding).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "pgff/graph/voxel_key.h"

namespace pgff {

class VoxelAccumulator {
 public:
  static constexpr int kMaxChannels = 8;

  /// num_channels attribute channels (each may stay unused).
  VoxelAccumulator(double voxel_size_m, int num_channels);

  /// Adds a world point with channel values (NaN = unknown; absent channels may be passed as NaN).
  /// Returns false (nothing added) for a non-finite point or one beyond the key range.
  bool Add(const Eigen::Vector3d& p_world, const std::array<float, kMaxChannels>& channels);
  /// Doubles the voxel size, merging voxels.
  void Coarsen();

  std::size_t NumVoxels() const { return count_.size(); }
  double voxel_size_m() const { return voxel_size_m_; }
  /// Voxel slots in increasing key order (deterministic output order).
  std::vector<std::uint32_t> SlotsInKeyOrder() const;
  Eigen::Vector3d Centroid(std::uint32_t slot) const;
  /// Mean of the channel over the voxel's points where it was known; NaN when it never was.
  float ChannelMean(std::uint32_t slot, int channel) const;
  bool ChannelUsed(int channel) const { return used_[static_cast<std::size_t>(channel)]; }
  /// Approximate heap bytes (arrays plus hash nodes).
  std::size_t BytesUsed() const;
  void Clear();

 private:
  std::uint32_t SlotFor(VoxelKey key);
  void Merge(std::uint32_t slot, const Eigen::Vector3f& offset_mean, std::uint32_t n,
             const std::array<float, kMaxChannels>& means, const std::array<std::uint32_t, kMaxChannels>& known);

  double voxel_size_m_;
  int num_channels_;
  std::unordered_map<VoxelKey, std::uint32_t> slots_;
  std::vector<VoxelKey> keys_;
  std::vector<Eigen::Vector3f> offset_mean_;  ///< centroid relative to the voxel corner: float stays exact
  std::vector<std::uint32_t> count_;
  std::array<std::vector<float>, kMaxChannels> mean_;
  std::array<std::vector<std::uint32_t>, kMaxChannels> known_;
  std::array<bool, kMaxChannels> used_{};
};

}  // namespace pgff
