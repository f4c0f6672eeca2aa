#include "pgff/features/surprise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "pgff/map/local_map.h"
#include "pgff/map/voxel_block_index.h"

namespace pgff {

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

// Voxel -> dense slot number in first-seen order, for the per-voxel tables below.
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

// Eq 8: mean descriptor and count per voxel of delta_v, in slot order; VoxelBlockIndex maps voxel -> slot.
struct VoxelDescriptorTable {
  VoxelSlots slots;
  std::vector<Descriptor> sum;
  std::vector<int> count;
};

Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p, double voxel_m) {
  return (p / voxel_m).array().floor().cast<int>();
}

// The eigenvalue descriptor (eqs 4-6) of a covariance.
Descriptor DescriptorOfCovariance(const Eigen::Matrix3d& C, double epsilon) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(C, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending
  return DescriptorFromEigenvalues(l[2], l[1], l[0], epsilon);
}

// Eq 9: Gaussian-weighted, count-weighted mean descriptor over the voxels within r_v of voxel v (a ball).
// The ball's bounding cube is visited block by block (one hash probe per 4^3-voxel block instead of one
// per voxel); gaussian_of_d2[d2] = exp(-d2 / (2 sigma_r^2)).
Descriptor RegionalMean(const VoxelDescriptorTable& table, const Eigen::Vector3i& v, int r,
                        const std::vector<double>& gaussian_of_d2) {
  using B = VoxelBlockIndex;
  const Eigen::Vector3i lo = v.array() - r, hi = v.array() + r;
  const Eigen::Vector3i block_lo = B::BlockOf(lo), block_hi = B::BlockOf(hi);
  Descriptor numerator = Descriptor::Zero();
  double denominator = 0.0;
  for (int bx = block_lo.x(); bx <= block_hi.x(); ++bx) {
    for (int by = block_lo.y(); by <= block_hi.y(); ++by) {
      for (int bz = block_lo.z(); bz <= block_hi.z(); ++bz) {
        const std::uint32_t* cells = table.slots.index.Block({bx, by, bz});
        if (cells == nullptr) continue;
        const Eigen::Vector3i first = Eigen::Vector3i(bx, by, bz) * B::kBlockSide;
        const Eigen::Vector3i from = first.cwiseMax(lo),
                              to = (first.array() + (B::kBlockSide - 1)).matrix().cwiseMin(hi);
        for (int x = from.x(); x <= to.x(); ++x) {
          for (int y = from.y(); y <= to.y(); ++y) {
            for (int z = from.z(); z <= to.z(); ++z) {
              const int d2 =
                  (x - v.x()) * (x - v.x()) + (y - v.y()) * (y - v.y()) + (z - v.z()) * (z - v.z());
              if (d2 > r * r) continue;
              const std::uint32_t slot = cells[B::CellOf({x, y, z})];
              if (slot == B::kNotFound) continue;
              // weight g * count on the voxel's mean: g * sum
              numerator += gaussian_of_d2[d2] * table.sum[slot];
              denominator += gaussian_of_d2[d2] * table.count[slot];
            }
          }
        }
      }
    }
  }
  return numerator / denominator;  // the point's own voxel is always present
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
                                    std::vector<std::uint8_t>& isolated) {
  const LocalMap index = ScanIndex(points, p);
  std::vector<Descriptor> out(points.size());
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
          out[i] = DescriptorOfCovariance(C / n, p.epsilon);
        }
      });
  return out;
}

