// The writer of the results folder of `pgff run` (DESIGN.md section 5; names in layout.h). frames.csv is
// streamed (flushed per frame) so that an interrupted run keeps what it computed; every other file is
// written whole and atomically (atomic_file.h): the trajectories, loops, map and run.json at the end, the
// snapshots as they come.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/loop/loop_closer.h"
#include "pgff/mapping/attributed_cloud.h"
#include "pgff/odometry/frame_diagnostics.h"
#include "pgff/results/loops_csv.h"
#include "pgff/results/pose_covariance_csv.h"

namespace pgff::results {

class ResultsWriter {
 public:
  /// Creates the folder and writes config_resolved.yaml (the resolved config as YAML text, made by the
  /// caller: the app layer knows the config). Starts frames.csv with its header.
  ResultsWriter(const std::filesystem::path& dir, const std::string& config_resolved_yaml);

  void WriteFrame(const FrameDiagnostics& frame);
  /// trajectory_tum.txt + trajectory_kitti.txt (final) and odometry_tum.txt (before loop closure).
  /// trajectory_kitti.txt has one row per frame written with WriteFrame (KittiRowsPerFrame), so that the
  /// KITTI devkit and evo's kitti mode can pair row k with frame k.
  void WriteTrajectories(const Trajectory& final_poses, const Trajectory& odometry_poses);
  /// loops.csv: every candidate of the closer; the header only when closer is nullptr (loop closure off).
  void WriteLoopsCsv(const LoopCloser* closer);
  void WriteLoopEdgesCsv(const std::vector<LoopEdgeRecord>& edges);
  void WriteOdometryCovariances(const StampedPoseCovariances& covariances);
  void WriteMap(const AttributedCloud& map);
  /// snapshots/frame_NNNNNN.ply (the folder is created on the first one).
  void WriteSnapshot(std::size_t frame_index, const AttributedCloud& cloud);
  /// run.json: the manifest with "results_format_version" (layout.h) added.
  void WriteRunJson(const nlohmann::json& manifest);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::ofstream frames_csv_;
  std::vector<TimeNs> frame_stamps_ns_;  ///< scan end stamp of each frame, in order
};

/// One pose per frame stamp, as KISS-ICP writes its KITTI poses: the pose at the frame's stamp, else the
/// last pose before it, else (frames before the first pose, while the IMU initialises) the first pose.
/// Empty when poses is.
Trajectory KittiRowsPerFrame(const Trajectory& poses, const std::vector<TimeNs>& frame_stamps_ns);

/// The frames.csv header (also documents the columns).
const char* FramesCsvHeader();

/// DIR/eval.json of `pgff eval run`, atomically.
void WriteEvalJson(const std::filesystem::path& dir, const nlohmann::json& eval);

}  // namespace pgff::results
