// The X11 check in a translation unit of its own (internal): Xlib's macros (Success, None, ...) break
// Eigen, so no other file includes Xlib.
#pragma once

namespace pgff::viewer::detail {

/// True when XOpenDisplay(nullptr) succeeds; that connection is kept open until the process exits.
bool CanOpenXDisplay();

}  // namespace pgff::viewer::detail
