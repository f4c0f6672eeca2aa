// SurpriseParams::neighbourhood = map: eqs 3-10 from descriptors cached in the local map (surprise_map.h).
#include "pgff/features/surprise_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "surprise_internal.h"

namespace pgff {

using namespace surprise_internal;

namespace {

using B = VoxelBlockIndex;

// Above this many cached blocks (~5.5 kB each) the cache starts again from empty: the odometry's view
// covers a few thousand blocks, so this happens only after driving far from everything cached.
constexpr std::size_t kMaxCachedBlocks = 16384;

Eigen::Vector3i CellVoxel(const Eigen::Vector3i& block, int c) {
  return block * B::kBlockSide + Eigen::Vector3i(c & 3, (c >> 2) & 3, c >> 4);  // inverse of CellOf
}

// Eq 3 over the map points of the 27 voxels around v, from their moments about their own centres,
// combined about v's centre (offsets stay within 1.5 voxels: no cancellation far from the origin).
// moments_of(voxel) returns LocalMap::MomentsAt's value. Fewer than 3 points: false.
template <class MomentsOf>
bool NeighbourhoodDescriptor(const Eigen::Vector3i& v, double voxel_m, double epsilon, MomentsOf&& moments_of,
                             Descriptor& out, Eigen::Vector3d* normal) {
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 27; ++k) {
    const Eigen::Vector3i d = NeighbourOffset(k);
    const VoxelMoments m = moments_of(Eigen::Vector3i(v + d));
    if (m.count == 0) continue;
    const Eigen::Vector3d shift = d.cast<double>() * voxel_m;  // that voxel's centre - v's centre
    n += m.count;
    sum += m.sum + m.count * shift;
    outer += m.sum_outer + m.sum * shift.transpose() + shift * m.sum.transpose() +
             m.count * shift * shift.transpose();
  }
  if (n < 3) return false;
  const Eigen::Vector3d mean = sum / n;
  out = DescriptorOfCovariance(outer / n - mean * mean.transpose(), epsilon, normal);
  return true;
}

}  // namespace

bool MapVoxelDescriptor(const LocalMap& map, const Eigen::Vector3i& voxel, double epsilon, Descriptor& out,
                        Eigen::Vector3d* normal_world) {
  return NeighbourhoodDescriptor(
      voxel, map.Params().voxel_size_m, epsilon, [&](const Eigen::Vector3i& u) { return map.MomentsAt(u); },
      out, normal_world);
}

MapSurprise::MapSurprise(const SurpriseParams& params) : params_(params) {
  const ValidationErrors errors = params_.Validate();
  PGFF_CHECK(errors.empty(), "invalid SurpriseParams: {}", fmt::join(errors, "; "));
  // r_v >= the block side is checked in Compute: PgffWeighting holds a MapSurprise in every mode.
  const int r = std::min(params_.region_radius_voxels, B::kBlockSide - 1);
  gaussian_of_d2_ = GaussianOfSquaredDistance(r, params_.sigma_r_voxels);
  ball_mask_ = BallMasks(r, [](const Eigen::Vector3i& v) { return B::CellOf(v); });
}

void MapSurprise::Clear() {
  entry_of_block_.Clear();
  entries_.clear();
  work_.clear();
  synced_ = false;
}

std::uint32_t MapSurprise::FindOrAdd(const Eigen::Vector3i& block) {
  const std::uint64_t key = VoxelHashIndex::Key(block);
  std::uint32_t j = entry_of_block_.Find(key);
  if (j == VoxelHashIndex::kNotFound) {
    j = static_cast<std::uint32_t>(entries_.size());
    entries_.emplace_back();
    entries_.back().block = block;
    work_.emplace_back();
    entry_of_block_.Insert(key, j);
  }
  return j;
}

// Removed voxels invalidate every block whose 27 blocks hold them; insertions show in the point counts
// (Check). A map the cache has not followed (another map, a Clear, a gap beyond the history) resets it.
void MapSurprise::SyncWithMap(const LocalMap& map) {
  std::vector<Eigen::Vector3i> removed;
  stats_.cache_reset = false;
  if (!synced_ || entries_.size() > kMaxCachedBlocks || !map.RemovedBlocksSince(generation_, removed)) {
    Clear();
    stats_.cache_reset = true;
  }
  for (const Eigen::Vector3i& b : removed) {
    for (int n = 0; n < 27; ++n) {
      const std::uint32_t j = entry_of_block_.Find(VoxelHashIndex::Key(b + NeighbourOffset(n)));
      if (j != VoxelHashIndex::kNotFound) entries_[j].known = false;
    }
  }
  generation_ = map.Generation();
  synced_ = true;
}

