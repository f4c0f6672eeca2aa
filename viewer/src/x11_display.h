// The X11 check in a translation unit of its own (internal): Xlib's macros (Success, None, ...) break
// Eigen, so no other file includes Xlib.
#pragma once

#include <cstdint>

namespace pgff::viewer::detail {

/// True when XOpenDisplay(nullptr) succeeds; that connection is kept open until the process exits.
bool CanOpenXDisplay();

/// A hash of what the X server shows on three rows (at 1/4, 1/2 and 3/4 of the height) of the screen
/// rectangle x, y, width, height (screen px): it changes when a new frame reaches the screen, so the
/// window benchmark counts presented frames, not the GUI's draw calls (Filament skips frames while the
/// renderer is behind). 0 when the screen cannot be read.
std::uint64_t ScreenSignature(int x, int y, int width, int height);

}  // namespace pgff::viewer::detail
