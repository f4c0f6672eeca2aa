// Voxel -> slot lookup for LocalMap, in two levels: a VoxelHashIndex over blocks of 4 x 4 x 4 voxels
// (2 m at 0.5 m voxels), and a dense array of 64 slot numbers per block. The 27 voxels around a query
// fall in 1-8 (typically 2-3) blocks, so a k-NN query makes a few hash probes into a small, cache-resident
// table instead of one random probe per voxel, and an empty neighbour costs one array read.
// Like VoxelHashIndex, its layout depends only on the sequence of inserts and erases.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pgff/map/voxel_hash_index.h"

namespace pgff {

class VoxelBlockIndex {
 public:
  static constexpr std::uint32_t kNotFound = VoxelHashIndex::kNotFound;
  static constexpr int kBlockBits = 2;
  static constexpr int kBlockSide = 1 << kBlockBits;
  static constexpr int kCellsPerBlock = kBlockSide * kBlockSide * kBlockSide;

  /// Voxels whose coordinates lie in VoxelHashIndex's range.
  static bool InRange(const Eigen::Vector3i& voxel) { return VoxelHashIndex::InRange(voxel); }

  /// Block of a voxel (floor division: >> on negative ints rounds towards -inf since C++20).
  static Eigen::Vector3i BlockOf(const Eigen::Vector3i& voxel) {
    return {voxel.x() >> kBlockBits, voxel.y() >> kBlockBits, voxel.z() >> kBlockBits};
  }
  static int CellOf(const Eigen::Vector3i& voxel) {
    constexpr int m = kBlockSide - 1;
    return (voxel.x() & m) | ((voxel.y() & m) << kBlockBits) | ((voxel.z() & m) << (2 * kBlockBits));
  }

  /// The cells of a block (kCellsPerBlock slot numbers, kNotFound when empty), or nullptr when the block
  /// holds no voxel. Valid until the next Insert or Erase.
  const std::uint32_t* Block(const Eigen::Vector3i& block) const {
    const std::uint32_t b = blocks_.Find(VoxelHashIndex::Key(block));
    return b == kNotFound ? nullptr : cells_.data() + std::size_t{b} * kCellsPerBlock;
  }
  /// Which cells of the block whose cells Block() returned hold a voxel: bit CellOf(voxel).
  std::uint64_t Occupancy(const std::uint32_t* cells) const {
    return occupancy_[static_cast<std::size_t>(cells - cells_.data()) / kCellsPerBlock];
  }
  /// The slot of an in-range voxel, or kNotFound.
  std::uint32_t Find(const Eigen::Vector3i& voxel) const {
    const std::uint32_t* cells = Block(BlockOf(voxel));
    return cells == nullptr ? kNotFound : cells[CellOf(voxel)];
  }
  /// The block's number (dense, < BlockCapacity(); reused after the block empties), or kNotFound when
  /// the block holds no voxel: an index for per-block tables kept next to this one (LocalMap's counts).
  std::uint32_t BlockNumber(const Eigen::Vector3i& block) const {
    return blocks_.Find(VoxelHashIndex::Key(block));
  }
  /// One more than the largest block number handed out so far.
  std::size_t BlockCapacity() const { return occupied_.size(); }
  /// Stores voxel -> slot; the voxel must be in range and absent.
  void Insert(const Eigen::Vector3i& voxel, std::uint32_t slot);
  /// Removes the voxel; returns whether it was present.
  bool Erase(const Eigen::Vector3i& voxel);

  std::size_t Size() const { return size_; }
  void Clear();

 private:
  VoxelHashIndex blocks_;                // block coordinates -> block number
  std::vector<std::uint32_t> cells_;     // kCellsPerBlock per block number
  std::vector<std::uint16_t> occupied_;  // voxels per block number
  std::vector<std::uint64_t> occupancy_;  // per block number: bit CellOf of each voxel it holds
  std::vector<std::uint32_t> free_blocks_;
  std::size_t size_ = 0;
};

}  // namespace pgff
