#include "pgff/features/surprise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>

#include "pgff/common/error.h"
#include "scan_knn.h"
#include "surprise_internal.h"

namespace pgff {

using namespace surprise_internal;

Descriptor DescriptorFromEigenvalues(double l1, double l2, double l3, double epsilon) {
  const double denominator = l1 + epsilon;
  return Descriptor((l1 - l2) / denominator, (l2 - l3) / denominator, l3 / denominator);  // eqs 4-6
}

double KlSurprise(const Descriptor& a, const Descriptor& abar, double epsilon) {
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    if (a[d] > 0.0) s += a[d] * std::log(a[d] / (abar[d] + epsilon));  // eq 7
  }
  return std::max(0.0, s);
}

namespace {

// The cell edge of the scan's k-NN (scan_knn.h): speed only, the neighbours are exact whatever it is.
// Measured on an HDL-64E frame (BM_SurpriseOneFrame, knn, 1 thread, CPU ms of the whole surprise): 1.5 m
// 10.6, 2 m 9.5, 2.5 m 10.0, 3 m 10.9 (0.5 m-downsampled scans: the 20th neighbour is 1.5 m away on average).
constexpr double kScanKnnCellM = 2.0;

// Eq 8: mean descriptor and count per voxel of delta_v, in slot order; VoxelBlockIndex maps voxel -> slot.
// sum_count[slot] = (sum of the descriptors, count). Eq 9 visits only occupied voxels (the blocks'
// occupancy bits): an empty voxel would add exact zeros, which change no sum.
struct VoxelDescriptorTable {
  VoxelSlots slots;
  std::vector<Eigen::Vector4d> sum_count;
};

// The ball of eq 9: gaussian_of_d2[d2] = exp(-d2 / (2 sigma_r^2)); half_height[(dx + r) * (2r + 1) + dy + r]
// is the largest |dz| with dx^2 + dy^2 + dz^2 <= r^2, -1 outside the disc.
struct RegionBall {
  int r = 0;
  std::vector<double> gaussian_of_d2;
  std::vector<int> half_height;

  RegionBall(int radius, double sigma_r)
      : r(radius), gaussian_of_d2(GaussianOfSquaredDistance(radius, sigma_r)) {
    for (int dx = -r; dx <= r; ++dx) {
      for (int dy = -r; dy <= r; ++dy) {
        int h = -1;
        while (h < r && dx * dx + dy * dy + (h + 1) * (h + 1) <= r * r) ++h;
        half_height.push_back(h);
      }
    }
  }
  int HalfHeight(int dx, int dy) const { return half_height[(dx + r) * (2 * r + 1) + dy + r]; }
};

// The ball of eq 9 as block masks, for r_v below the block side (the ball then lies in the 3^3 blocks
// around the voxel's own): mask[p * 27 + n] has bit x << 4 | y << 2 | z (NeighbourBlocks::XMajorOccupancy)
// for each voxel (x, y, z) of neighbour block n within r_v of the voxel at position p = x << 4 | y << 2 | z
// in the centre block.
struct RegionBallMasks {
  std::vector<std::uint64_t> mask;

