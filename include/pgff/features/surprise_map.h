// Geometric surprise from descriptors cached in the local map (SurpriseParams::neighbourhood = map): the
// paper's own optimisation (sec 3.6.2, "we cache geometric descriptors in the ikd-tree and update
// incrementally as map points are added or removed"), on pgff's voxel map.
//
// Eq 3's neighbourhood of a point is the odometry map's points in the 3 x 3 x 3 map voxels around the voxel
// its prior-pose world position falls in (T_prior p: the scan itself is inserted only after the update, so
// the weights come from the prior, eq 2). Its covariance combines the voxels' moments (count, sum, sum of
// outer products of the offsets from each voxel's centre), which LocalMap::Insert keeps up to date: no
// search. A 1.5 m cube of map points holds the map's view of the surface around the point, where eq 3's
// k = 20 nearest scan points reach ~1.5 m on a 0.5 m-downsampled scan. Eqs 4-6 follow from its
// eigenvalues, so points of one voxel share a descriptor. delta_v of eq 8 is the map's voxel size
// (LocalMapParams::voxel_size_m; SurpriseParams::voxel_size_m is not used: both are 0.5 m in every preset).
//
// Eq 8-9: each map point of voxel u carries u's descriptor, so the regional mean of voxel v is
// sum_u g(|u - v|) n_u a_u / sum_u g n_u over the occupied map voxels u within r_v (n_u: u's map points).
// Eq 7 and 10 as in ComputeSurprise.
//
// The cache (per block of VoxelBlockIndex::kBlockSide^3 map voxels): the descriptors, and the regional
// means and S of the voxels scan points fell in. A voxel's descriptor depends on the map within 1 voxel,
// its S on the map within r_v + 1 voxels; both lie in the 27 blocks around its own (r_v < kBlockSide). A
// block's entries are kept while the point count of those 27 blocks (LocalMap::BlockPointCount: a voxel's
// points only grow until RemoveFar drops it) moved by at most map_refresh_ratio of its value when they
// were computed, and no voxel of them was removed (LocalMap::RemovedBlocksSince). map_refresh_ratio = 0 is
// exact: the result equals a fresh computation on the same map, bit for bit. Above 0 it is the paper's
// "update incrementally" traded against freshness: the map grows near the sensor every frame, so an exact
// cache recomputes nearly everything (docs/RESULTS.md, issue 22, third round).
//
// Points the map does not know: a point whose 27 voxels hold fewer than 3 map points (the first frame, new
// geometry entering the view, a moving object away from the mapped surfaces) gets a = (0, 0, 1) and S = 0,
// as a scan point with fewer than 3 neighbours does in eq 3 (counted in points_without_neighbours): the
// map holds no evidence that it is distinctive, and the consensus (whose planes come from the same map)
// cannot check it either. A point in an empty map voxel whose neighbour voxels hold points takes the
// descriptor of those points (the nearest map points of a point in an empty voxel are in the adjacent ones);
// these are counted in points_outside_map_voxels.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "pgff/features/params.h"
#include "pgff/features/surprise.h"
#include "pgff/map/local_map.h"
#include "pgff/map/voxel_hash_index.h"

namespace pgff {

/// What one MapSurprise::Compute did (speed diagnostics; the point counts are in SurpriseResult).
struct MapSurpriseStats {
  std::size_t queried_voxels = 0;        ///< distinct map voxels the scan's points fell in
  std::size_t computed_descriptors = 0;  ///< eqs 3-6 evaluated this frame (the rest came from the cache)
  std::size_t computed_surprise = 0;     ///< eqs 7-9 evaluated this frame
  std::size_t cached_blocks = 0;         ///< blocks held after the frame
  bool cache_reset = false;              ///< the cache started empty (first frame, another map, Clear)
};

class MapSurprise {
 public:
  /// params must be valid (checked); Compute needs region_radius_voxels < VoxelBlockIndex::kBlockSide.
  explicit MapSurprise(const SurpriseParams& params);

