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
  if (e.type == MouseEvent::BUTTON_UP && on_pick && std::abs(e.x - down_.x()) <= 2 &&
      std::abs(e.y - down_.y()) <= 2)
    Pick(e, false);
  return result;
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
