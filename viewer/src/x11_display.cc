#include "x11_display.h"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <algorithm>

namespace pgff::viewer::detail {

namespace {

Display* TheDisplay() {
  // The connection stays open for the life of the process: an X server without -noreset (xvfb-run's
  // Xvfb) resets when its last client disconnects, and GLFW connecting during that reset fails.
  static Display* const display = XOpenDisplay(nullptr);
  return display;
}

}  // namespace

bool CanOpenXDisplay() {
  return TheDisplay() != nullptr;
}

std::uint64_t ScreenSignature(int x, int y, int width, int height) {
  Display* display = TheDisplay();
  if (display == nullptr || width <= 0 || height <= 0) return 0;
  const Window root = DefaultRootWindow(display);
  XWindowAttributes root_attributes;
  XGetWindowAttributes(display, root, &root_attributes);
  x = std::clamp(x, 0, root_attributes.width - 1);
  width = std::min(width, root_attributes.width - x);
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (const int row : {y + height / 4, y + height / 2, y + 3 * height / 4}) {
    if (row < 0 || row >= root_attributes.height) continue;
    XImage* image = XGetImage(display, root, x, row, static_cast<unsigned>(width), 1, AllPlanes, ZPixmap);
    if (image == nullptr) return 0;
    for (int i = 0; i < width; ++i) hash = (hash ^ XGetPixel(image, i, 0)) * 1099511628211ull;
    XDestroyImage(image);
  }
  return hash;
}

}  // namespace pgff::viewer::detail
