// Writes a whole simulated sequence to disk: the sim format (sim_format.h) and, optionally, the KITTI
// layout (kitti_export.h) in DIR/kitti, the NCLT layout (nclt_export.h) in DIR/nclt, and a ROS log
// (log_export.h) in DIR/log.mcap or DIR/log.bag. Frames are
// streamed: memory does not grow with the sequence.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>

#include "pgff/loaders/log_export.h"
#include "pgff/sim/sequence.h"

namespace pgff::loaders {

struct SimWriteOptions {
  bool export_kitti = false;
  /// Needs the simulation's T_imu_lidar to be NCLT's (NcltImuLidar()); WriteSimulation throws otherwise.
  bool export_nclt = false;
  /// Also as a log (log_export.h): DIR/log.mcap (ROS 2, MCAP) or DIR/log.bag (ROS 1).
  std::optional<LogExportFormat> export_log;
  std::string generator;  ///< written to the manifest, e.g. "pgff 0.1.0"
};

struct SimWriteSummary {
  std::size_t frames = 0;
  std::size_t points = 0;
  double path_length_m = 0.0;
  std::size_t nclt_dropped_points = 0;  ///< points outside NCLT's encodable range (export_nclt only)
};

/// Simulates every frame of `simulator` and writes it; `on_frame(done)` is called after each frame.
SimWriteSummary WriteSimulation(sim::SequenceSimulator& simulator, const std::filesystem::path& dir,
                                const SimWriteOptions& options,
                                const std::function<void(std::size_t)>& on_frame = {});

}  // namespace pgff::loaders