  explicit RegionBallMasks(int r)
      : mask(BallMasks(r, [](const Eigen::Vector3i& v) { return (v.x() << 4) | (v.y() << 2) | v.z(); })) {}
};

// The masks of r_v (below the block side), built once per process: the same for every frame.
const RegionBallMasks& BallMasksOf(int r) {
  static std::array<std::once_flag, VoxelBlockIndex::kBlockSide> once;
  static std::array<std::unique_ptr<RegionBallMasks>, VoxelBlockIndex::kBlockSide> masks;
  const auto i = static_cast<std::size_t>(r);
  std::call_once(once[i], [&] { masks[i] = std::make_unique<RegionBallMasks>(r); });
  return *masks[i];
}

// RegionalMean for r_v below the block side: the occupied voxels of the ball are the set bits of each
// neighbour block's occupancy and its ball mask. Blocks are taken in ascending (x, y, z) order and their
// voxels x-major, so the voxels are added in RegionalMean's order: the same sums.
Descriptor RegionalMeanNear(const VoxelDescriptorTable& table, const Eigen::Vector3i& v,
                            const RegionBall& ball, const RegionBallMasks& masks,
                            const NeighbourBlocks& near) {
  constexpr int side = VoxelBlockIndex::kBlockSide;
  const Eigen::Vector3i local = v - VoxelBlockIndex::BlockOf(v) * side;
  const int p = (local.x() << 4) | (local.y() << 2) | local.z();
  Eigen::Vector4d weighted = Eigen::Vector4d::Zero();  // (numerator, denominator)
  for (int n = 0; n < 27; ++n) {
    std::uint64_t bits = near.XMajorOccupancy(n) & masks.mask[static_cast<std::size_t>(p * 27 + n)];
    if (bits == 0) continue;
    const std::uint32_t* cells = near.Near(n).cells;
    const int ox = (n / 9 - 1) * side - local.x(), oy = (n / 3 % 3 - 1) * side - local.y(),
              oz = (n % 3 - 1) * side - local.z();
    for (; bits != 0; bits &= bits - 1) {
      const int c = __builtin_ctzll(bits), x = c >> 4, y = (c >> 2) & 3, z = c & 3;
      const int d2 = (ox + x) * (ox + x) + (oy + y) * (oy + y) + (oz + z) * (oz + z);
      weighted += ball.gaussian_of_d2[d2] * table.sum_count[cells[x | (y << 2) | (z << 4)]];
    }
  }
  return weighted.head<3>() / weighted[3];  // the point's own voxel is always present
}

// Eq 9: Gaussian-weighted, count-weighted mean descriptor over the voxels within r_v of voxel v (a ball).
// The ball's bounding cube is visited block by block (one hash probe per 4^3-voxel block instead of one
// per voxel), and in each (x, y) column only the occupied voxels of the z span inside the ball, found from
// the block's occupancy bits (an empty voxel adds nothing: the sum is the same as over the whole span, in
// the same order). block_of(block) is the block's BlockCells.
template <class BlockOf>
Descriptor RegionalMean(const VoxelDescriptorTable& table, const Eigen::Vector3i& v, const RegionBall& ball,
                        BlockOf&& block_of) {
  using B = VoxelBlockIndex;
  static_assert(B::kBlockSide == 4, "the column masks below assume 4^3-voxel blocks");
  constexpr std::uint64_t kColumn = 0x0001000100010001ull;  // bits CellOf(0, 0, z), z = 0..3
  const int r = ball.r;
  const Eigen::Vector3i lo = v.array() - r, hi = v.array() + r;
  const Eigen::Vector3i block_lo = B::BlockOf(lo), block_hi = B::BlockOf(hi);
  Eigen::Vector4d weighted = Eigen::Vector4d::Zero();  // (numerator, denominator)
  for (int bx = block_lo.x(); bx <= block_hi.x(); ++bx) {
    for (int by = block_lo.y(); by <= block_hi.y(); ++by) {
      for (int bz = block_lo.z(); bz <= block_hi.z(); ++bz) {
        const BlockCells block = block_of(Eigen::Vector3i(bx, by, bz));
        if (block.occupied == 0) continue;
        const Eigen::Vector3i first = Eigen::Vector3i(bx, by, bz) * B::kBlockSide;
        const Eigen::Vector3i from = first.cwiseMax(lo),
                              to = (first.array() + (B::kBlockSide - 1)).matrix().cwiseMin(hi);
        for (int x = from.x(); x <= to.x(); ++x) {
          for (int y = from.y(); y <= to.y(); ++y) {
            const int h = ball.HalfHeight(x - v.x(), y - v.y());
            const int z0 = std::max(from.z(), v.z() - h) - first.z(),
                      z1 = std::min(to.z(), v.z() + h) - first.z();
            if (z0 > z1) continue;
            const int base = (x - first.x()) | ((y - first.y()) << 2);  // CellOf(x, y, first.z())
            std::uint64_t column = (block.occupied >> base) & kColumn & (~std::uint64_t{0} << (16 * z0)) &
                                   ((std::uint64_t{2} << (16 * z1)) - 1);
            const int dxy2 = (x - v.x()) * (x - v.x()) + (y - v.y()) * (y - v.y());
            for (; column != 0; column &= column - 1) {
              const int lz = __builtin_ctzll(column) >> 4;
              const int dz = first.z() + lz - v.z();
              // weight g * count on the voxel's mean: g * sum
              weighted += ball.gaussian_of_d2[dxy2 + dz * dz] * table.sum_count[block.cells[base + 16 * lz]];
            }
          }
        }
      }
    }
  }
  return weighted.head<3>() / weighted[3];  // the point's own voxel is always present
}

// Eq 9 for every voxel of the table, in slot order. When r_v is below the block side, the ball of a voxel
// lies in the 3^3 blocks around its own (ForEachSlotByBlock); the sums run in the same order either way.
std::vector<Descriptor> RegionalMeans(const VoxelDescriptorTable& table, const RegionBall& ball) {
  std::vector<Descriptor> out(table.slots.voxels.size());
  if (ball.r >= VoxelBlockIndex::kBlockSide) {
    const auto cells_of = [&](const Eigen::Vector3i& block) {
      return BlockCellsOf(table.slots.index, block);
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t slot = range.begin(); slot != range.end(); ++slot)
                          out[slot] = RegionalMean(table, table.slots.voxels[slot], ball, cells_of);
                      });
    return out;
  }
  const RegionBallMasks& masks = BallMasksOf(ball.r);
  ForEachSlotByBlock(table.slots, [&](std::uint32_t slot, const NeighbourBlocks& near) {
    out[slot] = RegionalMeanNear(table, table.slots.voxels[slot], ball, masks, near);
  });
  return out;
}