void MapSurprise::Check(Entry& e, const LocalMap& map) {
  if (e.checked == frame_) return;
  e.checked = frame_;
  std::uint32_t t = 0;
  for (int n = 0; n < 27; ++n) t += map.BlockPointCount(e.block + NeighbourOffset(n));
  const double moved = std::abs(static_cast<double>(t) - static_cast<double>(e.t0));
  const bool keep =
      e.known && (params_.map_refresh_ratio == 0.0 ? t == e.t0 : moved <= params_.map_refresh_ratio * e.t0);
  if (keep) return;
  e.known = true;
  e.t0 = t;
  e.desc_valid = e.s_valid = 0;
}

// Eqs 3-6 for the given cells of one block: one NeighbourBlocks over the map's index (27 block probes),
// then 27 array reads per voxel.
void MapSurprise::ComputeDescriptors(Entry& e, std::uint64_t cells, const LocalMap& map) const {
  const NeighbourBlocks near(map.VoxelIndex(), e.block);
  const auto moments_of = [&](const Eigen::Vector3i& u) {
    const std::uint32_t slot = near.Find(u);
    return slot == B::kNotFound ? VoxelMoments{} : map.MomentsOfSlot(slot);
  };
  for (; cells != 0; cells &= cells - 1) {
    const int c = __builtin_ctzll(cells);
    const std::uint64_t bit = std::uint64_t{1} << c;
    const Eigen::Vector3i v = CellVoxel(e.block, c);
    e.count[c] = static_cast<std::uint16_t>(moments_of(v).count);
    e.normal_world[c].setZero();
    if (NeighbourhoodDescriptor(v, map.Params().voxel_size_m, params_.epsilon, moments_of, e.desc[c],
                                &e.normal_world[c])) {
      e.isolated &= ~bit;
    } else {
      e.desc[c] = Descriptor(0.0, 0.0, 1.0);
      e.isolated |= bit;
    }
    e.desc_valid |= bit;
  }
}

// Eqs 7, 9 and 10 for the given cells of one block; near[n] is the entry of neighbour block n (or null),
// whose descriptors of every voxel of the map's occupancy[n] within r_v of those cells are valid. (An
// entry may also hold descriptors of voxels removed since: the occupancy leaves them out.)
void MapSurprise::ComputeSurpriseOf(Entry& e, std::uint64_t cells, const std::array<const Entry*, 27>& near,
                                    const std::array<std::uint64_t, 27>& occupancy) const {
  for (; cells != 0; cells &= cells - 1) {
    const int p = __builtin_ctzll(cells);
    const Eigen::Vector3i vp = CellVoxel(Eigen::Vector3i::Zero(), p);
    e.s_valid |= std::uint64_t{1} << p;
    e.regional[p] = e.desc[p];
    e.surprise[p] = 0.0;
    if ((e.isolated >> p) & 1) continue;
    Eigen::Vector4d weighted = Eigen::Vector4d::Zero();  // (numerator, denominator) of eq 9
    for (int n = 0; n < 27; ++n) {
      if (near[n] == nullptr) continue;
      const Entry& u = *near[n];
      for (std::uint64_t bits =
               u.desc_valid & occupancy[n] & ball_mask_[static_cast<std::size_t>(p * 27 + n)];
           bits != 0; bits &= bits - 1) {
        const int c = __builtin_ctzll(bits);
        if (u.count[c] == 0) continue;  // an empty voxel holds no map point to carry a descriptor
        const int d2 = (CellVoxel(NeighbourOffset(n), c) - vp).squaredNorm();
        const double w = gaussian_of_d2_[static_cast<std::size_t>(d2)] * u.count[c];
        weighted.head<3>() += w * u.desc[c];
        weighted[3] += w;
      }
    }
    if (weighted[3] <= 0.0) continue;  // no occupied voxel within r_v (possible for r_v < 2)
    e.regional[p] = weighted.head<3>() / weighted[3];
    e.surprise[p] = KlSurprise(e.desc[p], e.regional[p], params_.epsilon);  // eq 7
  }
}

