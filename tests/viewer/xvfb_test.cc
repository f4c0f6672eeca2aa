// `pgff view` end to end under an Xvfb the test starts itself (skipped when Xvfb is not installed): the
// screenshots of a synthetic results folder and of a simulated run are checked for content (not blank,
// the colour bar's colours, the map in the bar's colours, the trajectory and the current frame where the
// projection of their poses through the screenshot's camera says), colourings are switched, a frame is
// scrubbed to, and the window runs until it is closed. Without a display the command fails clearly.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "../render/synthetic_results.h"
#include "pgff/render/colormap.h"
#include "pgff/render/image.h"
#include "pgff/viewer/scene.h"
#include "pgff/viewer/bookmarks.h"
#include "pgff/viewer/view_camera.h"
#include "xvfb_server.h"

namespace pgff::viewer {
namespace {

namespace fs = std::filesystem;
using render::Rgba8;

constexpr Rgba8 kEstimatedColor{31, 119, 180, 255};  // viewer/src/o3d_scene.h
constexpr Rgba8 kFrameColor{255, 215, 0, 255};

struct Result {
  int exit_code = -1;
  std::string output;
};

// The command under `timeout` (every run is bounded), stdout and stderr together.
Result RunPgff(const std::string& display_env, const std::string& args, int timeout_s = 120) {
  const std::string cmd =
      fmt::format("{} timeout -k 5 {} '{}' {} 2>&1", display_env, timeout_s, PGFF_BINARY, args);
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

int MaxChannelDifference(Rgba8 a, Rgba8 b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// True when a pixel within radius_px of `at` has `color` (within tolerance per channel).
bool ColorNear(const render::Image& image, const Eigen::Vector2d& at, Rgba8 color, int radius_px = 3,
               int tolerance = 8) {
  const int cx = static_cast<int>(at.x()), cy = static_cast<int>(at.y());
  for (int y = cy - radius_px; y <= cy + radius_px; ++y)
    for (int x = cx - radius_px; x <= cx + radius_px; ++x)
      if (x >= 0 && y >= 0 && x < image.width && y < image.height &&
          MaxChannelDifference(image.At(x, y), color) <= tolerance)
        return true;
  return false;
}

struct Shot {
  render::Image image;
  nlohmann::json info;
  ViewCamera camera;
};

Eigen::Vector3d Vec3(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Shot ReadShot(const fs::path& png) {
  Shot shot;
  shot.image = render::ReadPng(png);
  std::ifstream(png.string() + ".json") >> shot.info;
  const nlohmann::json& c = shot.info.at("camera");
  shot.camera.eye_world = Vec3(c.at("eye_world"));
  shot.camera.center_world = Vec3(c.at("center_world"));
  shot.camera.up_world = Vec3(c.at("up_world"));
  shot.camera.fov_y_deg = c.at("fov_y_deg");
  shot.camera.near_m = c.at("near_m");
  shot.camera.far_m = c.at("far_m");
  shot.camera.width_px = c.at("width_px");
  shot.camera.height_px = c.at("height_px");
  return shot;
}

// Every row of the bar is the colormap at its height (max at the top), exactly: the bar is pasted after
// rendering.
void ExpectColorBar(const Shot& shot, render::Colormap colormap) {
  const nlohmann::json& bar = shot.info.at("color_bar_px");
  const int x = bar.at("x").get<int>() + bar.at("width").get<int>() / 2, y0 = bar.at("y"),
            h = bar.at("height");
  ASSERT_GT(h, 10);
  for (int k = 0; k < h; k += h / 10) {
    const Rgba8 expected = render::MapColor(colormap, 1.0 - static_cast<double>(k) / (h - 1));
    EXPECT_EQ(shot.image.At(x, y0 + k), expected) << "bar row " << k;
  }
}

// Pixels left of the bar whose colour is one of the colormap's (the map drawn in the bar's colours).
std::size_t PixelsInColormap(const Shot& shot, render::Colormap colormap) {
  std::vector<Rgba8> palette;
  for (int i = 0; i < 64; ++i) palette.push_back(render::MapColor(colormap, i / 63.0));
  const int bar_x = shot.info.at("color_bar_px").at("x");
  std::size_t count = 0;
  for (int y = 0; y < shot.image.height; ++y)
    for (int x = 0; x < bar_x - 2; ++x)
      for (const Rgba8& c : palette)
        if (MaxChannelDifference(shot.image.At(x, y), c) <= 4 &&
            MaxChannelDifference(c, {255, 255, 255}) > 30) {
          ++count;
          break;
        }
  return count;
}

// Share of every 5th estimated pose with the estimate's colour within 3 px of its projection.
double TrajectoryHitRate(const Shot& shot, const ViewerScene& scene) {
  int tried = 0, hit = 0;
  for (std::size_t i = 0; i < scene.estimated.Size(); i += 5) {
    const auto px = shot.camera.Project(scene.estimated.Position(i));
    if (!px || px->x() < 0 || px->y() < 0 || px->x() >= shot.camera.width_px ||
        px->y() >= shot.camera.height_px)
      continue;
    ++tried;
    hit += ColorNear(shot.image, *px, kEstimatedColor) ? 1 : 0;
  }
  return tried > 0 ? static_cast<double>(hit) / tried : 0.0;
}

class ViewerXvfb : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string xvfb = testing::XvfbServer::FindXvfb();
    if (xvfb.empty()) {
      skip_reason_ = "Xvfb is not installed (apt-get install xvfb)";
      return;
    }
    server_ = new testing::XvfbServer;
    std::string error;
    if (!server_->Start(xvfb, 15.0, &error)) {
      skip_reason_ = error;
      return;
    }
    root_ = render::testing::FreshDir("viewer_xvfb");
    render::testing::WriteSyntheticResults(root_ / "synthetic");
  }
  static void TearDownTestSuite() {
    delete server_;  // stops Xvfb
    server_ = nullptr;
    // PGFF_KEEP_TEST_DIRS=1 keeps the folders and screenshots for a look.
    const char* keep = std::getenv("PGFF_KEEP_TEST_DIRS");
    if (!root_.empty() && (keep == nullptr || std::string(keep) != "1")) fs::remove_all(root_);
  }
  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
  }

  static Result View(const std::string& args, int timeout_s = 120) {
    return RunPgff("DISPLAY=" + server_->Display(), "view " + args, timeout_s);
  }
  static Shot Screenshot(const fs::path& dir, const std::string& name, const std::string& args) {
    const fs::path png = root_ / (name + ".png");
    const Result r =
        View(fmt::format("'{}' --screenshot '{}' --size 800x600 {}", dir.string(), png.string(), args));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return ReadShot(png);
  }

  static inline testing::XvfbServer* server_ = nullptr;
  static inline std::string skip_reason_;
  static inline fs::path root_;
};

TEST_F(ViewerXvfb, MapByWeightShowsTheBarTheMapInItsColoursAndTheTrajectoryWhereItsPosesProject) {
  const fs::path dir = root_ / "synthetic";
  const Shot shot = Screenshot(dir, "weight_top", "--color weight --camera top --hide odometry,ground-truth");
  ASSERT_EQ(shot.image.width, 800);
  EXPECT_GT(render::CountPixelsUnlike(shot.image, {255, 255, 255, 255}, 10), 800u * 600 / 20);  // not blank
  EXPECT_EQ(shot.info.at("colormap"), "viridis");
  ExpectColorBar(shot, render::Colormap::kViridis);
  EXPECT_GT(PixelsInColormap(shot, render::Colormap::kViridis), 20000u);
  EXPECT_GE(TrajectoryHitRate(shot, LoadScene(dir)), 0.9);
}

TEST_F(ViewerXvfb, ASavedBookmarkIsTheScreenshotsCameraByNameAndAnUnsavedNameIsAnError) {
  const fs::path dir = root_ / "synthetic";
  const ViewerScene scene = LoadScene(dir);
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < scene.estimated.Size(); ++i) center += scene.estimated.Position(i);
  center /= static_cast<double>(scene.estimated.Size());
  const Eigen::Vector3d eye = center + Eigen::Vector3d(-30, -40, 50);
  SaveBookmark(*BookmarksPath(scene), {"overview", eye, center, Eigen::Vector3d::UnitZ(), 50.0});
  const Shot shot = Screenshot(dir, "bookmark", "--camera overview --hide odometry,ground-truth");
  EXPECT_LT((shot.camera.eye_world - eye).norm(), 1e-6);
  EXPECT_LT((shot.camera.center_world - center).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(shot.camera.fov_y_deg, 50.0);
  EXPECT_GE(TrajectoryHitRate(shot, scene), 0.9);  // drawn through that camera
  const Result missing = View(fmt::format("'{}' --screenshot '{}' --camera nowhere", dir.string(),
                                          (root_ / "nowhere.png").string()));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("saved: overview"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(root_ / "nowhere.png"));
  fs::remove(*BookmarksPath(scene));
}

TEST_F(ViewerXvfb, SwitchingTheColouringChangesTheBarAndTheMapColours) {
  const fs::path dir = root_ / "synthetic";
  const Shot weight =
      Screenshot(dir, "switch_weight", "--color weight --camera orbit --hide odometry,ground-truth");
  const Shot height =
      Screenshot(dir, "switch_height", "--color height --camera orbit --hide odometry,ground-truth");
  EXPECT_EQ(height.info.at("colormap"), "turbo");
  EXPECT_EQ(height.info.at("map_color"), "height");
  ExpectColorBar(height, render::Colormap::kTurbo);
  EXPECT_GT(PixelsInColormap(height, render::Colormap::kTurbo), 20000u);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < weight.image.pixels.size(); ++i)
    changed += MaxChannelDifference(weight.image.pixels[i], height.image.pixels[i]) > 30 ? 1 : 0;
  EXPECT_GT(changed, 5000u);
  EXPECT_GE(TrajectoryHitRate(height, LoadScene(dir)), 0.8);  // orbit: the walls hide a few poses
}

TEST_F(ViewerXvfb, ScrubbingToAFrameDrawsItsPoseAndItsScan) {
  const fs::path dir = root_ / "synthetic";
  const ViewerScene scene = LoadScene(dir);
  const Shot none = Screenshot(dir, "frame_none", "--camera top");
  const Shot with_scan = Screenshot(dir, "frame_100", "--camera top --frame 100 --scan-color weight");
  const Shot no_scan = Screenshot(dir, "frame_50", "--camera top --frame 50");
  EXPECT_EQ(with_scan.info.at("frame"), 100);
  const auto p100 = with_scan.camera.Project(scene.estimated.Position(*scene.PoseOfFrame(100)));
  const auto p50 = no_scan.camera.Project(scene.estimated.Position(*scene.PoseOfFrame(50)));
  ASSERT_TRUE(p100 && p50);
  EXPECT_TRUE(ColorNear(with_scan.image, *p100, kFrameColor, 5));
  EXPECT_TRUE(ColorNear(no_scan.image, *p50, kFrameColor, 5));
  EXPECT_FALSE(ColorNear(none.image, *p50, kFrameColor, 5));
  std::size_t scan_pixels = 0, marker_only = 0;
  for (std::size_t i = 0; i < none.image.pixels.size(); ++i) {
    scan_pixels += MaxChannelDifference(none.image.pixels[i], with_scan.image.pixels[i]) > 30 ? 1 : 0;
    marker_only += MaxChannelDifference(none.image.pixels[i], no_scan.image.pixels[i]) > 30 ? 1 : 0;
  }
  EXPECT_GT(scan_pixels, marker_only + 2000);  // frame 100 has a snapshot (6000 points), frame 50 none
}

TEST_F(ViewerXvfb, OpensASimulatedRunFolderAndABarePly) {
  const fs::path seq = root_ / "seq", out = root_ / "run";
  Result r =
      RunPgff("", fmt::format("simulate --world corridor --duration 20 --quiet --out '{}'", seq.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunPgff("", fmt::format("run '{}' --quiet --out '{}'", seq.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Shot run = Screenshot(out, "sim_run", "--camera top --frame 100 --hide odometry,ground-truth");
  EXPECT_GT(render::CountPixelsUnlike(run.image, {255, 255, 255, 255}, 10), 800u * 600 / 50);
  ExpectColorBar(run, render::Colormap::kViridis);  // map.ply of pgff run has weight
  EXPECT_GE(TrajectoryHitRate(run, LoadScene(out)), 0.8);
  const Shot ply = Screenshot(out / "map.ply", "bare_ply", "--color height");
  EXPECT_GT(render::CountPixelsUnlike(ply.image, {255, 255, 255, 255}, 10), 800u * 600 / 50);
  ExpectColorBar(ply, render::Colormap::kTurbo);
}

TEST_F(ViewerXvfb, TheWindowRunsUntilItIsClosed) {
  // `timeout` ends the window after 8 s (exit 124): it opened, drew and kept running without a crash.
  const Result r = View(fmt::format("'{}' --frame 100", (root_ / "synthetic").string()), 8);
  EXPECT_EQ(r.exit_code, 124) << r.output;
  EXPECT_EQ(r.output.find("failed"), std::string::npos) << r.output;
}

// The window driven through real X events (xdotool): a click gives the 3D view the focus (and P writes what
// the view shows, until it does), three right arrows step three frames, P, a drag orbits the camera, P again.
class WindowDriver {
 public:
  WindowDriver(std::string display, fs::path cwd) : display_(std::move(display)), cwd_(std::move(cwd)) {}
  ~WindowDriver() {
    if (!pid_file().empty() && fs::exists(pid_file()))
      Run(fmt::format("kill $(cat '{}') 2>/dev/null", pid_file().string()));
  }
  bool Start(const fs::path& folder, const std::string& args) {
    Run(fmt::format("cd '{}' && (DISPLAY={} timeout -k 5 300 '{}' view '{}' {} > view.log 2>&1 & echo $! > view.pid)",
                    cwd_.string(), display_, PGFF_BINARY, folder.string(), args));
    for (int i = 0; i < 120 && window_.empty(); ++i) {
      window_ = Output(fmt::format("DISPLAY={} xdotool search --name 'pgff view' 2>/dev/null | head -1", display_));
      if (window_.empty()) ::usleep(500'000);
    }
    return !window_.empty();
  }
  void Do(const std::string& xdotool_args) {
    Run(fmt::format("DISPLAY={} xdotool {}", display_, xdotool_args));
    ::usleep(300'000);
  }
  const std::string& window() const { return window_; }
  std::string Log() const { return Output(fmt::format("cat '{}'", (cwd_ / "view.log").string())); }
  // Clicks the view's corner (the focus) and presses P until a capture appears: while the window draws its
  // first frames on a loaded machine the first events can be lost (measured: 2 of 6 runs wrote nothing
  // after one click and one P). Returns the newest capture's number, 0 when none came.
  int FocusAndCapture() {
    for (int attempt = 0; attempt < 6; ++attempt) {
      const int before = Captures();
      Do(fmt::format("mousemove --window {} 5 5 click 1", window_));
      Do(fmt::format("key --window {} p", window_));
      for (int i = 0; i < 80 && Captures() == before; ++i) ::usleep(250'000);
      if (Captures() > before) {
        ::usleep(1'000'000);  // a P of an earlier attempt may still be on its way
        return Captures();
      }
    }
    return 0;
  }
  int Captures() const {
    int n = 0;
    while (fs::exists(cwd_ / fmt::format("pgff_view_{}.png.json", n + 1))) ++n;
    return n;
  }
  // The capture's JSON once the window has written it (Filament renders it on a later frame).
  std::optional<nlohmann::json> WaitForCapture(int n) const {
    const fs::path json = cwd_ / fmt::format("pgff_view_{}.png.json", n);
    // Up to 120 s: on a loaded machine llvmpipe can take tens of seconds for the window's first frames.
    for (int i = 0; i < 480 && !fs::exists(json); ++i) ::usleep(250'000);
    if (!fs::exists(json)) return std::nullopt;
    std::ifstream in(json);
    return nlohmann::json::parse(in);
  }

 private:
  fs::path pid_file() const { return cwd_ / "view.pid"; }
  static void Run(const std::string& cmd) { (void)std::system(cmd.c_str()); }
  static std::string Output(const std::string& cmd) {
    std::string out;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (pipe == nullptr) return out;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    ::pclose(pipe);
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  }
  std::string display_, window_;
  fs::path cwd_;
};

TEST_F(ViewerXvfb, KeysStepFramesADragOrbitsAndPWritesWhatTheWindowShows) {
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "xdotool is not installed (apt-get install xdotool; scripts/install_deps.sh has it)";
  const fs::path cwd = root_ / "window";
  fs::create_directories(cwd);
  WindowDriver window(server_->Display(), cwd);
  ASSERT_TRUE(window.Start(root_ / "synthetic", "--frame 10 --camera top")) << window.Log();
  const std::string w = "--window " + window.window();
  const int n = window.FocusAndCapture();
  ASSERT_GT(n, 0) << window.Log();
  for (int i = 0; i < 3; ++i) window.Do(fmt::format("key {} Right", w));
  window.Do(fmt::format("key {} p", w));
  const std::optional<nlohmann::json> first = window.WaitForCapture(n + 1);
  ASSERT_TRUE(first) << window.Log();
  EXPECT_EQ(first->at("frame").get<long>(), 13) << "three right arrows from frame 10";
  const render::Image image = render::ReadPng(cwd / fmt::format("pgff_view_{}.png", n + 1));
  EXPECT_EQ(image.width, first->at("camera").at("width_px").get<int>());
  EXPECT_GT(render::CountPixelsUnlike(image, {255, 255, 255, 255}, 10),
            static_cast<std::size_t>(image.width) * image.height / 50)
      << "not blank";
  window.Do(fmt::format("mousemove {} 300 300 mousedown 1", w));
  for (int x = 320; x <= 500; x += 30) window.Do(fmt::format("mousemove {} {} 330", w, x));
  window.Do("mouseup 1");
  window.Do(fmt::format("key {} p", w));
  const std::optional<nlohmann::json> second = window.WaitForCapture(n + 2);
  ASSERT_TRUE(second) << window.Log();
  const auto eye = [](const nlohmann::json& j) { return Vec3(j.at("camera").at("eye_world")); };
  const auto center = [](const nlohmann::json& j) { return Vec3(j.at("camera").at("center_world")); };
  EXPECT_GT((eye(*second) - eye(*first)).norm(), 1.0) << "the drag moved the camera";
  EXPECT_NEAR((eye(*second) - center(*second)).norm(), (eye(*first) - center(*first)).norm(),
              0.05 * (eye(*first) - center(*first)).norm())
      << "an orbit keeps the distance to the centre";
  EXPECT_EQ(second->at("frame").get<long>(), 13);
  EXPECT_NE(window.Log().find(fmt::format("pgff_view_{}.png", n + 2)), std::string::npos) << window.Log();
}

// Picking through real X events: ctrl+click on the projection of an estimated pose jumps to its frame, and
// a plain click on a drawn point shows that point, whose position projects back within 5 px of the click.
// The window's capture JSON carries the pick ("picked": the panel's text).
TEST_F(ViewerXvfb, CtrlClickOnAPoseJumpsToItsFrameAndAClickPicksThePointUnderIt) {
  if (std::system("command -v xdotool > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "xdotool is not installed (apt-get install xdotool; scripts/install_deps.sh has it)";
  const fs::path dir = root_ / "synthetic";
  const fs::path cwd = root_ / "window_pick";
  fs::create_directories(cwd);
  WindowDriver window(server_->Display(), cwd);
  ASSERT_TRUE(window.Start(dir, "--frame 10 --camera top --hide odometry,ground-truth")) << window.Log();
  const std::string w = "--window " + window.window();
  const int n = window.FocusAndCapture();  // a click in a corner: the focus, and no pose near it
  ASSERT_GT(n, 0) << window.Log();
  const Shot shot1 = ReadShot(cwd / fmt::format("pgff_view_{}.png", n));
  const ViewerScene scene = LoadScene(dir);
  // A pose two thirds along the trajectory, inside the view: its frame is far from frame 10.
  std::optional<Eigen::Vector2d> pose_px;
  long pose_frame = -1;
  for (std::size_t i = scene.estimated.Size() * 2 / 3; i < scene.estimated.Size() && !pose_px; ++i) {
    const auto px = shot1.camera.Project(scene.estimated.Position(i));
    if (px && px->x() > 20 && px->y() > 20 && px->x() < shot1.camera.width_px - 80 &&
        px->y() < shot1.camera.height_px - 20) {
      pose_px = px;
      pose_frame = scene.pose_frames[i];
    }
  }
  ASSERT_TRUE(pose_px) << "no pose in view";
  ASSERT_GT(pose_frame, 30);
  // XTEST events (no --window) for the modifier: the pointer is already over the window.
  window.Do(
      fmt::format("mousemove {} {} {}", w, static_cast<int>(pose_px->x()), static_cast<int>(pose_px->y())));
  window.Do("keydown ctrl click 1 keyup ctrl");
  window.Do(fmt::format("key {} p", w));
  const std::optional<nlohmann::json> second = window.WaitForCapture(n + 1);
  ASSERT_TRUE(second) << window.Log();
  const long jumped = second->at("frame").get<long>();
  EXPECT_LE(std::abs(jumped - pose_frame), 3) << "ctrl+click at the pose of frame " << pose_frame;
  EXPECT_EQ(second->at("picked").get<std::string>(), fmt::format("pose of frame {}", jumped));
  // A drawn map point: a pixel of the map's colours, away from the trajectory and the colour bar.
  const Shot shot2 = ReadShot(cwd / fmt::format("pgff_view_{}.png", n + 1));
  std::optional<Eigen::Vector2i> point_px;
  for (int y = 100; y < shot2.image.height - 100 && !point_px; y += 7) {
    for (int x = 100; x < shot2.image.width - 150 && !point_px; x += 7) {
      const Rgba8 c = shot2.image.At(x, y);
      if (MaxChannelDifference(c, {255, 255, 255}) > 60 && MaxChannelDifference(c, kEstimatedColor) > 60 &&
          (Eigen::Vector2d(x, y) - *pose_px).norm() > 40)
        point_px = Eigen::Vector2i(x, y);
    }
  }
  ASSERT_TRUE(point_px) << "no map pixel found";
  window.Do(fmt::format("mousemove {} {} {} click 1", w, point_px->x(), point_px->y()));
  window.Do(fmt::format("key {} p", w));
  const std::optional<nlohmann::json> third = window.WaitForCapture(n + 2);
  ASSERT_TRUE(third) << window.Log();
  const std::string picked = third->at("picked").get<std::string>();
  EXPECT_TRUE(picked.starts_with("map point ") ||
              picked.starts_with(fmt::format("frame {} scan point ", jumped)))
      << picked;
  double x = 0, y = 0, z = 0;
  const std::size_t line = picked.find("\nx ");
  ASSERT_NE(line, std::string::npos) << picked;
  ASSERT_EQ(std::sscanf(picked.c_str() + line, "\nx %lf y %lf z %lf", &x, &y, &z), 3) << picked;
  const auto back = shot2.camera.Project({x, y, z});
  ASSERT_TRUE(back) << picked;
  EXPECT_LE((*back - point_px->cast<double>()).norm(), 5.5) << picked;
}

TEST(ViewerNoDisplay, FailsWithExitOneAndSaysWhatToDo) {
  const fs::path dir = render::testing::FreshDir("viewer_no_display");
  render::testing::WriteSyntheticResults(dir, {.frames = 20, .map_points = 100, .snapshot_points = 10});
  const Result r = RunPgff(
      "env -u DISPLAY", fmt::format("view '{}' --screenshot '{}'", dir.string(), (dir / "x.png").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("set DISPLAY or run under xvfb-run"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pgff::viewer
