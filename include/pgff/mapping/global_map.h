// The global map (issue 6): deskewed keyframe scans placed at their (loop-corrected) poses, one point per
// voxel (centroid, mean intensity, attributes averaged over the points that have them), with bounded
// memory: when the map holds more than max_points voxels, the voxel size doubles (reported in stats).
// Output order is the voxel key order, so the same input always gives the same cloud.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "pgff/common/time.h"
#include "pgff/graph/keyframes.h"
#include "pgff/mapping/attributed_cloud.h"
#include "pgff/mapping/params.h"
#include "pgff/mapping/voxel_accumulator.h"

namespace pgff {

/// Attribute channels of the map in PLY order, with their property names.
enum MapChannel : int {
  kMapIntensity = 0,
  kMapTime,
  kMapWeight,
  kMapSurprise,
  kMapConsensus,
  kNumMapChannels
};
inline constexpr const char* kMapChannelNames[kNumMapChannels] = {"intensity", "time", "weight", "surprise",
                                                                  "consensus"};

struct GlobalMapStats {
  std::size_t keyframes = 0;       ///< scans added
  std::size_t input_points = 0;    ///< points of those scans
  std::size_t dropped_points = 0;  ///< non-finite or beyond the voxel key range
  std::size_t voxels = 0;          ///< points of the map
  double requested_voxel_size_m = 0.0;
  double voxel_size_m = 0.0;  ///< in use: larger than requested after coarsening
  int coarsenings = 0;        ///< times the voxel size was doubled to stay within max_points
  std::size_t bytes = 0;      ///< approximate memory of the accumulators
};

class GlobalMap {
 public:
  /// sequence_start_ns: origin of the "time" attribute (float seconds); when unset, the start stamp of the
  /// first scan added.
  explicit GlobalMap(const GlobalMapParams& params, std::optional<TimeNs> sequence_start_ns = std::nullopt);

  /// Adds one keyframe scan (body frame) at T_world_body. Incremental: a map can grow as keyframes arrive.
  void Add(const KeyframeScan& scan, const Eigen::Isometry3d& T_world_body);
  /// Clears and adds every scan at its pose (after a loop closure the corrected poses change every point).
  void Build(const std::vector<KeyframeScan>& scans, const std::vector<Eigen::Isometry3d>& T_world_body);
  /// The same from a run's store, reading spilled scans back one at a time.
  void Build(const KeyframeStore& store, const std::vector<Eigen::Isometry3d>& T_world_body);
  void Clear();

  /// The map: points in key order; "intensity" when any scan had it, and time / weight / surprise /
  /// consensus when any scan had them and params.write_attributes is true (NaN where unknown).
  AttributedCloud ToCloud() const;
  GlobalMapStats stats() const;

 private:
  GlobalMapParams params_;
  std::optional<TimeNs> sequence_start_ns_;
  VoxelAccumulator voxels_;
  GlobalMapStats stats_;
};

}  // namespace pgff
