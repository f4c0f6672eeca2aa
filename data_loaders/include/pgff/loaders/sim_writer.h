// Writes a whole simulated sequence to disk: the sim format (sim_format.h) and, optionally, the KITTI
// layout (kitti_export.h) in DIR/kitti. Frames are streamed: memory does not grow with the sequence.
#pragma once

#include <filesystem>
#include <functional>

#include "pgff/sim/sequence.h"

namespace pgff::loaders {

struct SimWriteOptions {
  bool export_kitti = false;
  std::string generator;  ///< written to the manifest, e.g. "pgff 0.1.0"
};

struct SimWriteSummary {
  std::size_t frames = 0;
  std::size_t points = 0;
  double path_length_m = 0.0;
};

/// Simulates every frame of `simulator` and writes it; `on_frame(done)` is called after each frame.
SimWriteSummary WriteSimulation(sim::SequenceSimulator& simulator, const std::filesystem::path& dir,
                                const SimWriteOptions& options, const std::function<void(std::size_t)>& on_frame = {});

}  // namespace pgff::loaders
