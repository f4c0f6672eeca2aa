#include "x11_display.h"

#include <X11/Xlib.h>

namespace pgff::viewer::detail {

bool CanOpenXDisplay() {
  Display* display = XOpenDisplay(nullptr);
  if (display == nullptr) return false;
  XCloseDisplay(display);
  return true;
}

}  // namespace pgff::viewer::detail
