#include "x11_display.h"

#include <X11/Xlib.h>

namespace pgff::viewer::detail {

bool CanOpenXDisplay() {
  // The connection stays open for the life of the process: an X server without -noreset (xvfb-run's
  // Xvfb) resets when its last client disconnects, and GLFW connecting during that reset fails.
  static Display* const display = XOpenDisplay(nullptr);
  return display != nullptr;
}

}  // namespace pgff::viewer::detail
