#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "o3d_scene.h"
#include "offscreen.h"
#include "screenshot_json.h"
#include "pgff/common/error.h"
#include "pgff/render/image.h"
#include "pgff/results/atomic_file.h"
#include "pgff/viewer/bookmarks.h"
#include "pgff/viewer/viewer.h"
#include "window.h"

namespace pgff::viewer {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void WriteScreenshot(const ViewerScene& scene, const ViewOptions& options, std::ostream& out) {
  const ViewCamera camera = SceneCamera(scene, options.state, options.camera, options.size_px);
  detail::OffscreenView view(options.size_px.x(), options.size_px.y());
  const Coloring coloring = view.SetScene(scene, options.state);
  render::Image image = view.Render(camera);
  const PixelRect bar = PasteColorBar(image, coloring.colormap);
  const std::filesystem::path& path = *options.screenshot;
  render::WritePng(path, image);
  const std::filesystem::path json_path = path.string() + ".json";
  results::WriteFileAtomic(json_path,
                           detail::ScreenshotJson(camera, coloring, bar, scene, options.state).dump(2) + "\n");
  const bool scan_legend = ShowsScan(scene, options.state) && options.state.grey_map_under_scan;
  out << fmt::format("pgff view: {} ({}x{}, colour bar: {} of the {}) and {}\n", path.string(), image.width,
                     image.height, coloring.attribute, scan_legend ? "frame's scan" : "map",
                     json_path.filename().string());
}

// The results folder or PLY at options.path, or the sequence scans the CLI read.
ViewerScene OpenScene(const ViewOptions& options) {
  ViewerScene scene = options.sequence_scans.empty() ? LoadScene(options.path, options.scene)
                                                     : SequenceScene(options.path, options.sequence_scans);
  if (scene.input_note.empty()) scene.input_note = options.input_note;
  if (!scene.IsSequence()) scene.input_scans = options.input_scans;
  if (options.full_resolution) SetFullResolution(scene, true, options.scene.point_budget);
  return scene;
}

// Offscreen frames include reading the image back (RenderToImage); then the same orbit through the
// window's own frame loop (WindowBenchmark), which is what a user sees.
void RunBenchmark(const ViewOptions& options, std::ostream& out) {
  const Clock::time_point t0 = Clock::now();
  ViewerScene scene = OpenScene(options);
  const double load_s = SecondsSince(t0);
  const ViewCamera camera = SceneCamera(scene, options.state, "orbit", options.size_px);
  {  // the offscreen view goes before the window: the GUI's engine ends with its last window
  detail::OffscreenView view(options.size_px.x(), options.size_px.y());
  view.SetScene(scene, options.state);
  view.Render(camera);
  const double first_frame_s = SecondsSince(t0);
  out << fmt::format(
      "pgff view --benchmark: {} map points ({} drawn, voxel {:.3f} m; {} while the camera moves), {}x{}\n"
      "  load {:.2f} s, time to first frame {:.2f} s\n",
      scene.map.Size(), scene.map_display.Size(), scene.display_voxel_m,
      std::min(scene.map_display.Size(), detail::kInteractivePoints), options.size_px.x(),
      options.size_px.y(), load_s, first_frame_s);
  for (const bool fast : {true, false}) {
    view.SetFastLod(fast);
    const Clock::time_point orbit0 = Clock::now();
    for (int i = 1; i <= options.benchmark_frames; ++i)
      view.Render(Orbit(camera, 360.0 * i / options.benchmark_frames));
    const double orbit_s = SecondsSince(orbit0);
    out << fmt::format("  orbit ({}): {} frames in {:.2f} s = {:.1f} frames/s\n",
                       fast ? "moving camera, LOD fast" : "still camera, every drawn point",
                       options.benchmark_frames, orbit_s, options.benchmark_frames / orbit_s);
  }
  }
  out << fmt::format("  window (moving render scale {:.2f}):\n", detail::MovingRenderScale());
  out.flush();
  detail::RunWindow(scene, options, &out, load_s);
}

render::Bounds3 SceneBounds(const ViewerScene& scene) {
  // A sequence has no map: its first scan is what the camera fits.
  render::Bounds3 bounds = PercentileBounds(scene.map_display.points.empty() && scene.IsSequence()
                                                ? scene.sequence_scans.begin()->second.points
                                                : scene.map_display.points);
  for (std::size_t i = 0; i < scene.estimated.Size(); ++i) bounds.Extend(scene.estimated.Position(i));
  return bounds;
}

}  // namespace

