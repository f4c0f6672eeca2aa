// The results folder of `pgff run` (DESIGN.md section 5). frames.csv is streamed (flushed per frame) so
// an interrupted run keeps what it computed; the trajectories and run.json are written at the end, or by
// WritePartial() when the input fails mid-way.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pgff/app/config_loader.h"
#include "pgff/common/trajectory.h"
#include "pgff/odometry/frame_diagnostics.h"

namespace pgff {

class ResultsWriter {
 public:
  /// Creates the folder and writes config_resolved.yaml.
  ResultsWriter(const std::filesystem::path& dir, const PgffConfig& config);

  void WriteFrame(const FrameDiagnostics& frame);
  /// trajectory_tum.txt + trajectory_kitti.txt (final) and odometry_tum.txt (before loop closure).
  void WriteTrajectories(const Trajectory& final_poses, const Trajectory& odometry_poses);
  void WriteRunJson(const nlohmann::json& manifest);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::ofstream frames_csv_;
};

/// The frames.csv header (also documents the columns).
const char* FramesCsvHeader();

}  // namespace pgff
