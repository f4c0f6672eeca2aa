#include "pgff/features/surprise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "pgff/map/local_map.h"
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

// Eq 8: mean descriptor and count per voxel of delta_v, in slot order; VoxelBlockIndex maps voxel -> slot.
// sum_count[slot] = (sum of the descriptors, count); one more zero entry at the end stands for the empty
// voxels, so that eq 9's loop adds it instead of branching (adding exact zeros changes no sum).
struct VoxelDescriptorTable {
  VoxelSlots slots;
  std::vector<Eigen::Vector4d> sum_count;
  std::uint32_t Empty() const { return static_cast<std::uint32_t>(slots.voxels.size()); }
};

// The ball of eq 9: gaussian_of_d2[d2] = exp(-d2 / (2 sigma_r^2)); half_height[(dx + r) * (2r + 1) + dy + r]
// is the largest |dz| with dx^2 + dy^2 + dz^2 <= r^2, -1 outside the disc.
struct RegionBall {
  int r = 0;
  std::vector<double> gaussian_of_d2;
  std::vector<int> half_height;

  RegionBall(int radius, double sigma_r) : r(radius), gaussian_of_d2(radius * radius + 1) {
    for (int d2 = 0; d2 <= r * r; ++d2) gaussian_of_d2[d2] = std::exp(-d2 / (2.0 * sigma_r * sigma_r));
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

// Eq 9: Gaussian-weighted, count-weighted mean descriptor over the voxels within r_v of voxel v (a ball).
// The ball's bounding cube is visited block by block (one hash probe per 4^3-voxel block instead of one
// per voxel), and in each (x, y) column only the z span inside the ball: 123 of the cube's 343 voxels at
// r_v = 3. cells_of(block) is the block's cells (VoxelBlockIndex::Block).
template <class CellsOf>
Descriptor RegionalMean(const VoxelDescriptorTable& table, const Eigen::Vector3i& v, const RegionBall& ball,
                        CellsOf&& cells_of) {
  using B = VoxelBlockIndex;
  const int r = ball.r;
  const Eigen::Vector3i lo = v.array() - r, hi = v.array() + r;
  const Eigen::Vector3i block_lo = B::BlockOf(lo), block_hi = B::BlockOf(hi);
  Eigen::Vector4d weighted = Eigen::Vector4d::Zero();  // (numerator, denominator)
  const std::uint32_t empty = table.Empty();
  for (int bx = block_lo.x(); bx <= block_hi.x(); ++bx) {
    for (int by = block_lo.y(); by <= block_hi.y(); ++by) {
      for (int bz = block_lo.z(); bz <= block_hi.z(); ++bz) {
        const std::uint32_t* cells = cells_of(Eigen::Vector3i(bx, by, bz));
        if (cells == nullptr) continue;
        const Eigen::Vector3i first = Eigen::Vector3i(bx, by, bz) * B::kBlockSide;
        const Eigen::Vector3i from = first.cwiseMax(lo),
                              to = (first.array() + (B::kBlockSide - 1)).matrix().cwiseMin(hi);
        for (int x = from.x(); x <= to.x(); ++x) {
          for (int y = from.y(); y <= to.y(); ++y) {
            const int h = ball.HalfHeight(x - v.x(), y - v.y());
            const int dxy2 = (x - v.x()) * (x - v.x()) + (y - v.y()) * (y - v.y());
            for (int z = std::max(from.z(), v.z() - h); z <= std::min(to.z(), v.z() + h); ++z) {
              const std::uint32_t slot = std::min(cells[B::CellOf({x, y, z})], empty);  // kNotFound: max
              // weight g * count on the voxel's mean: g * sum
              weighted += ball.gaussian_of_d2[dxy2 + (z - v.z()) * (z - v.z())] * table.sum_count[slot];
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
    const auto cells_of = [&](const Eigen::Vector3i& block) { return table.slots.index.Block(block); };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t slot = range.begin(); slot != range.end(); ++slot)
                          out[slot] = RegionalMean(table, table.slots.voxels[slot], ball, cells_of);
                      });
    return out;
  }
  ForEachSlotByBlock(table.slots, [&](std::uint32_t slot, const NeighbourBlocks& near) {
    const auto cells_of = [&](const Eigen::Vector3i& block) { return near.Block(block); };
    out[slot] = RegionalMean(table, table.slots.voxels[slot], ball, cells_of);
  });
  return out;
}

// The scan's own k-NN index. Its voxels hold exactly as many points as the densest one needs: a fixed
// large cap (the first version used 1000) made every frame allocate and clear 12 kB per voxel, which was
// 60 % of the weighting time on HDL-64E scans (perf, issue 5).
LocalMap ScanIndex(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p) {
  LocalMapParams index_params;
  index_params.voxel_size_m = std::max(0.25, p.neighbour_radius_m / 2.0);
  index_params.min_point_spacing_m = 1e-6;
  index_params.extent_m = 1e9;
  VoxelSlots slots;
  std::vector<int> count;
  int densest = 1;
  for (const Eigen::Vector3d& q : points) {
    if (!q.allFinite()) continue;
    const Eigen::Vector3i v = VoxelOf(q, index_params.voxel_size_m);
    if (!VoxelBlockIndex::InRange(v)) continue;  // LocalMap::Insert drops these
    const std::uint32_t slot = slots.SlotOf(v);
    if (slot == count.size()) count.push_back(0);
    densest = std::max(densest, ++count[slot]);
  }
  // A voxel denser than the uint16 count keeps its first 65535 points (never met at scan densities).
  index_params.max_points_per_voxel = std::min(densest, 65535);
  LocalMap index(index_params);
  index.Insert(points);
  return index;
}

// Eqs 3-6 for every point, neighbours from the scan itself. Points are independent: the loop runs in
// parallel and gives the same result whatever the threads.
std::vector<Descriptor> Descriptors(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                                    std::vector<std::uint8_t>& isolated, std::vector<Eigen::Vector3d>* normals) {
  const LocalMap index = ScanIndex(points, p);
  std::vector<Descriptor> out(points.size());
  if (normals != nullptr) normals->assign(points.size(), Eigen::Vector3d::Zero());
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, points.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<Eigen::Vector3d> neighbours;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const int n = index.KNearest(points[i], p.k, p.neighbour_radius_m, neighbours);
          if (n < 3) {
            isolated[i] = 1;
            out[i] = Descriptor(0.0, 0.0, 1.0);  // no local geometry: counted as scatter, its S is 0
            continue;
          }
          Eigen::Vector3d mean = Eigen::Vector3d::Zero();
          for (int j = 0; j < n; ++j) mean += neighbours[j];
          mean /= n;
          Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // eq 3
          for (int j = 0; j < n; ++j)
            C.noalias() += (neighbours[j] - mean) * (neighbours[j] - mean).transpose();
          out[i] = DescriptorOfCovariance(C / n, p.epsilon, normals != nullptr ? &(*normals)[i] : nullptr);
        }
      });
  return out;
}

}  // namespace

SurpriseResult ComputeSurprise(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                               bool with_normals) {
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
  table.sum_count.push_back(Eigen::Vector4d::Zero());  // the empty voxels' entry (VoxelDescriptorTable)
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
