// The Open3D GUI application of the process (internal): initialised once, with pgff's resource path.
#pragma once

namespace pgff::viewer::detail {

/// Application::Initialize once per process. Throws RuntimeError when there is no display (DisplayProblem)
/// or the resources are missing.
void InitializeGui();

}  // namespace pgff::viewer::detail
