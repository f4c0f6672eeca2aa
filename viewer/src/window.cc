#include "window.h"

#include <fmt/format.h>
#include <open3d/geometry/Image.h>
#include <open3d/visualization/gui/Application.h>
#include <open3d/visualization/gui/Button.h>
#include <open3d/visualization/gui/Checkbox.h>
#include <open3d/visualization/gui/Combobox.h>
#include <open3d/visualization/gui/ImageWidget.h>
#include <open3d/visualization/gui/Label.h>
#include <open3d/visualization/gui/Layout.h>
#include <open3d/visualization/gui/SceneWidget.h>
#include <open3d/visualization/gui/Slider.h>
#include <open3d/visualization/gui/Theme.h>
#include <open3d/visualization/gui/Window.h>
#include <open3d/visualization/rendering/Camera.h>
#include <open3d/visualization/rendering/Open3DScene.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <stdexcept>

#include "gui_app.h"
#include "o3d_scene.h"
#include "pgff/render/image.h"
#include "pgff/results/atomic_file.h"
#include "pgff/viewer/bookmarks.h"
#include "pgff/viewer/frame_panel.h"
#include "pgff/viewer/picking.h"
#include "screenshot_json.h"
#include "picking_widget.h"
#include "window_benchmark.h"
#include "window_panel.h"

namespace pgff::viewer::detail {

namespace gui = open3d::visualization::gui;
namespace rendering = open3d::visualization::rendering;

namespace {

class ViewerWindow : public gui::Window {
 public:
  ViewerWindow(const ViewerScene& scene, const ViewOptions& options, std::unique_ptr<WindowBenchmark> benchmark)
      : gui::Window(fmt::format("pgff view {}", scene.source.string()), options.size_px.x(),
                    options.size_px.y()),
        scene_(scene),
        state_(options.state),
        benchmark_(std::move(benchmark)) {
    widget_ = std::make_shared<PickingSceneWidget>();
    widget_->SetScene(std::make_shared<rendering::Open3DScene>(GetRenderer()));
    PrepareView(*widget_->GetScene());
    widget_->on_pick = [this](const Eigen::Vector2d& px, const ViewCamera& camera, bool pose_first) {
      Pick(px, camera, pose_first);
    };
    widget_->on_key = [this](const gui::KeyEvent& e) { return OnKey(e); };
    AddChild(widget_);
    const PanelCallbacks callbacks{[this] { RebuildMap(); }, [this] { RebuildFrame(); },
                                   [this] { RebuildAll(); },
                                   [this](const std::string& preset) { SetCamera(preset); },
                                   [this](const std::string& name) { return SaveView(name); }};
    panel_ = std::make_unique<Panel>(scene_, state_, GetTheme(), callbacks);
    AddChild(panel_->root);
    ShowColoring(BuildScene(*widget_->GetScene(), scene_, state_));
    panel_->ShowFrame();
    map_grey_ = ShowsScan(scene_, state_) && state_.grey_map_under_scan;
    if (ShowsScan(scene_, state_)) frame_scan_ = scene_.FrameScan(state_.frame);
    SetCamera(options.camera);
    SetOnTickEvent([this] { return Tick(); });
  }

  void Layout(const gui::LayoutContext& context) override {
    const gui::Rect r = GetContentRect();
    const int panel_width = std::min(r.width / 3, 24 * GetTheme().font_size);
    widget_->SetFrame({r.x, r.y, r.width - panel_width, r.height});
    panel_->root->SetFrame({r.GetRight() - panel_width, r.y, panel_width, r.height});
    gui::Window::Layout(context);
  }

