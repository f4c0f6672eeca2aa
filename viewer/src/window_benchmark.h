// The window half of `pgff view --benchmark` (internal): orbit frames driven through the GUI's own frame
// loop, as a user sees them (scene rendered into the widget's texture, the panel drawn, the buffer
// swapped to the X server), not the offscreen read-back.
#pragma once

#include <chrono>
#include <cstdint>
#include <ostream>

#include "pgff/viewer/view_camera.h"

namespace open3d::visualization::gui {
class SceneWidget;
struct Rect;
}  // namespace open3d::visualization::gui

namespace pgff::viewer::detail {

class WindowBenchmark {
 public:
  /// `frames` presented frames per phase; `load_s` the scene's load time, counted into the time to first
  /// frame.
  WindowBenchmark(int frames, double load_s, std::ostream& out);

  /// Called on every tick of the window. Like a user's drag, every tick moves the camera and asks for a
  /// redraw; Filament skips frames while the renderer is behind, so a frame counts when it reaches the
  /// screen (ScreenSignature of the widget's `screen_rect` changes). Both phases turn the camera `orbit`
  /// by code; the moving one keeps SceneWidget in its fast quality (LOD, render scale) as a user's drag
  /// does. Returns true when the window must redraw.
  bool Tick(open3d::visualization::gui::SceneWidget& widget, const ViewCamera& orbit,
            const open3d::visualization::gui::Rect& screen_rect, long frames_drawn);
  bool Done() const { return phase_ == Phase::kDone; }

 private:
  enum class Phase { kFirstFrame, kMoving, kSettle, kStill, kDone };
  using Clock = std::chrono::steady_clock;

  bool FirstFrame(open3d::visualization::gui::SceneWidget& widget, long frames_drawn, bool new_frame);
  bool StepMoving(open3d::visualization::gui::SceneWidget& widget, const ViewCamera& orbit);
  bool StepStill(open3d::visualization::gui::SceneWidget& widget, const ViewCamera& orbit);
  void StartPhase(Phase phase);
  bool PhaseOver();
  void Report(const char* what);

  int frames_;
  double load_s_;
  std::ostream& out_;
  Phase phase_ = Phase::kFirstFrame;
  Clock::time_point t0_ = Clock::now(), phase_t0_;
  std::uint64_t last_signature_ = 0;
  int presented_ = 0;  ///< frames that reached the screen in this phase
  int step_ = 0;       ///< camera steps (ticks) in this phase
};

}  // namespace pgff::viewer::detail
