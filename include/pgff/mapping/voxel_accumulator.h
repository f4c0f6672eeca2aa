// Streaming voxel averaging with bounded memory: one accumulator per occupied voxel (centroid, and the
// mean of each attribute channel over the points where it is known), stored as arrays behind a key ->
// slot hash. Coarsening doubles the voxel size and merges the 2x2x2 children exactly, so the result equals
// averaging directly at the coarser size (up to float rounding).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "pgff/graph/voxel_key.h"

namespace pgff {

/// VoxelKey -> slot, open addressing with linear probing (load <= 1/2, power-of-two capacity, key and
/// slot in one cell so that a lookup is one cache miss). About twice as fast and half the memory of
/// std::unordered_map at the 10M-voxel sizes of a global map.
class VoxelSlotTable {
 public:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;

  /// The slot of key, inserting next_slot when absent (inserted tells which).
  std::uint32_t FindOrInsert(VoxelKey key, std::uint32_t next_slot, bool& inserted);
  std::size_t Size() const { return size_; }
  std::size_t BytesUsed() const { return cells_.capacity() * sizeof(Cell); }
  void Reserve(std::size_t n);

 private:
  struct Cell {
    VoxelKey key = 0;
    std::uint32_t slot = kEmpty;  ///< kEmpty marks a free cell
  };
  static std::uint64_t Mix(VoxelKey key);  ///< splitmix64 finaliser: packed keys are far from uniform
  void Grow();

  std::vector<Cell> cells_;
  std::size_t size_ = 0;
};

class VoxelAccumulator {
 public:
  static constexpr int kMaxChannels = 5;

  /// num_channels attribute channels (each may stay unused).
  VoxelAccumulator(double voxel_size_m, int num_channels);

  /// Adds a world point with channel values (NaN = unknown; absent channels may be passed as NaN).
  /// Returns false (nothing added) for a non-finite point or one beyond the key range.
  bool Add(const Eigen::Vector3d& p_world, const std::array<float, kMaxChannels>& channels);
  /// Doubles the voxel size, merging voxels.
  void Coarsen();

  std::size_t NumVoxels() const { return voxels_.size(); }
  double voxel_size_m() const { return voxel_size_m_; }
  /// Voxel slots in increasing key order (deterministic output order).
  std::vector<std::uint32_t> SlotsInKeyOrder() const;
  Eigen::Vector3d Centroid(std::uint32_t slot) const;
  /// Mean of the channel over the voxel's points where it was known; NaN when it never was.
  float ChannelMean(std::uint32_t slot, int channel) const;
  /// Whether any point had a value of the channel.
  bool ChannelUsed(int channel) const { return used_[static_cast<std::size_t>(channel)]; }
  /// Heap bytes (voxel array plus hash table, capacities).
  std::size_t BytesUsed() const;
  void Clear();

 private:
  /// One cache line per voxel: Add and ToCloud touch one line, not one per channel array.
  struct Voxel {
    VoxelKey key = 0;
    Eigen::Vector3f offset_mean =
        Eigen::Vector3f::Zero();  ///< centroid from the voxel corner: float is exact
    std::uint32_t count = 0;
    std::array<float, kMaxChannels> mean{};
    std::array<std::uint32_t, kMaxChannels> known{};
  };

  Voxel& VoxelFor(VoxelKey key);
  void Merge(Voxel& v, const Eigen::Vector3f& offset_mean, std::uint32_t n,
             const std::array<float, kMaxChannels>& means,
             const std::array<std::uint32_t, kMaxChannels>& known);

  double voxel_size_m_;
  int num_channels_;
  VoxelSlotTable slots_;
  std::vector<Voxel> voxels_;
  std::array<bool, kMaxChannels> used_{};
};

}  // namespace pgff
