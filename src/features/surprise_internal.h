// Internals of the surprise (surprise.cc, surprise_cells.cc): voxel tables and their block-wise traversal.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "pgff/features/surprise.h"
#include "pgff/map/voxel_block_index.h"

namespace pgff::surprise_internal {

/// Voxel -> dense slot number in first-seen order, for per-voxel tables.
struct VoxelSlots {
  VoxelBlockIndex index;
  std::vector<Eigen::Vector3i> voxels;  ///< by slot

  /// The voxel's slot; a new one (the last) when it was absent. v must be in VoxelBlockIndex's range.
  std::uint32_t SlotOf(const Eigen::Vector3i& v) {
    std::uint32_t slot = index.Find(v);
    if (slot == VoxelBlockIndex::kNotFound) {
      slot = static_cast<std::uint32_t>(voxels.size());
      index.Insert(v, slot);
      voxels.push_back(v);
    }
    return slot;
  }
};

inline Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p, double voxel_m) {
  return (p / voxel_m).array().floor().cast<int>();
}

/// The offset of neighbour n = (dx + 1) * 9 + (dy + 1) * 3 + dz + 1 (0 .. 26) of a voxel or block.
inline Eigen::Vector3i NeighbourOffset(int n) {
  return {n / 9 - 1, n / 3 % 3 - 1, n % 3 - 1};
}

/// Eq 9's Gaussian g of the voxel distance d, by d^2: [d2] = exp(-d2 / (2 sigma_r^2)) for d2 = 0 .. r^2.
inline std::vector<double> GaussianOfSquaredDistance(int r, double sigma_r) {
  std::vector<double> g(static_cast<std::size_t>(r * r + 1));
  for (int d2 = 0; d2 <= r * r; ++d2)
    g[static_cast<std::size_t>(d2)] = std::exp(-d2 / (2.0 * sigma_r * sigma_r));
  return g;
}

/// The ball of eq 9, for r below the block side (it then lies in the 3^3 blocks around the voxel's own),
/// as block masks: [p * 27 + n] has bit bit_of(x, y, z) for each voxel (x, y, z) of neighbour block n
/// (n = (dx + 1) * 9 + (dy + 1) * 3 + dz + 1) within r of the voxel at p = bit_of(position) in the centre
/// block. bit_of numbers the 64 voxels of a block (surprise.cc: x-major, surprise_map.cc: CellOf).
template <class BitOf>
std::vector<std::uint64_t> BallMasks(int r, BitOf&& bit_of) {
  constexpr int side = VoxelBlockIndex::kBlockSide;
  std::vector<std::uint64_t> mask(static_cast<std::size_t>(side * side * side * 27), 0);
  for (int p = 0; p < side * side * side; ++p) {
    const Eigen::Vector3i vp(p % side, p / side % side, p / (side * side));
    for (int n = 0; n < 27; ++n) {
      const Eigen::Vector3i block = NeighbourOffset(n);
      for (int c = 0; c < side * side * side; ++c) {
        const Eigen::Vector3i vc =
            block * side + Eigen::Vector3i(c % side, c / side % side, c / (side * side));
        if ((vc - vp).squaredNorm() <= r * r)
          mask[static_cast<std::size_t>(bit_of(vp) * 27 + n)] |= std::uint64_t{1}
                                                                 << bit_of(vc - block * side);
      }
    }
  }
  return mask;
}

/// The eigenvalue descriptor (eqs 4-6) of a covariance; with `normal`, also its smallest eigenvector.
Descriptor DescriptorOfCovariance(const Eigen::Matrix3d& C, double epsilon, Eigen::Vector3d* normal = nullptr);

/// One block of a VoxelBlockIndex: its cells' slots and which of them hold a voxel (bit CellOf).
struct BlockCells {
  const std::uint32_t* cells = nullptr;
  std::uint64_t occupied = 0;
};
inline BlockCells BlockCellsOf(const VoxelBlockIndex& index, const Eigen::Vector3i& block) {
  const std::uint32_t* cells = index.Block(block);
  return cells == nullptr ? BlockCells{} : BlockCells{cells, index.Occupancy(cells)};
}

