// Writes a whole simulated sequence to disk: the sim format (sim_format.h) and, optionally, the KITTI
// layout (kitti_export.h) in DIR/kitti and the NCLT layout (nclt_export.h) in DIR/nclt. Frames are
// streamed: memory does not grow with the sequence.
#pragma once

#include <filesystem>
#include <functional>

#include "pgff/sim/sequence.h"

namespace pgff::loaders {

struct SimWriteOptions {
  bool export_kitti = false;
  /// Needs the simulation's T_imu_lidar to be NCLT's (NcltImuLidar()); WriteSimulation throws otherwise.
  bool export_nclt = false;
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