// One Compute's work: each point's entry and cell, the queried entries and cells, and what to compute.
struct MapSurprise::Frame {
  struct SurpriseWork {
    std::uint32_t entry;
    std::uint64_t cells;
    std::array<std::uint32_t, 27> near;       // entries of the neighbour blocks with voxels in the balls
    std::array<std::uint64_t, 27> occupancy;  // the map's occupied cells of those blocks
  };
  std::vector<std::uint32_t> entry_of_point;  // kNotFound: no neighbourhood (S = 0)
  std::vector<std::uint8_t> cell_of_point;
  std::vector<std::uint32_t> queried;  // entries scan points fell in, first-seen order
  std::vector<std::uint32_t> touched;  // entries given work (need_desc), first-touch order
  std::vector<SurpriseWork> s_work;
  std::size_t queried_voxels = 0, computed_descriptors = 0, computed_surprise = 0;
};

// Each point's block entry and cell at the prior pose (serial: entries are added here and in PlanWork only).
void MapSurprise::LocatePoints(const std::vector<Eigen::Vector3d>& points_imu,
                               const Eigen::Matrix3d& R_world_imu, const Eigen::Vector3d& p_world_imu,
                               const LocalMap& map, Frame& f) {
  constexpr std::uint32_t kNone = VoxelHashIndex::kNotFound;
  f.entry_of_point.assign(points_imu.size(), kNone);
  f.cell_of_point.assign(points_imu.size(), 0);
  const Eigen::Vector3i margin = Eigen::Vector3i::Constant(2 * B::kBlockSide);
  Eigen::Vector3i last_block(0, 0, 0);
  std::uint32_t j = kNone;  // consecutive scan points mostly share a block: one probe for them
  BlockWork* work = nullptr;
  for (std::size_t i = 0; i < points_imu.size(); ++i) {
    const Eigen::Vector3d p_world = R_world_imu * points_imu[i] + p_world_imu;
    if (!p_world.allFinite()) continue;
    const Eigen::Vector3i v = map.VoxelIndexOf(p_world);
    if (!B::InRange(v - margin) || !B::InRange(v + margin)) continue;  // no neighbourhood: S = 0
    const Eigen::Vector3i block = B::BlockOf(v);
    if (j == kNone || block != last_block) {
      j = FindOrAdd(block);
      last_block = block;
      work = &Work(j);
      if (work->queried_cells == 0) f.queried.push_back(j);
    }
    f.cell_of_point[i] = static_cast<std::uint8_t>(B::CellOf(v));
    work->queried_cells |= std::uint64_t{1} << f.cell_of_point[i];
    f.entry_of_point[i] = j;
  }
}

// Which S to compute, and which descriptors they need: the queried cells' own, and every occupied map
// voxel within r_v of them (eq 9), block by block through the ball masks. Checks every entry it touches.
void MapSurprise::PlanWork(const LocalMap& map, Frame& f) {
  const auto need_desc = [&](std::uint32_t j, std::uint64_t cells) {
    BlockWork& work = Work(j);
    if (work.need_desc == 0) f.touched.push_back(j);
    work.need_desc |= cells;
  };
  for (const std::uint32_t j : f.queried) {
    std::uint64_t queried_cells = 0;
    {
      BlockWork& queried = Work(j);  // not held past FindOrAdd below, which may move work_
      queried_cells = queried.queried_cells;
      const std::uint32_t* own = map.VoxelIndex().Block(entries_[j].block);
      queried.map_occupancy = own == nullptr ? 0 : map.VoxelIndex().Occupancy(own);
    }
    f.queried_voxels += static_cast<std::size_t>(__builtin_popcountll(queried_cells));
    Check(entries_[j], map);
    const std::uint64_t need_s = queried_cells & ~entries_[j].s_valid;
    if (need_s == 0) continue;
    Frame::SurpriseWork work{j, need_s, {}, {}};
    work.near.fill(VoxelHashIndex::kNotFound);
    need_desc(j, need_s);
    const Eigen::Vector3i block = entries_[j].block;
    for (int nb = 0; nb < 27; ++nb) {
      const std::uint32_t* cells = map.VoxelIndex().Block(block + NeighbourOffset(nb));
      if (cells == nullptr) continue;
      std::uint64_t mask = 0;
      for (std::uint64_t bits = need_s; bits != 0; bits &= bits - 1)
        mask |= ball_mask_[static_cast<std::size_t>(__builtin_ctzll(bits) * 27 + nb)];
      work.occupancy[nb] = map.VoxelIndex().Occupancy(cells);
      mask &= work.occupancy[nb];
      if (mask == 0) continue;  // no occupied voxel of this block in the balls: it adds nothing to eq 9
      const std::uint32_t k = FindOrAdd(block + NeighbourOffset(nb));
      Check(entries_[k], map);
      need_desc(k, mask);
      work.near[nb] = k;
    }
    f.computed_surprise += static_cast<std::size_t>(__builtin_popcountll(need_s));
    f.s_work.push_back(work);
  }
}

