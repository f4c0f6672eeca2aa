// The incremental local map of the odometry (issue 4, "Local map"): a voxel hash in the style of KISS-ICP
// with FAST-LIO2's plane fit on top, and per-voxel plane statistics for the PGFF modules (issue 5).
//
// Storage: voxels of voxel_size_m keyed by floor(p / voxel_size_m) in an open-addressing hash; each voxel
// holds at most max_points_per_voxel points as float offsets from its centre (so precision does not
// degrade far from the origin: ~1e-8 m inside a 0.5 m voxel), plus count, sum and sum of outer products of
// those offsets, from which its mean, covariance and plane are kept up to date on every Insert.
//
// Determinism: the layout depends only on the sequence of Insert / RemoveFar calls (slots are reused in a
// fixed order, the hash has no pointer keys), so queries, Points() and statistics are identical run to run.
// Const members may be called concurrently; Insert / RemoveFar need exclusive access.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "pgff/map/params.h"
#include "pgff/map/voxel_block_index.h"

namespace pgff {

/// A plane fitted to a query's map neighbours (FAST-LIO2's esti_plane): n . p + offset = 0, |n| = 1.
struct PlaneFit {
  bool valid = false;
  Eigen::Vector3d normal_world = Eigen::Vector3d::Zero();
  double offset = 0.0;              ///< m
  double max_abs_residual_m = 0.0;  ///< largest |n . q + offset| over the neighbours q used
  int num_points = 0;               ///< neighbours found (the fit needs knn of them)
};

/// The plane statistics of one voxel, from the covariance of its points (eigenvalues l1 >= l2 >= l3).
struct VoxelPlane {
  Eigen::Vector3d mean_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world =
      Eigen::Vector3d::UnitZ();  ///< eigenvector of l3; sign: largest |component| > 0
  double planarity = 0.0;        ///< (l2 - l3) / l1, in [0, 1]
  double thickness_m = 0.0;      ///< sqrt(l3): RMS distance of the voxel's points to the plane
  int num_points = 0;

  /// Signed distance of p to the plane through mean_world (m).
  double SignedDistance(const Eigen::Vector3d& p_world) const {
    return normal_world.dot(p_world - mean_world);
  }
};

/// The raw statistics behind a VoxelPlane: mean and (population, 1/n) covariance of the voxel's points.
struct VoxelStatistics {
  int num_points = 0;
  Eigen::Vector3d mean_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< m^2
};

/// A voxel's raw moments: count, sum and sum of outer products of its stored points' offsets from the
/// voxel centre (m, m^2), the quantities Insert keeps up to date (covariances combine from them exactly).
struct VoxelMoments {
  int count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
};

class LocalMap {
 public:
  /// params must be valid (LocalMapParams::Validate() empty); checked.
  explicit LocalMap(const LocalMapParams& params);

  const LocalMapParams& Params() const { return params_; }

  /// Inserts points (world frame) in order. A point is dropped when its voxel already holds
  /// max_points_per_voxel points, when it is closer than min_point_spacing_m to a point of its voxel, or
  /// when it is not finite or beyond the +-2^20-voxel coordinate range. Returns the number inserted.
  std::size_t Insert(const std::vector<Eigen::Vector3d>& points_world);

  /// Removes every voxel whose centre is farther than extent_m from the sensor (call once per frame).
  /// Returns the number of points removed.
  std::size_t RemoveFar(const Eigen::Vector3d& sensor_world);

  /// The (up to) k nearest map points within max_distance_m of the query (inclusive), sorted by distance;
  /// exact: voxels are visited in Chebyshev rings around the query's voxel until no unvisited voxel can
  /// hold a closer point (27 voxels when the k-th neighbour is nearer than the query's voxel border plus one
  /// voxel; more rings up to max_distance_m otherwise). Distances are ranked in float relative to each
  /// voxel's centre and returned in double. Returns the count; out (and squared_distances) are replaced.
  int KNearest(const Eigen::Vector3d& query_world, int k, double max_distance_m,
               std::vector<Eigen::Vector3d>& out, std::vector<double>* squared_distances = nullptr) const;

  /// FAST-LIO2's plane (esti_plane) from the params' knn nearest neighbours: least squares A n' = -1 over
  /// the neighbours, n = n' / |n'|, offset = 1 / |n'|. Valid when knn neighbours lie within
  /// max_neighbour_distance_m and every one is within plane_threshold_m of the plane. Like FAST-LIO2 it is
  /// solved in world coordinates, so a plane through the world origin (offset ~ 0) cannot be fitted.
  PlaneFit FitPlane(const Eigen::Vector3d& query_world, double plane_threshold_m) const;

  /// FitPlane for every query, in parallel (TBB); out[i] equals FitPlane(queries[i]) whatever the threads.
  std::vector<PlaneFit> FitPlanes(const std::vector<Eigen::Vector3d>& queries_world,
                                  double plane_threshold_m) const;

  /// O(1): the plane of the voxel containing p, or nullopt when that voxel is empty or has < 3 points.
  /// Planarity is not checked: the caller decides what is planar enough.
  std::optional<VoxelPlane> PlaneAt(const Eigen::Vector3d& p_world) const;

  /// O(1): mean and covariance of the voxel containing p, or nullopt when it is empty.
  std::optional<VoxelStatistics> StatisticsAt(const Eigen::Vector3d& p_world) const;

  /// floor(p / voxel_size_m): the voxel p falls in (p finite).
  Eigen::Vector3i VoxelIndexOf(const Eigen::Vector3d& p_world) const;
  Eigen::Vector3d VoxelCentre(const Eigen::Vector3i& voxel) const {
    return (voxel.cast<double>().array() + 0.5).matrix() * params_.voxel_size_m;
  }

