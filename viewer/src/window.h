// The interactive window of `pgff view` (internal): the scene, a side panel (colouring, layers, frame
// scrubber with play, the frame's diagnostics, the colour bar) and picking (ctrl+click).
#pragma once

#include "pgff/viewer/viewer.h"

namespace pgff::viewer::detail {

/// Runs the GUI until the window is closed; returns the exit code (0).
int RunWindow(const ViewerScene& scene, const ViewOptions& options);

}  // namespace pgff::viewer::detail