// Eqs 3-6 for every point, neighbours from the scan itself (scan_knn.h: exact k-NN, all points at once).
// Points are independent: the loop runs in parallel and gives the same result whatever the threads.
std::vector<Descriptor> Descriptors(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                                    std::vector<std::uint8_t>& isolated, std::vector<Eigen::Vector3d>* normals) {
  std::vector<Descriptor> out(points.size(), Descriptor(0.0, 0.0, 1.0));
  if (normals != nullptr) normals->assign(points.size(), Eigen::Vector3d::Zero());
  std::fill(isolated.begin(), isolated.end(), 1);  // points the search does not reach (not finite) stay so
  ForEachScanNeighbourhood(
      points, p.k, p.neighbour_radius_m, kScanKnnCellM, [&](std::size_t i, const ScanNeighbourList& near) {
        const int n = near.count;
        if (n < 3) return;  // no local geometry: counted as scatter, its S is 0
        isolated[i] = 0;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int j = 0; j < n; ++j) mean += points[near.index[j]];
        mean /= n;
        Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // eq 3
        for (int j = 0; j < n; ++j)
          C.noalias() += (points[near.index[j]] - mean) * (points[near.index[j]] - mean).transpose();
        out[i] = DescriptorOfCovariance(C / n, p.epsilon, normals != nullptr ? &(*normals)[i] : nullptr);
      });
  return out;
}

}  // namespace

SurpriseResult ComputeSurprise(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                               bool with_normals) {
  PGFF_CHECK(p.neighbourhood != SurpriseNeighbourhood::kMap,
             "ComputeSurprise has no map: neighbourhood = map is MapSurprise's (surprise_map.h)");
  SurpriseResult r;
  std::vector<std::uint8_t> isolated(points.size(), 0);
  std::vector<Eigen::Vector3d>* normals = with_normals ? &r.normals : nullptr;
  r.descriptors = p.neighbourhood == SurpriseNeighbourhood::kCells ? CellDescriptors(points, p, isolated, normals)
                                                                   : Descriptors(points, p, isolated, normals);
  r.points_without_neighbours = static_cast<std::size_t>(std::count(isolated.begin(), isolated.end(), 1));
  VoxelDescriptorTable table;
  std::vector<std::uint32_t> slot_of(points.size(), VoxelBlockIndex::kNotFound);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i v = VoxelOf(points[i], p.voxel_size_m);
    if (!VoxelBlockIndex::InRange(v)) continue;  // beyond +-2^20 voxels (or not finite): S = 0
    const std::uint32_t slot = table.slots.SlotOf(v);
    if (slot == table.sum_count.size()) table.sum_count.push_back(Eigen::Vector4d::Zero());
    table.sum_count[slot].head<3>() += r.descriptors[i];
    table.sum_count[slot][3] += 1.0;
    slot_of[i] = slot;
  }
  const RegionBall ball(p.region_radius_voxels, p.sigma_r_voxels);
  const std::vector<Descriptor> regional_of_slot = RegionalMeans(table, ball);
  r.regional.resize(points.size());
  r.surprise.resize(points.size());
  r.weight.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool usable = !isolated[i] && slot_of[i] != VoxelBlockIndex::kNotFound;
    r.regional[i] =
        slot_of[i] != VoxelBlockIndex::kNotFound ? regional_of_slot[slot_of[i]] : r.descriptors[i];
    r.surprise[i] = usable ? KlSurprise(r.descriptors[i], r.regional[i], p.epsilon) : 0.0;
    r.weight[i] = 1.0 + p.alpha_s * r.surprise[i];  // eq 10
  }
  return r;
}

}  // namespace pgff