/// The voxels of a VoxelSlots table around one block, for a voxel of that block looking at most one block
/// away (a reach below VoxelBlockIndex::kBlockSide): the 3^3 blocks' cells, looked up once.
class NeighbourBlocks {
 public:
  NeighbourBlocks(const VoxelBlockIndex& index, const Eigen::Vector3i& centre_block) : centre_(centre_block) {
    for (int n = 0; n < 27; ++n) {
      near_[n] = BlockCellsOf(index, centre_ + NeighbourOffset(n));
      for (std::uint64_t bits = near_[n].occupied; bits != 0; bits &= bits - 1) {
        const int c = __builtin_ctzll(bits);  // CellOf: x | y << 2 | z << 4
        x_major_[n] |= std::uint64_t{1} << (((c & 3) << 4) | (c & 12) | (c >> 4));
      }
    }
  }
  /// Neighbour block n = (dx + 1) * 9 + (dy + 1) * 3 + dz + 1 of the centre block.
  const BlockCells& Near(int n) const { return near_[n]; }
  /// Its occupancy with bit x << 4 | y << 2 | z per voxel (x, y, z) of the block: ascending bits visit the
  /// voxels x-major, as a loop over x, then y, then z would.
  std::uint64_t XMajorOccupancy(int n) const { return x_major_[n]; }
  /// A block within one block of the centre.
  const BlockCells& Cells(const Eigen::Vector3i& block) const {
    const Eigen::Vector3i d = block - centre_ + Eigen::Vector3i::Ones();
    return near_[d.x() * 9 + d.y() * 3 + d.z()];
  }
  /// The cells of a block within one block of the centre (VoxelBlockIndex::Block).
  const std::uint32_t* Block(const Eigen::Vector3i& block) const { return Cells(block).cells; }
  /// The slot of a voxel within one block of the centre block, or kNotFound.
  std::uint32_t Find(const Eigen::Vector3i& voxel) const {
    const std::uint32_t* cells = Block(VoxelBlockIndex::BlockOf(voxel));
    return cells == nullptr ? VoxelBlockIndex::kNotFound : cells[VoxelBlockIndex::CellOf(voxel)];
  }

 private:
  Eigen::Vector3i centre_;
  std::array<BlockCells, 27> near_{};
  std::array<std::uint64_t, 27> x_major_{};
};

/// f(slot, neighbours) for every slot of the table, block by block in parallel (one NeighbourBlocks per
/// block: one hash probe per block and neighbour block instead of per voxel and neighbour voxel). Each
/// call must write only its slot's outputs; the results do not depend on the threads.
template <class F>
void ForEachSlotByBlock(const VoxelSlots& slots, F&& f) {
  using B = VoxelBlockIndex;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_block(slots.voxels.size());  // (block key, slot)
  for (std::uint32_t slot = 0; slot < slots.voxels.size(); ++slot)
    by_block[slot] = {VoxelHashIndex::Key(B::BlockOf(slots.voxels[slot])), slot};
  std::sort(by_block.begin(), by_block.end());
  std::vector<std::size_t> group_begin;  // runs of one block in by_block
  for (std::size_t k = 0; k < by_block.size(); ++k) {
    if (k == 0 || by_block[k].first != by_block[k - 1].first) group_begin.push_back(k);
  }
  group_begin.push_back(by_block.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, group_begin.size() - 1, 8),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t g = range.begin(); g != range.end(); ++g) {
                        const NeighbourBlocks near(slots.index,
                                                   B::BlockOf(slots.voxels[by_block[group_begin[g]].second]));
                        for (std::size_t k = group_begin[g]; k < group_begin[g + 1]; ++k)
                          f(by_block[k].second, near);
                      }
                    });
}

/// neighbourhood = cells: the descriptors of eq 3-6 (see surprise_cells.cc); isolated[i] = 1 marks points
/// with fewer than 3 points around them; normals (if not null) receives each point's covariance normal.
std::vector<Descriptor> CellDescriptors(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                                        std::vector<std::uint8_t>& isolated, std::vector<Eigen::Vector3d>* normals);

}  // namespace pgff::surprise_internal
