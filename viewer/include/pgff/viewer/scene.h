// The viewer's scene model (issue 23): everything `pgff view` shows, read from a results folder through
// the results module (or from a bare PLY), with no GUI type in it, so that colouring, subsampling,
// picking and camera projection are unit-tested without a display.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/mapping/attributed_cloud.h"
#include "pgff/results/folder.h"

namespace pgff::viewer {

/// A loop hypothesis between two frames, drawn as a segment between their estimated positions.
struct LoopSegment {
  long query_frame = -1, match_frame = -1;
  std::string status;  ///< loops.csv status: committed, rejected, pruned, expired, pending
  Eigen::Vector3d query_world = Eigen::Vector3d::Zero(), match_world = Eigen::Vector3d::Zero();  ///< m
};

struct SceneOptions {
  /// Above this many map points the display cloud is voxel-subsampled (full resolution on demand).
  std::size_t point_budget = 2'000'000;
  std::optional<std::filesystem::path> ground_truth;  ///< overrides the folder's own ground truth
};

/// A frame's scan read from the input sequence (not from the results): points in the body frame of the
/// run (IMU when it had one: T_imu_lidar applied), attributes time, intensity, ring as the input has them.
/// Empty when the input has no such frame. The CLI provides it (the viewer does not depend on loaders).
using InputScanReader = std::function<AttributedCloud(long frame)>;

struct ViewerScene {
  std::filesystem::path source;  ///< the folder or PLY that was opened
  AttributedCloud map;           ///< map.ply at full resolution (world frame, m)
  AttributedCloud map_display;   ///< what is drawn: map, or its voxel subsample above the budget
  double display_voxel_m = 0;    ///< voxel edge of map_display; 0 = full resolution
  Trajectory estimated, odometry;
  std::optional<Trajectory> ground_truth;  ///< moved onto the estimate's frame (SE(3) alignment)
  std::vector<long> pose_frames;           ///< frame index of each estimated pose (-1 when unknown)
  std::vector<long> odometry_frames;       ///< frame index of each odometry pose (-1 when unknown)
  std::vector<LoopSegment> loops;          ///< every hypothesis of loops.csv whose frames have positions
  std::vector<long> keyframes;             ///< frames that take part in a loop hypothesis (keyframes), sorted
  std::optional<results::FramesTable> frames;
  std::map<long, std::filesystem::path> snapshots;  ///< frame index -> snapshots/frame_NNNNNN.ply
  std::vector<std::string> warnings;
  /// A sequence or log opened for a quick look: frame index -> scan in the sensor frame (no results).
  std::map<long, AttributedCloud> sequence_scans;
  /// A results folder: frames without a snapshot re-read from run.json's input (placed with the frame's
  /// estimated pose); empty when the input is not available (input_note says why).
  InputScanReader input_scans;
  std::string input_note;  ///< where frame scans come from, or why they cannot be re-read

  bool IsBarePly() const { return estimated.Empty() && !frames && sequence_scans.empty(); }
  bool IsSequence() const { return !sequence_scans.empty(); }
  /// Where the frame's scan comes from: "snapshot", "input" (re-read), "sequence", or "" (none).
  std::string ScanSource(long frame) const;
  /// The frame indices of frames.csv in row order (the scrubber's positions); empty for a bare PLY.
  std::vector<long> FrameIndices() const;
  /// Index into `estimated` of the pose of `frame`, or nullopt.
  std::optional<std::size_t> PoseOfFrame(long frame) const;
  /// T_estimate_odometry of the frame: snapshots are written in the odometry's world frame (before loop
  /// closure), the map in the estimate's; identity when either pose is missing.
  Eigen::Isometry3d ScanCorrection(long frame) const;
  /// The frame's scan in the map's frame: its snapshot moved by ScanCorrection, else its input scan moved by
  /// its estimated pose, else (a sequence) its scan in the sensor frame; empty when it has none. Throws
  /// InputError naming the file when it cannot be read. The last scan read is kept (scrubbing re-reads).
  AttributedCloud FrameScan(long frame) const;

 private:
  mutable long cached_frame_ = -1;
  mutable AttributedCloud cached_scan_;
};

/// A quick look at a sequence: no map or trajectory, the scrubber over the given frames' scans.
ViewerScene SequenceScene(const std::filesystem::path& source, std::map<long, AttributedCloud> scans);

/// Opens a results folder (results::LoadResultsFolder) or a .ply file (results::ReadPly). Throws
/// InputError naming the path when it is neither or cannot be read.
ViewerScene LoadScene(const std::filesystem::path& path, const SceneOptions& options = {});

/// Switches map_display between the budget's subsample and every point of the map.
void SetFullResolution(ViewerScene& scene, bool full, std::size_t point_budget);

/// The frame of each pose: frames.csv stamp_ns matched to the pose stamps within 50 ms, else the pose's
/// own index when the counts agree; -1 where neither holds.
std::vector<long> FramesOfPoses(const Trajectory& poses, const std::optional<results::FramesTable>& frames);

/// The frame index of a snapshot file name "frame_000100.ply", or nullopt for another name.
std::optional<long> SnapshotFrame(const std::filesystem::path& file);

}  // namespace pgff::viewer
