#include "window_benchmark.h"

#include <fmt/format.h>
#include <open3d/visualization/gui/Events.h>
#include <open3d/visualization/gui/SceneWidget.h>
#include <open3d/visualization/rendering/Open3DScene.h>

#include <Eigen/Core>

#include "o3d_scene.h"
#include "x11_display.h"

namespace pgff::viewer::detail {

namespace gui = open3d::visualization::gui;

namespace {

constexpr double kStep_deg = 0.5;        // camera turn per tick
constexpr double kPhaseTimeout_s = 180;  // a phase reports what it counted after this long

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

gui::MouseEvent Button(gui::MouseEvent::Type type, int x, int y) {
  return gui::MouseEvent::MakeButtonEvent(type, x, y, 0, gui::MouseButton::LEFT, 1);
}

}  // namespace

WindowBenchmark::WindowBenchmark(int frames, double load_s, std::ostream& out)
    : frames_(frames), load_s_(load_s), out_(out) {}

void WindowBenchmark::StartPhase(Phase phase) {
  phase_ = phase;
  phase_t0_ = Clock::now();
  presented_ = 0;
  step_ = 0;
}

bool WindowBenchmark::PhaseOver() {
  return presented_ >= frames_ || Seconds(Clock::now() - phase_t0_) > kPhaseTimeout_s;
}

void WindowBenchmark::Report(const char* what) {
  const double s = Seconds(Clock::now() - phase_t0_);
  out_ << fmt::format("  window orbit ({}): {} frames on screen in {:.2f} s = {:.1f} frames/s ({} camera steps)\n",
                      what, presented_, s, presented_ / s, step_);
  out_.flush();
}

bool WindowBenchmark::FirstFrame(gui::SceneWidget& widget, long frames_drawn, bool new_frame) {
  if (frames_drawn == 0 || !new_frame) return false;
  const gui::Rect& f = widget.GetFrame();
  out_ << fmt::format("  window, {}x{} px 3D view: time to first frame {:.2f} s\n", f.width, f.height,
                      load_s_ + Seconds(Clock::now() - t0_));
  StartPhase(Phase::kMoving);
  widget.Mouse(Button(gui::MouseEvent::BUTTON_DOWN, f.x + f.width / 2, f.y + f.height / 2));
  return true;
}

// A mouse button held down (pressed in FirstFrame) keeps SceneWidget in its fast quality as a user's drag
// does (it returns to the best quality 0.2 s after the release); the camera turns by code, as when still.
// Synthetic drag events did not reach the screen, and a wheel event of no travel makes Open3D's dolly
// set an invalid projection.
bool WindowBenchmark::StepMoving(gui::SceneWidget& widget, const ViewCamera& orbit) {
  if (PhaseOver()) {
    Report("camera moving");
    const gui::Rect& f = widget.GetFrame();
    widget.Mouse(Button(gui::MouseEvent::BUTTON_UP, f.x + f.width / 2, f.y + f.height / 2));
    phase_ = Phase::kSettle;
    return true;
  }
  ++step_;
  ApplyCamera(*widget.GetScene()->GetCamera(), Orbit(orbit, kStep_deg * step_));
  widget.ForceRedraw();
  return true;
}

bool WindowBenchmark::StepStill(gui::SceneWidget& widget, const ViewCamera& orbit) {
  if (PhaseOver()) {
    Report("camera still: every drawn point");
    phase_ = Phase::kDone;
    return false;
  }
  ++step_;
  ApplyCamera(*widget.GetScene()->GetCamera(), Orbit(orbit, kStep_deg * step_));
  widget.ForceRedraw();
  return true;
}

bool WindowBenchmark::Tick(gui::SceneWidget& widget, const ViewCamera& orbit, const gui::Rect& screen_rect,
                           long frames_drawn) {
  if (phase_ == Phase::kDone) return false;
  const std::uint64_t signature =
      ScreenSignature(screen_rect.x, screen_rect.y, screen_rect.width, screen_rect.height);
  const bool new_frame = signature != last_signature_;
  last_signature_ = signature;
  switch (phase_) {
    case Phase::kFirstFrame:
      return FirstFrame(widget, frames_drawn, new_frame);
    case Phase::kMoving:
      presented_ += new_frame ? 1 : 0;
      return StepMoving(widget, orbit);
    case Phase::kSettle:  // SceneWidget returns to its best quality 0.2 s after the drag
      if (widget.GetRenderQuality() == gui::SceneWidget::Quality::BEST) StartPhase(Phase::kStill);
      return false;
    case Phase::kStill:
      presented_ += new_frame ? 1 : 0;
      return StepStill(widget, orbit);
    case Phase::kDone:
      break;
  }
  return false;
}

}  // namespace pgff::viewer::detail