  std::size_t NumPoints() const { return num_points_; }
  std::size_t NumVoxels() const { return index_.Size(); }
  bool Empty() const { return num_points_ == 0; }

  /// All points, voxel by voxel in slot order, each voxel's points in insertion order (export, tests).
  std::vector<Eigen::Vector3d> Points() const;

  void Clear();

  /// Change tracking for caches of derived per-voxel quantities (the map-mode surprise, sec 3.6.2).
  /// Generation(): a number that changes with every Insert that stored a point, every RemoveFar that
  /// removed one, and Clear(). Numbers come from one process-wide counter, so two maps (or a map and its
  /// copy after either changed) never share a later generation.
  std::uint64_t Generation() const { return history_.back().generation; }
  /// Appends to out the blocks (VoxelBlockIndex::BlockOf) whose voxels RemoveFar removed after
  /// `generation`, a value Generation() returned. False when `generation` is not in the map's recent
  /// history (kHistoryLength changes; another map's; from before Clear()): then assume everything changed.
  /// Insertions are not listed: a voxel's points only grow until it is removed, so BlockPointCount shows
  /// them.
  bool RemovedBlocksSince(std::uint64_t generation, std::vector<Eigen::Vector3i>& out) const;
  static constexpr std::size_t kHistoryLength = 64;

  /// Points held by the voxels of a block of VoxelBlockIndex::kBlockSide^3 voxels (0 when it has none).
  std::uint32_t BlockPointCount(const Eigen::Vector3i& block) const {
    const std::uint32_t b = index_.BlockNumber(block);
    return b == VoxelBlockIndex::kNotFound ? 0 : block_points_[b];
  }
  /// The voxel -> slot index, for block-wise traversals; slots are those of MomentsOfSlot.
  const VoxelBlockIndex& VoxelIndex() const { return index_; }
  /// The moments of a slot the index holds (not of a free slot).
  VoxelMoments MomentsOfSlot(std::uint32_t slot) const {
    return {counts_[slot], voxels_[slot].sum, voxels_[slot].sum_outer};
  }
  /// The moments of a voxel, count 0 when it is empty.
  VoxelMoments MomentsAt(const Eigen::Vector3i& voxel) const {
    const std::uint32_t slot = FindSlot(voxel);
    return slot == VoxelBlockIndex::kNotFound ? VoxelMoments{} : MomentsOfSlot(slot);
  }

 private:
  struct Change {
    std::uint64_t generation = 0;
    std::vector<Eigen::Vector3i> removed_blocks;  // RemoveFar's, deduplicated; empty for Insert
  };
  void RecordChange(std::vector<Eigen::Vector3i> removed_blocks);

  // Per slot, statistics only: the search touches voxel_of_slot_, counts_ and the point block.
  struct Voxel {
    bool plane_dirty = false;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();        // of the stored offsets from the centre
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();  // of offset * offset^T
    VoxelPlane plane;                                     // valid when the count is >= 3
  };
  struct Neighbour {
    float squared_distance;       // ranking value, float relative to the voxel centre
    Eigen::Vector3d point_world;  // the stored point
  };
  class Neighbours;  // bounded sorted list of the best candidates (local_map_search.cc)
  class Ring1;       // the 26 voxels around a query's own (local_map_search.cc)

  std::uint32_t FindSlot(const Eigen::Vector3i& voxel) const;
  std::uint32_t NewSlot(const Eigen::Vector3i& voxel);
  Eigen::Vector3f StoredOffset(const Eigen::Vector3d& p_world, const Eigen::Vector3i& voxel) const;
  bool TryInsertPoint(const Eigen::Vector3d& p_world, std::vector<std::uint32_t>& touched);
  void UpdatePlane(std::uint32_t slot);
  /// The slot's points as x, y, z float offsets from its voxel centre, point after point.
  const float* Offsets(std::uint32_t slot) const {
    return offsets_.data() + std::size_t{slot} * block_floats_;
  }
  float* Offsets(std::uint32_t slot) { return offsets_.data() + std::size_t{slot} * block_floats_; }
  Eigen::Vector3d PointOf(std::uint32_t slot, std::uint32_t point) const;

  /// k-NN into best (capacity k); returns the count. Defined in local_map_search.cc.
  int Search(const Eigen::Vector3d& query_world, double max_distance_m, Neighbours& best) const;
  void ScanVoxel(std::uint32_t slot, const Eigen::Vector3i& voxel, const Eigen::Vector3d& query_world,
                 Neighbours& best) const;
  void ScanRing1(const Ring1& ring1, const Eigen::Vector3d& query_world, Neighbours& best) const;
  void ScanShell(int ring, const Eigen::Vector3i& centre, const Eigen::Vector3d& query_world,
                 const Eigen::Vector3d& local, Neighbours& best) const;
  void ScanAllVoxels(const Eigen::Vector3d& query_world, Neighbours& best) const;
  int SortedResult(const Eigen::Vector3d& query_world, double max_distance_m, const Neighbours& best,
                   std::vector<Eigen::Vector3d>& out, std::vector<double>* squared_distances) const;

  LocalMapParams params_;
  double inv_voxel_size_ = 0.0;
  std::size_t block_floats_ = 0;  // 3 * max_points_per_voxel
  VoxelBlockIndex index_;
  std::vector<Eigen::Vector3i> voxel_of_slot_;
  std::vector<std::uint16_t> counts_;  // points per slot; 0: the slot is free
  std::vector<Voxel> voxels_;
  std::vector<float> offsets_;
  std::vector<std::uint32_t> free_slots_;
  std::size_t num_points_ = 0;
  std::vector<std::uint32_t> block_points_;  // by VoxelBlockIndex::BlockNumber
  std::deque<Change> history_;               // oldest first, never empty
};

}  // namespace pgff