// Descriptors, then S, in parallel: each task writes its own entry only; the sums run in a fixed order.
void MapSurprise::RunWork(const LocalMap& map, Frame& f) {
  std::vector<std::uint32_t> desc_work;
  for (const std::uint32_t j : f.touched) {
    std::uint64_t& cells = Work(j).need_desc;
    cells &= ~entries_[j].desc_valid;
    if (cells == 0) continue;
    desc_work.push_back(j);
    f.computed_descriptors += static_cast<std::size_t>(__builtin_popcountll(cells));
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, desc_work.size(), 4),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) {
                        const std::uint32_t j = desc_work[k];
                        ComputeDescriptors(entries_[j], work_[j].need_desc, map);
                      }
                    });
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, f.s_work.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          const Frame::SurpriseWork& w = f.s_work[k];
          std::array<const Entry*, 27> near{};
          for (int nb = 0; nb < 27; ++nb)
            near[nb] = w.near[nb] == VoxelHashIndex::kNotFound ? nullptr : &entries_[w.near[nb]];
          ComputeSurpriseOf(entries_[w.entry], w.cells, near, w.occupancy);
        }
      });
}

// The points' values (eq 10), and the map's view of them.
SurpriseResult MapSurprise::Results(const Frame& f, const Eigen::Matrix3d& R_world_imu,
                                    bool with_normals) const {
  const std::size_t n = f.entry_of_point.size();
  SurpriseResult out;
  out.descriptors.assign(n, Descriptor(0.0, 0.0, 1.0));
  out.regional.assign(n, Descriptor(0.0, 0.0, 1.0));
  out.surprise.assign(n, 0.0);
  out.weight.assign(n, 1.0);
  if (with_normals) out.normals.assign(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    if (f.entry_of_point[i] == VoxelHashIndex::kNotFound) {
      ++out.points_without_neighbours;
      continue;
    }
    const Entry& e = entries_[f.entry_of_point[i]];
    const int c = f.cell_of_point[i];
    if ((e.isolated >> c) & 1) ++out.points_without_neighbours;
    if (((work_[f.entry_of_point[i]].map_occupancy >> c) & 1) == 0) ++out.points_outside_map_voxels;
    out.descriptors[i] = e.desc[c];
    out.regional[i] = e.regional[c];
    out.surprise[i] = e.surprise[c];
    out.weight[i] = 1.0 + params_.alpha_s * e.surprise[c];  // eq 10
    if (with_normals) out.normals[i] = R_world_imu.transpose() * e.normal_world[c];
  }
  return out;
}

SurpriseResult MapSurprise::Compute(const std::vector<Eigen::Vector3d>& points_imu,
                                    const Eigen::Matrix3d& R_world_imu, const Eigen::Vector3d& p_world_imu,
                                    const LocalMap& map, bool with_normals) {
  PGFF_CHECK(params_.region_radius_voxels < B::kBlockSide, "map surprise needs r_v < {} (got {})",
             B::kBlockSide, params_.region_radius_voxels);
  ++frame_;
  SyncWithMap(map);
  Frame f;
  LocatePoints(points_imu, R_world_imu, p_world_imu, map, f);
  PlanWork(map, f);
  RunWork(map, f);
  stats_.queried_voxels = f.queried_voxels;
  stats_.computed_descriptors = f.computed_descriptors;
  stats_.computed_surprise = f.computed_surprise;
  stats_.cached_blocks = entries_.size();
  return Results(f, R_world_imu, with_normals);
}

}  // namespace pgff
