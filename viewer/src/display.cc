// The display check and the one-time GUI initialisation. Filament's OpenGL backend on Linux opens the X
// display itself and aborts the process when it cannot, so the check comes first.
#include <fmt/format.h>
#include <open3d/visualization/gui/Application.h>

#include <cstdlib>
#include <filesystem>

#include "gui_app.h"
#include "o3d_scene.h"
#include "pgff/common/error.h"
#include "pgff/viewer/viewer.h"
#include "x11_display.h"

namespace pgff::viewer {

std::string DisplayProblem() {
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0')
    return "pgff view needs an X display: DISPLAY is not set (set DISPLAY or run under xvfb-run)";
  if (!detail::CanOpenXDisplay())
    return fmt::format("pgff view cannot open the X display '{}' (set DISPLAY or run under xvfb-run)", name);
  return "";
}

namespace detail {

void InitializeGui() {
  static bool initialized = false;
  if (initialized) return;
  if (const std::string problem = DisplayProblem(); !problem.empty()) throw RuntimeError(problem);
  const std::string resources = ResourcePath();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::path(resources) / "defaultUnlit.filamat", ec)) {
    throw RuntimeError(fmt::format(
        "{}: the Open3D GUI resources are missing (install open3d-gui-data, or set PGFF_OPEN3D_RESOURCES)",
        resources));
  }
  open3d::visualization::gui::Application::GetInstance().Initialize(resources.c_str());
  initialized = true;
}

}  // namespace detail

}  // namespace pgff::viewer