 private:
  void RebuildMap() {
    ShowColoring(UpdateMapLayer(*widget_->GetScene(), scene_, state_));
    PostRedraw();
  }
  // The map turns grey under a frame's scan and back (ViewState::grey_map_under_scan).
  void RebuildFrame() {
    frame_scan_ = ShowsScan(scene_, state_) ? scene_.FrameScan(state_.frame) : AttributedCloud{};
    UpdateFrameLayers(*widget_->GetScene(), scene_, state_);
    const bool grey = ShowsScan(scene_, state_) && state_.grey_map_under_scan;
    if (grey || grey != map_grey_) ShowColoring(UpdateMapLayer(*widget_->GetScene(), scene_, state_));
    map_grey_ = grey;
    panel_->ShowFrame();
    PostRedraw();
  }
  void RebuildAll() {
    frame_scan_ = ShowsScan(scene_, state_) ? scene_.FrameScan(state_.frame) : AttributedCloud{};
    ShowColoring(BuildScene(*widget_->GetScene(), scene_, state_));
    PostRedraw();
  }

  // Camera bookmarks: the presets of --camera, fitted to the scene (follow: the current frame).
  void SetCamera(const std::string& preset) {
    const gui::Rect& f = widget_->GetFrame();
    const Eigen::Vector2i size =
        f.width > 0 ? Eigen::Vector2i(f.width, f.height) : Eigen::Vector2i(1280, 800);
    ApplyCamera(*widget_->GetScene()->GetCamera(), SceneCamera(scene_, state_, preset, size));
    PostRedraw();
  }

  void ShowColoring(const Coloring& coloring) {
    coloring_ = {coloring.attribute, coloring.colormap, coloring.range, {}};  // the bar's, not the points'
    panel_->ShowColoring(coloring);
  }

  // Shortcuts while the 3D view has the focus (click it first): left / right step a frame, space plays or
  // pauses, P writes what the view shows (CaptureView).
  bool OnKey(const gui::KeyEvent& e) {
    if (e.type != gui::KeyEvent::DOWN) return false;
    if (e.key == gui::KEY_LEFT || e.key == gui::KEY_RIGHT) {
      if (panel_->Step(e.key == gui::KEY_LEFT ? -1 : +1)) RebuildFrame();
      return true;
    }
    if (e.key == gui::KEY_SPACE) {
      panel_->playing = !panel_->playing;
      return true;
    }
    if (e.key == gui::KEY_P && !e.isRepeat) {
      CaptureView();
      return true;
    }
    return false;
  }

  // The view as it is drawn (Filament renders it on the next frame) to pgff_view_N.png in the working
  // directory, N the first free number, with the colour bar and N.png.json as --screenshot writes them.
  void CaptureView() {
    widget_->RenderFullNow();  // not the reduced scale of a camera that moved a moment ago
    const ViewCamera camera = CurrentCamera(*widget_->GetScene()->GetCamera(), widget_->GetFrame());
    const ViewState state = state_;
    const Coloring coloring = coloring_;
    const std::string picked = last_pick_;
    widget_->GetScene()->GetScene()->RenderToImage(
        [this, camera, state, coloring, picked](std::shared_ptr<open3d::geometry::Image> o3d_image) {
          panel_->ShowStatus(WriteCapture(*o3d_image, camera, coloring, state, picked));
        });
    PostRedraw();
  }

  // The JSON also holds what the last click picked ("picked": the panel's text), so that a test or a
  // script driving the window sees the pick.
  std::string WriteCapture(const open3d::geometry::Image& o3d_image, const ViewCamera& camera,
                           const Coloring& coloring, const ViewState& state, const std::string& picked) {
    render::Image image(o3d_image.width_, o3d_image.height_);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = o3d_image.PointerAt<std::uint8_t>(x, y, 0);
        image.At(x, y) = {p[0], p[1], p[2], 255};
      }
    }
    const PixelRect bar = PasteColorBar(image, coloring.colormap);
    std::filesystem::path png;
    for (int n = 1;; ++n) {
      png = std::filesystem::current_path() / fmt::format("pgff_view_{}.png", n);
      if (!std::filesystem::exists(png)) break;
    }
    try {
      render::WritePng(png, image);
      nlohmann::json info = ScreenshotJson(camera, coloring, bar, scene_, state);
      info["picked"] = picked;
      results::WriteFileAtomic(png.string() + ".json", info.dump(2) + "\n");
    } catch (const std::runtime_error& e) {
      return fmt::format("screenshot not written: {}", e.what());
    }
    fmt::print("pgff view: wrote {} and {}.json\n", png.string(), png.filename().string());
    std::fflush(stdout);
    return "wrote " + png.string();
  }

