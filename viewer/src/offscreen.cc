#include "offscreen.h"

#include <open3d/geometry/Image.h>
#include <open3d/visualization/gui/Application.h>
#include <open3d/visualization/rendering/Open3DScene.h>
#include <open3d/visualization/rendering/filament/FilamentEngine.h>
#include <open3d/visualization/rendering/filament/FilamentRenderer.h>

#include "gui_app.h"
#include "o3d_scene.h"
#include "pgff/common/error.h"

namespace pgff::viewer::detail {

namespace rendering = open3d::visualization::rendering;

struct OffscreenView::Impl {
  int width_px = 0, height_px = 0;
  std::unique_ptr<rendering::FilamentRenderer> renderer;
  std::unique_ptr<rendering::Open3DScene> scene;
};

OffscreenView::OffscreenView(int width_px, int height_px) : impl_(std::make_unique<Impl>()) {
  InitializeGui();
  impl_->width_px = width_px;
  impl_->height_px = height_px;
  impl_->renderer = std::make_unique<rendering::FilamentRenderer>(
      rendering::EngineInstance::GetInstance(), width_px, height_px,
      rendering::EngineInstance::GetResourceManager());
  impl_->scene = std::make_unique<rendering::Open3DScene>(*impl_->renderer);
  PrepareView(*impl_->scene);
}

OffscreenView::~OffscreenView() {
  impl_->scene.reset();  // the scene's entities belong to the renderer's engine
  impl_->renderer.reset();
}

Coloring OffscreenView::SetScene(const ViewerScene& scene, const ViewState& state) {
  return BuildScene(*impl_->scene, scene, state);
}

void OffscreenView::SetFastLod(bool fast) {
  impl_->scene->SetLOD(fast ? rendering::Open3DScene::LOD::FAST : rendering::Open3DScene::LOD::HIGH_DETAIL);
}

render::Image OffscreenView::Render(const ViewCamera& camera) {
  if (camera.width_px != impl_->width_px || camera.height_px != impl_->height_px)
    throw RuntimeError("offscreen view: the camera's size is not the view's");
  ApplyCamera(*impl_->scene->GetCamera(), camera);
  const auto o3d_image = open3d::visualization::gui::Application::GetInstance().RenderToImage(
      *impl_->renderer, impl_->scene->GetView(), impl_->scene->GetScene(), impl_->width_px, impl_->height_px);
  if (!o3d_image || o3d_image->width_ != impl_->width_px || o3d_image->height_ != impl_->height_px ||
      o3d_image->bytes_per_channel_ != 1 || o3d_image->num_of_channels_ < 3)
    throw RuntimeError("offscreen view: the renderer returned no 8-bit RGB image");
  render::Image image(impl_->width_px, impl_->height_px);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = o3d_image->PointerAt<std::uint8_t>(x, y, 0);
      image.At(x, y) = {p[0], p[1], p[2], 255};
    }
  }
  return image;
}

}  // namespace pgff::viewer::detail