// neighbourhood = cells: per cell the count, sum and sum of outer products of its points' offsets from
// the cell centre; a point's neighbourhood is the 27 cells around its own, combined about its own cell's
// centre (offsets stay small: no cancellation far from the origin). Points of one cell share it.
std::vector<Descriptor> CellDescriptors(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p,
                                        std::vector<std::uint8_t>& isolated) {
  struct Moments {
    int n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  };
  const double c = p.cell_size_m;
  VoxelSlots cells;
  std::vector<Moments> moments;
  std::vector<std::uint32_t> slot_of(points.size(), VoxelBlockIndex::kNotFound);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i cell = VoxelOf(points[i], c);
    if (!points[i].allFinite() || !VoxelBlockIndex::InRange(cell - Eigen::Vector3i::Ones()) ||
        !VoxelBlockIndex::InRange(cell + Eigen::Vector3i::Ones())) {
      continue;
    }
    const std::uint32_t slot = cells.SlotOf(cell);
    if (slot == moments.size()) moments.emplace_back();
    const Eigen::Vector3d d = points[i] - (cell.cast<double>().array() + 0.5).matrix() * c;
    Moments& m = moments[slot];
    ++m.n;
    m.sum += d;
    m.outer.noalias() += d * d.transpose();
    slot_of[i] = slot;
  }
  std::vector<Descriptor> descriptor_of_slot(cells.voxels.size());
  std::vector<std::uint8_t> isolated_slot(cells.voxels.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.voxels.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t slot = r.begin(); slot != r.end(); ++slot) {
                        int n = 0;
                        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
                        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
                        for (int dx = -1; dx <= 1; ++dx) {
                          for (int dy = -1; dy <= 1; ++dy) {
                            for (int dz = -1; dz <= 1; ++dz) {
                              const std::uint32_t j =
                                  cells.index.Find(cells.voxels[slot] + Eigen::Vector3i(dx, dy, dz));
                              if (j == VoxelBlockIndex::kNotFound) continue;
                              const Moments& m = moments[j];
                              const Eigen::Vector3d shift =
                                  Eigen::Vector3d(dx, dy, dz) * c;  // cell j's centre - own centre
                              n += m.n;
                              sum += m.sum + m.n * shift;
                              outer += m.outer + m.sum * shift.transpose() + shift * m.sum.transpose() +
                                       m.n * shift * shift.transpose();
                            }
                          }
                        }
                        if (n < 3) {
                          isolated_slot[slot] = 1;
                          descriptor_of_slot[slot] = Descriptor(0.0, 0.0, 1.0);
                          continue;
                        }
                        const Eigen::Vector3d mean = sum / n;
                        descriptor_of_slot[slot] =
                            DescriptorOfCovariance(outer / n - mean * mean.transpose(), p.epsilon);  // eq 3
                      }
                    });
  std::vector<Descriptor> out(points.size(), Descriptor(0.0, 0.0, 1.0));
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (slot_of[i] == VoxelBlockIndex::kNotFound || isolated_slot[slot_of[i]]) {
      isolated[i] = 1;
      continue;
    }
    out[i] = descriptor_of_slot[slot_of[i]];
  }
  return out;
}

}  // namespace

SurpriseResult ComputeSurprise(const std::vector<Eigen::Vector3d>& points, const SurpriseParams& p) {
  SurpriseResult r;
  std::vector<std::uint8_t> isolated(points.size(), 0);
  r.descriptors = p.neighbourhood == SurpriseNeighbourhood::kCells ? CellDescriptors(points, p, isolated)
                                                                   : Descriptors(points, p, isolated);
  r.points_without_neighbours = static_cast<std::size_t>(std::count(isolated.begin(), isolated.end(), 1));
  VoxelDescriptorTable table;
  std::vector<std::uint32_t> slot_of(points.size(), VoxelBlockIndex::kNotFound);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i v = VoxelOf(points[i], p.voxel_size_m);
    if (!VoxelBlockIndex::InRange(v)) continue;  // beyond +-2^20 voxels (or not finite): S = 0
    const std::uint32_t slot = table.slots.SlotOf(v);
    if (slot == table.sum.size()) {
      table.sum.push_back(Descriptor::Zero());
      table.count.push_back(0);
    }
    table.sum[slot] += r.descriptors[i];
    ++table.count[slot];
    slot_of[i] = slot;
  }
  const int rv = p.region_radius_voxels;
  std::vector<double> gaussian_of_d2(rv * rv + 1);
  for (int d2 = 0; d2 <= rv * rv; ++d2)
    gaussian_of_d2[d2] = std::exp(-d2 / (2.0 * p.sigma_r_voxels * p.sigma_r_voxels));
  std::vector<Descriptor> regional_of_slot(table.slots.voxels.size());  // eq 9 once per voxel, in parallel
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, regional_of_slot.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t slot = range.begin(); slot != range.end(); ++slot) {
                        regional_of_slot[slot] =
                            RegionalMean(table, table.slots.voxels[slot], rv, gaussian_of_d2);
                      }
                    });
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
