// Keyframes (issue 6): which frames become pose-graph nodes, and their deskewed scans kept compactly
// (voxel-downsampled, float struct of arrays) for loop verification and the global map.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "pgff/common/scan.h"
#include "pgff/common/time.h"
#include "pgff/graph/params.h"

namespace pgff {

/// Distance / angle thresholds against the last keyframe (KISS-ICP / FAST-LIO-SAM style selection).
class KeyframeSelector {
 public:
  explicit KeyframeSelector(const KeyframeParams& params) : params_(params) {}

  /// True for the first pose and whenever |t| >= distance_m or the rotation angle >= angle_deg from the
  /// last accepted keyframe; an accepted pose becomes the new reference.
  bool IsKeyframe(const Eigen::Isometry3d& T_world_body);

  /// The last accepted keyframe pose, if any.
  const std::optional<Eigen::Isometry3d>& last_keyframe() const { return last_; }
  void Reset() { last_.reset(); }

 private:
  KeyframeParams params_;
  std::optional<Eigen::Isometry3d> last_;
};

/// A keyframe's deskewed scan in the body (IMU) frame at the scan end, one point per voxel of
/// scan_voxel_size_m. Every non-empty vector is index-aligned with x/y/z (DESIGN.md 1.3). Optional
/// channels are empty when the source did not provide them; inside a present channel NaN means "not
/// known for this point" (e.g. PGFF weights exist only for the registration points).
struct KeyframeScan {
  TimeNs start_stamp_ns = 0;         ///< the scan's start stamp; time_offset_s is relative to it
  std::vector<float> x, y, z;        ///< body frame, m
  std::vector<float> intensity;      ///< as delivered by the sensor
  std::vector<float> time_offset_s;  ///< per-point time from start_stamp_ns, s
  std::vector<float> weight;         ///< w_i (eq 19)
  std::vector<float> surprise;       ///< S_i (eq 7)
  std::vector<float> consensus;      ///< C_i (Algorithm 1 line 19)
  std::size_t input_points = 0;      ///< points of the source scan
  std::size_t dropped_points = 0;    ///< non-finite or beyond the voxel key range (VoxelKey)

  std::size_t Size() const { return x.size(); }
  Eigen::Vector3f Point(std::size_t i) const { return {x[i], y[i], z[i]}; }
  /// Heap bytes held by the channels (capacity, not size: what the store really costs).
  std::size_t BytesUsed() const;
};

/// What a keyframe scan is made from: a deskewed scan and, optionally, PGFF weights of a subset of its
/// points (LioFrameOutput::weights for registration_indices).
struct KeyframeScanSource {
  const Scan* scan = nullptr;  ///< deskewed, LiDAR frame at the scan end
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  const PointWeights* weights = nullptr;                     ///< may be null (uniform / gnc methods)
  const std::vector<std::size_t>* weight_indices = nullptr;  ///< scan index of weights entry k; null: all
};

/// Voxel-downsamples the source into a KeyframeScan: one point per voxel of voxel_size_m (centroid,
/// channel means over the points where the channel is known), voxels in key order so the result does not
/// depend on hash iteration. voxel_size_m <= 0 keeps every point.
KeyframeScan MakeKeyframeScan(const KeyframeScanSource& source, double voxel_size_m);

/// The keyframes kept during a run, indexed by keyframe id (0, 1, 2, ... in insertion order). Their scans
/// stay in memory up to params.store_memory_mb; beyond it the oldest are spilled to a temporary file
/// (keyframe_spill.h) and Get reads them back.
class KeyframeStore {
 public:
  explicit KeyframeStore(const KeyframeParams& params);
  ~KeyframeStore();
  KeyframeStore(const KeyframeStore&) = delete;
  KeyframeStore& operator=(const KeyframeStore&) = delete;

  /// Downsamples and stores the scan; returns its keyframe id. The newest scan is always in memory.
  /// Throws RuntimeError when the spill file cannot be written (disk full).
  int Add(const KeyframeScanSource& source, std::size_t frame_index);

  std::size_t Size() const { return frame_indices_.size(); }
  /// The scan of keyframe id: in memory, or read back from the spill file into `buffer` (the reference
  /// then points to buffer).
  const KeyframeScan& Get(int id, KeyframeScan& buffer) const;
  /// The newest keyframe's scan (in memory).
  const KeyframeScan& Latest() const { return *scans_.back(); }
  /// The frame (sequence index) keyframe id was taken at, for CorrectFramePoses.
  std::size_t frame_index(int id) const { return frame_indices_.at(static_cast<std::size_t>(id)); }
  const std::vector<std::size_t>& frame_indices() const { return frame_indices_; }
  /// Bytes of the scans held in memory (KeyframeScan::BytesUsed).
  std::size_t BytesUsed() const { return bytes_; }
  /// Scans moved to the spill file, and their bytes there.
  std::size_t SpilledScans() const { return spilled_scans_; }
  std::size_t SpilledBytes() const;

 private:
  class Spill;
  void SpillOldest();

  KeyframeParams params_;
  std::vector<std::optional<KeyframeScan>> scans_;  ///< nullopt: spilled (spill_offsets_)
  std::vector<std::size_t> spill_offsets_;          ///< per id; meaningful when spilled
  std::vector<std::size_t> frame_indices_;
  std::unique_ptr<Spill> spill_;
  std::size_t bytes_ = 0;
  std::size_t next_to_spill_ = 0;
  std::size_t spilled_scans_ = 0;
};

}  // namespace pgff
