// The 3D view of the window (internal): Open3D's SceneWidget with picking, the viewer's keys, a drawn-frame
// counter, and a reduced render scale while
// the camera moves.
#pragma once

#include <open3d/visualization/gui/SceneWidget.h>

#include <Eigen/Core>
#include <functional>

#include "pgff/viewer/view_camera.h"

namespace open3d::visualization::rendering {
class Camera;
}  // namespace open3d::visualization::rendering

namespace pgff::viewer::detail {

/// The ViewCamera of what a widget of frame `frame` shows through `camera` (picking and captures use the
/// same projection as the tests).
ViewCamera CurrentCamera(open3d::visualization::rendering::Camera& camera,
                         const open3d::visualization::gui::Rect& frame);

/// A click (button down and up within a few pixels, so not an orbit drag) picks the drawn point under the
/// cursor; ctrl+click picks the nearest estimated pose first (jump to its frame), else a point.
class PickingSceneWidget : public open3d::visualization::gui::SceneWidget {
 public:
  using KeyEvent = open3d::visualization::gui::KeyEvent;
  using MouseEvent = open3d::visualization::gui::MouseEvent;
  using DrawContext = open3d::visualization::gui::DrawContext;

  std::function<void(const Eigen::Vector2d&, const ViewCamera&, bool pose_first)> on_pick;
  std::function<bool(const KeyEvent&)> on_key;  ///< true: the viewer's shortcut, not the camera's

  EventResult Key(const KeyEvent& e) override;
  EventResult Mouse(const MouseEvent& e) override;
  DrawResult Draw(const DrawContext& context) override;
  DrawResult Tick(const open3d::visualization::gui::TickEvent& e) override;

  /// Back to the best quality at full render scale now (before a capture of what the view shows).
  void RenderFullNow();

  /// How many times the GUI has drawn the widget (Filament may skip the 3D frame of a draw).
  long FramesDrawn() const { return frames_drawn_; }

 private:
  void Pick(const MouseEvent& e, bool pose_first);
  bool FollowQuality();

  Eigen::Vector2i down_{-1000, -1000};
  long frames_drawn_ = 0;
  bool scaled_ = false;  ///< rendering at MovingRenderScale()
};

}  // namespace pgff::viewer::detail