  std::string SaveView(const std::string& name) {
    const ViewCamera c = CurrentCamera(*widget_->GetScene()->GetCamera(), widget_->GetFrame());
    try {
      SaveBookmark(*BookmarksPath(scene_), {name, c.eye_world, c.center_world, c.up_world, c.fov_y_deg});
    } catch (const std::runtime_error& e) {  // InputError (bad name), RuntimeError (not written)
      return e.what();
    }
    return {};
  }

  void Pick(const Eigen::Vector2d& pixel, const ViewCamera& camera, bool pose_first) {
    if (const auto pose = PickPose(scene_, camera, pixel, 10.0); pose_first && pose && pose->frame >= 0) {
      state_.frame = pose->frame;
      last_pick_ = fmt::format("pose of frame {}", pose->frame);
      panel_->SyncSlider();
      RebuildFrame();
      return;
    }
    const auto point = PickDrawnPoint(scene_, state_, frame_scan_, camera, pixel);
    last_pick_ = point ? *point : "no point within 5 px of the click";
    panel_->ShowPick(last_pick_);
    PostRedraw();
  }

  // Play: one frame per 100 ms (10 Hz, the LiDAR rate of the simulator and most logs).
  bool Tick() {
    if (benchmark_) return BenchmarkTick();
    if (!panel_->playing) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_step_ < std::chrono::milliseconds(100)) return false;
    last_step_ = now;
    if (!panel_->Step(+1)) panel_->playing = false;
    RebuildFrame();
    return true;
  }

  bool BenchmarkTick() {
    const gui::Rect& f = widget_->GetFrame();
    const ViewCamera orbit = SceneCamera(scene_, state_, "orbit", {std::max(1, f.width), std::max(1, f.height)});
    const gui::Rect os = GetOSFrame();
    const bool redraw =
        benchmark_->Tick(*widget_, orbit, {os.x + f.x, os.y + f.y, f.width, f.height}, widget_->FramesDrawn());
    return redraw;
  }

  ViewerScene scene_;
  ViewState state_;
  std::unique_ptr<WindowBenchmark> benchmark_;  ///< --benchmark: drives the camera, then quits
  std::shared_ptr<PickingSceneWidget> widget_;
  std::unique_ptr<Panel> panel_;
  std::chrono::steady_clock::time_point last_step_;
  bool map_grey_ = false;
  std::string last_pick_;  ///< what the last click picked (the panel's text), for the capture's JSON
  Coloring coloring_;  ///< what the map (or the frame's scan) is coloured by now: the capture's colour bar
  AttributedCloud frame_scan_;  ///< the current frame's scan as drawn (for picking)
};

}  // namespace

int RunWindow(const ViewerScene& scene, const ViewOptions& options, std::ostream* benchmark_out,
              double load_s) {
  InitializeGui();
  auto& app = gui::Application::GetInstance();
  std::unique_ptr<WindowBenchmark> benchmark;
  if (benchmark_out != nullptr && options.benchmark_frames > 0)
    benchmark = std::make_unique<WindowBenchmark>(options.benchmark_frames, load_s, *benchmark_out);
  const WindowBenchmark* const driver = benchmark.get();
  auto window = std::make_shared<ViewerWindow>(scene, options, std::move(benchmark));
  app.AddWindow(window);
  if (driver == nullptr) {
    app.Run();
    return 0;
  }
  // The benchmark's own loop: closing the window from its tick callback crashes Open3D 0.16.
  gui::Application::EnvUnlocker unlocker;
  while (!driver->Done() && app.RunOneTick(unlocker, false)) {
  }
  window->Close();
  window.reset();  // its scene goes before the engine, which the last tick ends
  while (app.RunOneTick(unlocker)) {
  }
  return 0;
}

}  // namespace pgff::viewer::detail