  /// Eqs 3-10 for every point (IMU frame) at the prior pose T_world_imu = (R_world_imu, p_world_imu).
  /// with_normals fills SurpriseResult::normals in the IMU frame (the map neighbourhood's normal rotated
  /// by R_world_imu^T). Deterministic: the same map and calls give the same bytes whatever the threads.
  SurpriseResult Compute(const std::vector<Eigen::Vector3d>& points_imu, const Eigen::Matrix3d& R_world_imu,
                         const Eigen::Vector3d& p_world_imu, const LocalMap& map, bool with_normals);

  const MapSurpriseStats& LastStats() const { return stats_; }
  void Clear();

 private:
  static constexpr int kCells = VoxelBlockIndex::kCellsPerBlock;
  struct Entry {
    Eigen::Vector3i block = Eigen::Vector3i::Zero();
    bool known = false;         // t0 holds the 27-block point count of the cached values
    std::uint32_t t0 = 0;       // points in the 27 blocks around when the cached values were computed
    std::uint64_t checked = 0;  // frame of the last check
    std::uint64_t desc_valid = 0, s_valid = 0, isolated = 0;  // bit VoxelBlockIndex::CellOf
    std::array<Descriptor, kCells> desc;
    std::array<Eigen::Vector3d, kCells> normal_world;
    std::array<std::uint16_t, kCells> count;  // the voxel's map points when desc was computed (eq 9 weight)
    std::array<Descriptor, kCells> regional;
    std::array<double, kCells> surprise;
  };
  // One Compute's lists for a block (Work() clears them once per frame). Beside the entries, not in them:
  // LocatePoints and PlanWork touch these for every block in view, and a ~5.5 kB entry each would be a
  // cache miss apiece (issue 22).
  struct BlockWork {
    std::uint64_t frame = 0;
    std::uint64_t queried_cells = 0;  // cells scan points fell in
    std::uint64_t need_desc = 0;      // descriptors to compute
    std::uint64_t map_occupancy = 0;  // the map's occupied cells (queried blocks)
  };
  BlockWork& Work(std::uint32_t j) {
    BlockWork& w = work_[j];
    if (w.frame != frame_) w = BlockWork{frame_};
    return w;
  }

  struct Frame;  // one Compute's work lists (surprise_map.cc)
  void LocatePoints(const std::vector<Eigen::Vector3d>& points_imu, const Eigen::Matrix3d& R_world_imu,
                    const Eigen::Vector3d& p_world_imu, const LocalMap& map, Frame& f);
  void PlanWork(const LocalMap& map, Frame& f);
  void RunWork(const LocalMap& map, Frame& f);
  SurpriseResult Results(const Frame& f, const Eigen::Matrix3d& R_world_imu, bool with_normals) const;
  std::uint32_t FindOrAdd(const Eigen::Vector3i& block);
  void Check(Entry& e, const LocalMap& map);
  void SyncWithMap(const LocalMap& map);
  void ComputeDescriptors(Entry& e, std::uint64_t cells, const LocalMap& map) const;
  void ComputeSurpriseOf(Entry& e, std::uint64_t cells, const std::array<const Entry*, 27>& near,
                         const std::array<std::uint64_t, 27>& occupancy) const;

  SurpriseParams params_;
  std::vector<double> gaussian_of_d2_;    // eq 9's g by squared voxel distance
  std::vector<std::uint64_t> ball_mask_;  // [p * 27 + n]: cells of neighbour block n within r_v of cell p
  VoxelHashIndex entry_of_block_;
  std::deque<Entry> entries_;  // not a vector: growing it would copy every ~5.5 kB entry (a cost spike)
  std::vector<BlockWork> work_;  // by entry
  bool synced_ = false;
  std::uint64_t generation_ = 0;  // LocalMap::Generation() at the last sync
  std::uint64_t frame_ = 0;
  MapSurpriseStats stats_;
};

/// Eqs 3-6 of a map voxel, uncached: the covariance of the map's points in the 3 x 3 x 3 voxels around it
/// (MapSurprise's neighbourhood; tests compare it with the brute-force points). Fewer than 3 points:
/// nullopt-like (returns false).
bool MapVoxelDescriptor(const LocalMap& map, const Eigen::Vector3i& voxel, double epsilon, Descriptor& out,
                        Eigen::Vector3d* normal_world = nullptr);

}  // namespace pgff
