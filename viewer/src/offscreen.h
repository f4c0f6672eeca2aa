// Rendering the viewer's scene into an image without a window (internal): Filament's own offscreen
// target, on the X display's GL (so a display is still needed; Xvfb in the tests).
#pragma once

#include <memory>

#include "pgff/render/image.h"
#include "pgff/viewer/viewer.h"

namespace pgff::viewer::detail {

class OffscreenView {
 public:
  OffscreenView(int width_px, int height_px);
  ~OffscreenView();
  OffscreenView(const OffscreenView&) = delete;
  OffscreenView& operator=(const OffscreenView&) = delete;

  /// Rebuilds the layers (BuildScene) and returns the map's colouring.
  Coloring SetScene(const ViewerScene& scene, const ViewState& state);
  /// LOD::FAST (the interaction subsample, as while the window's camera moves) or HIGH_DETAIL.
  void SetFastLod(bool fast);
  /// One frame from `camera` (its size must be the view's), read back as RGBA.
  render::Image Render(const ViewCamera& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgff::viewer::detail