void HideLayers(const std::string& names, Layers& layers) {
  const std::pair<const char*, bool*> table[] = {
      {"map", &layers.map},           {"estimated", &layers.estimated},
      {"odometry", &layers.odometry}, {"ground-truth", &layers.ground_truth},
      {"loops", &layers.loops},       {"frame", &layers.frame}};
  std::stringstream in(names);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto it =
        std::find_if(std::begin(table), std::end(table), [&](const auto& e) { return name == e.first; });
    if (it == std::end(table))
      throw InputError(fmt::format(
          "--hide: unknown layer '{}' (map, estimated, odometry, ground-truth, loops, frame)", name));
    *it->second = false;
  }
}

bool ShowsScan(const ViewerScene& scene, const ViewState& state) {
  return state.layers.frame && !scene.ScanSource(state.frame).empty();
}

std::string DefaultMapColor(const ViewerScene& scene) {
  const std::vector<float>* weight = scene.map.Find("weight");
  return weight != nullptr && ColorChoices(scene.map).size() > 1 && !weight->empty() ? "weight" : "height";
}

// A saved bookmark of the scene (--camera NAME); InputError naming the file and the names it has.
static ViewCamera NamedCamera(const ViewerScene& scene, const std::string& name, const Eigen::Vector2i& size_px) {
  const std::optional<std::filesystem::path> file = BookmarksPath(scene);
  if (!file) throw InputError(fmt::format("--camera {}: a sequence quick look has no bookmarks", name));
  std::vector<std::string> names;
  for (const CameraBookmark& b : ReadBookmarks(*file)) {
    if (b.name == name) return BookmarkCamera(b, SceneBounds(scene), size_px.x(), size_px.y());
    names.push_back(b.name);
  }
  throw InputError(fmt::format("--camera {}: no such preset or bookmark in {} (saved: {})", name, file->string(),
                               names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
}

ViewCamera SceneCamera(const ViewerScene& scene, const ViewState& state, const std::string& camera_text,
                       const Eigen::Vector2i& size_px) {
  const CameraSpec spec = ParseCameraSpec(camera_text);
  if (spec.preset == CameraPreset::kBookmark) return NamedCamera(scene, spec.bookmark, size_px);
  Eigen::Vector3d focus = SceneBounds(scene).Valid() ? SceneBounds(scene).Center() : Eigen::Vector3d::Zero();
  Eigen::Vector3d heading = Eigen::Vector3d::UnitX();
  if (const auto pose = scene.PoseOfFrame(state.frame)) {
    focus = scene.estimated.Position(*pose);
    heading = scene.estimated.poses[*pose].linear().col(0);
  }
  return MakeCamera(spec, SceneBounds(scene), size_px.x(), size_px.y(), focus, heading);
}

int RunView(const ViewOptions& options, std::ostream& out) {
  ParseCameraSpec(options.camera);  // bad arguments before any slow work
  detail::MovingRenderScale();      // and a bad PGFF_VIEW_MOVING_SCALE
  if (const std::string problem = DisplayProblem(); !problem.empty()) throw RuntimeError(problem);
  if (options.benchmark_frames > 0) {
    RunBenchmark(options, out);
    return 0;
  }
  ViewerScene scene = OpenScene(options);
  ColorCloud(scene.map_display,
             options.state.map_color.empty() ? DefaultMapColor(scene) : options.state.map_color);
  for (const std::string& warning : scene.warnings) out << "pgff view: warning: " << warning << "\n";
  if (options.screenshot) {
    WriteScreenshot(scene, options, out);
    return 0;
  }
  SceneCamera(scene, options.state, options.camera, options.size_px);  // a bookmark name that is not saved
  return detail::RunWindow(scene, options);
}

}  // namespace pgff::viewer
