// `pgff view` as a library call (the CLI only parses): the interactive window, the non-interactive
// screenshot and the rendering benchmark, all built from the same ViewerScene and the same scene code
// (Open3D's Filament renderer through its GUI module; needs an X display, e.g. Xvfb).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>

#include "pgff/viewer/coloring.h"
#include "pgff/viewer/scene.h"
#include "pgff/viewer/view_camera.h"

namespace pgff::viewer {

struct Layers {
  bool map = true, estimated = true, odometry = true, ground_truth = true;
  bool loops = true;            ///< committed loop edges
  bool rejected_loops = false;  ///< the other hypotheses, coloured by outcome
  bool keyframes = false;  ///< the frames of loop hypotheses (most keyframes of a long run: off by default)
  bool frame = true;       ///< the current frame's pose and scan
};

/// --hide: a comma-separated list of map, estimated, odometry, ground-truth, loops, frame. Throws
/// InputError naming the unknown word and the choices.
void HideLayers(const std::string& names, Layers& layers);

/// What is shown; the side panel edits it.
struct ViewState {
  std::string map_color;              ///< attribute of ColorChoices; empty = DefaultMapColor
  std::string scan_color = "weight";  ///< the current frame's snapshot: weight, surprise or consensus
  long frame = -1;                    ///< current frame; -1 = none
  Layers layers;
  /// While the current frame's scan is drawn, the map is light grey and the colour bar is the scan's (the
  /// scan's points are also map points and would otherwise be hidden in it).
  bool grey_map_under_scan = true;
};

struct ViewOptions {
  std::filesystem::path path;  ///< results folder or .ply
  ViewState state;
  std::string camera = "orbit";  ///< ParseCameraSpec
  Eigen::Vector2i size_px = {1280, 800};
  std::optional<std::filesystem::path> screenshot;  ///< write this PNG (and PNG.json) and exit
  std::optional<std::filesystem::path> ground_truth;
  SceneOptions scene;
  bool full_resolution = false;
  int benchmark_frames = 0;  ///< > 0: time the first frame and this many orbit frames, then exit
  /// A sequence or log for a quick look (read by the CLI through the loaders): when not empty, these
  /// scans are shown instead of opening `path` as a results folder.
  std::map<long, AttributedCloud> sequence_scans;
  /// A results folder's input, for frames without a snapshot (ViewerScene::input_scans, input_note).
  InputScanReader input_scans;
  std::string input_note;
};

/// True when the current frame's scan is drawn (frame layer on and a snapshot of that frame).
bool ShowsScan(const ViewerScene& scene, const ViewState& state);

/// "weight" when the map has it, else "height".
std::string DefaultMapColor(const ViewerScene& scene);

/// Empty when an X display can be opened; else the reason and what to do (set DISPLAY or run under
/// xvfb-run).
std::string DisplayProblem();

/// The camera `ViewOptions::camera` names for this scene and state (follow looks at the current frame).
ViewCamera SceneCamera(const ViewerScene& scene, const ViewState& state, const std::string& camera_text,
                       const Eigen::Vector2i& size_px);

/// Opens the scene and runs the window, the screenshot or the benchmark. Returns the exit code. Throws
/// InputError for bad input (names the path or option) and RuntimeError when there is no display.
int RunView(const ViewOptions& options, std::ostream& out);

}  // namespace pgff::viewer
