#include "picking_widget.h"

#include <open3d/visualization/gui/Events.h>
#include <open3d/visualization/rendering/Camera.h>
#include <open3d/visualization/rendering/Open3DScene.h>

#include <algorithm>
#include <cstdlib>

#include "o3d_scene.h"

namespace pgff::viewer::detail {

namespace gui = open3d::visualization::gui;
namespace rendering = open3d::visualization::rendering;

ViewCamera CurrentCamera(rendering::Camera& camera, const gui::Rect& frame) {
  const Eigen::Matrix4d view = camera.GetViewMatrix().matrix().cast<double>();
  const Eigen::Matrix4d world_from_eye = view.inverse();
  ViewCamera c;
  c.eye_world = world_from_eye.block<3, 1>(0, 3);
  c.center_world = c.eye_world - world_from_eye.block<3, 1>(0, 2);
  c.up_world = world_from_eye.block<3, 1>(0, 1);
  c.fov_y_deg = camera.GetFieldOfView();
  c.near_m = camera.GetNear();
  c.far_m = camera.GetFar();
  c.width_px = frame.width;
  c.height_px = frame.height;
  return c;
}

gui::Widget::EventResult PickingSceneWidget::Key(const KeyEvent& e) {
  if (on_key && on_key(e)) return EventResult::CONSUMED;
  return SceneWidget::Key(e);
}

gui::Widget::EventResult PickingSceneWidget::Mouse(const MouseEvent& e) {
  const bool ctrl = (e.modifiers & static_cast<int>(gui::KeyModifier::CTRL)) != 0;
  if (e.type == MouseEvent::BUTTON_DOWN && ctrl && on_pick) {
    Pick(e, true);
    return EventResult::CONSUMED;
  }
  if (e.type == MouseEvent::BUTTON_DOWN) down_ = {e.x, e.y};
  const EventResult result = SceneWidget::Mouse(e);
  FollowQuality();
  if (e.type == MouseEvent::BUTTON_UP && on_pick && std::abs(e.x - down_.x()) <= 2 &&
      std::abs(e.y - down_.y()) <= 2)
    Pick(e, false);
  return result;
}

gui::Widget::DrawResult PickingSceneWidget::Tick(const gui::TickEvent& e) {
  const DrawResult result = SceneWidget::Tick(e);  // may return to the best quality 0.2 s after a drag
  return FollowQuality() ? DrawResult::REDRAW : result;
}

// While SceneWidget renders its fast quality (a drag, the wheel, and 0.2 s after), the view renders into
// a texture of MovingRenderScale() of the widget's size, which the GUI stretches over the widget: on
// llvmpipe part of a frame's cost (clearing, shading and copying pixels) grows with the pixel count.
// Returns true when the scale changed (the view must be drawn again).
bool PickingSceneWidget::FollowQuality() {
  const bool fast = GetRenderQuality() == Quality::FAST;
  if (fast == scaled_) return false;
  scaled_ = fast;
  const gui::Rect& f = GetFrame();
  const float scale = fast ? MovingRenderScale() : 1.0f;
  // Open3DScene::SetViewport re-creates the view's render target at this size (origin 0, 0 in it).
  GetScene()->SetViewport(0, 0, std::max(1, static_cast<int>(f.width * scale)),
                          std::max(1, static_cast<int>(f.height * scale)));
  ForceRedraw();
  return true;
}

void PickingSceneWidget::RenderFullNow() {
  SetRenderQuality(Quality::BEST);
  FollowQuality();
}

gui::Widget::DrawResult PickingSceneWidget::Draw(const DrawContext& context) {
  ++frames_drawn_;
  return SceneWidget::Draw(context);
}

void PickingSceneWidget::Pick(const MouseEvent& e, bool pose_first) {
  const gui::Rect& f = GetFrame();
  on_pick({e.x - f.x + 0.5, e.y - f.y + 0.5}, CurrentCamera(*GetScene()->GetCamera(), f), pose_first);
}

}  // namespace pgff::viewer::detail
