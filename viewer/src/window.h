// The interactive window of `pgff view` (internal): the scene, a side panel (colouring, layers, frame
// scrubber with play, the frame's diagnostics, the colour bar) and picking (ctrl+click).
#pragma once

#include <ostream>

#include "pgff/viewer/viewer.h"

namespace pgff::viewer::detail {

/// Runs the GUI until the window is closed; returns the exit code (0). With `benchmark_out` and
/// options.benchmark_frames > 0 the window benchmark (WindowBenchmark) drives the camera, writes its
/// figures there (`load_s`, the scene's load time, counts into the time to first frame) and quits.
int RunWindow(const ViewerScene& scene, const ViewOptions& options, std::ostream* benchmark_out = nullptr,
              double load_s = 0.0);

}  // namespace pgff::viewer::detail
