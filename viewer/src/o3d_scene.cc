#include "o3d_scene.h"

#include <fmt/format.h>
#include <open3d/geometry/LineSet.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/visualization/rendering/Camera.h>
#include <open3d/visualization/rendering/MaterialRecord.h>
#include <open3d/visualization/rendering/Open3DScene.h>
#include <open3d/visualization/rendering/Scene.h>
#include <open3d/visualization/rendering/View.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "pgff/common/error.h"
#include "pgff/results/ply.h"

namespace pgff::viewer::detail {

namespace rendering = open3d::visualization::rendering;

namespace {

// With post-processing off (PrepareView) Filament writes the vertex colours as given: a colour-bar colour
// comes out of the renderer as itself.
Eigen::Vector3d Srgb(render::Rgba8 c) {
  return Eigen::Vector3d(c.r, c.g, c.b) / 255.0;
}

rendering::MaterialRecord PointMaterial(float size_px) {
  rendering::MaterialRecord m;
  m.shader = "defaultUnlit";
  m.point_size = size_px;
  return m;
}

rendering::MaterialRecord LineMaterial(float width_px) {
  rendering::MaterialRecord m;
  m.shader = "unlitLine";
  m.line_width = width_px;
  return m;
}

void AddCloud(rendering::Open3DScene& o3d, const std::string& name, const AttributedCloud& cloud,
              const std::vector<render::Rgba8>& colors, float size_px) {
  if (cloud.Size() == 0) return;
  open3d::geometry::PointCloud pc;
  pc.points_.reserve(cloud.Size());
  pc.colors_.reserve(cloud.Size());
  for (std::size_t i = 0; i < cloud.Size(); ++i) {
    pc.points_.push_back(cloud.points[i].cast<double>());
    pc.colors_.push_back(Srgb(colors[i]));
  }
  o3d.AddGeometry(name, &pc, PointMaterial(size_px));
  // The subsample drawn while the camera moves (Open3DScene 0.16 names it NAME.__fast__) in 1-pixel
  // points: fewer fragments per point on llvmpipe, and a moving view needs no fat points.
  const std::string fast_name = name + ".__fast__";
  if (o3d.HasGeometry(fast_name))
    o3d.GetScene()->OverrideMaterial(fast_name, PointMaterial(kInteractivePointSize_px));
}

void AddPolyline(rendering::Open3DScene& o3d, const std::string& name, const Trajectory& trajectory,
                 render::Rgba8 color, float width_px) {
  if (trajectory.Size() < 2) return;
  open3d::geometry::LineSet lines;
  for (std::size_t i = 0; i < trajectory.Size(); ++i) {
    lines.points_.push_back(trajectory.Position(i));
    if (i > 0) lines.lines_.emplace_back(static_cast<int>(i - 1), static_cast<int>(i));
  }
  lines.colors_.assign(lines.lines_.size(), Srgb(color));
  o3d.AddGeometry(name, &lines, LineMaterial(width_px));
}

render::Rgba8 LoopColor(const std::string& status) {
  if (status == "committed") return kLoopColor;
  if (status == "rejected") return {120, 120, 120, 255};
  return {160, 200, 230, 255};  // pruned, expired, pending
}

void AddLoops(rendering::Open3DScene& o3d, const ViewerScene& scene, const Layers& layers) {
  open3d::geometry::LineSet lines;
  for (const LoopSegment& loop : scene.loops) {
    const bool committed = loop.status == "committed";
    if ((committed && !layers.loops) || (!committed && !layers.rejected_loops)) continue;
    // A staple up from each pose and across: a loop closes on a revisit, so its two poses are close
    // after the correction and a straight segment between them would hide in the trajectory.
    const int first = static_cast<int>(lines.points_.size());
    const Eigen::Vector3d lift(0, 0, kLoopLift_m);
    const Eigen::Vector3d staple[] = {loop.query_world, loop.query_world + lift, loop.match_world + lift,
                                      loop.match_world};
    lines.points_.insert(lines.points_.end(), std::begin(staple), std::end(staple));
    for (int k = 0; k < 3; ++k) {
      lines.lines_.emplace_back(first + k, first + k + 1);
      lines.colors_.push_back(Srgb(LoopColor(loop.status)));
    }
  }
  if (!lines.lines_.empty()) o3d.AddGeometry("loops", &lines, LineMaterial(3.0f));
}

void AddMarkers(rendering::Open3DScene& o3d, const std::string& name,
                const std::vector<Eigen::Vector3d>& points, render::Rgba8 color, float size_px) {
  if (points.empty()) return;
  open3d::geometry::PointCloud pc;
  pc.points_ = points;
  pc.colors_.assign(points.size(), Srgb(color));
  o3d.AddGeometry(name, &pc, PointMaterial(size_px));
}

Coloring ScanColoring(const AttributedCloud& scan, const ViewState& state) {
  return ColorCloud(scan, ScanColorAttribute(scan, state.scan_color));
}

void AddFrame(rendering::Open3DScene& o3d, const ViewerScene& scene, const ViewState& state) {
  const auto pose = scene.PoseOfFrame(state.frame);
  if (pose) AddMarkers(o3d, "frame_pose", {scene.estimated.Position(*pose)}, kFrameColor, 14.0f);
  if (!ShowsScan(scene, state)) return;
  const AttributedCloud scan = scene.FrameScan(state.frame);
  AddCloud(o3d, "frame_scan", scan, ScanColoring(scan, state).colors, 4.0f);
}

}  // namespace

Coloring UpdateMapLayer(rendering::Open3DScene& o3d, const ViewerScene& scene, const ViewState& state) {
  if (o3d.HasGeometry("map")) o3d.RemoveGeometry("map");
  const std::string by = state.map_color.empty() ? DefaultMapColor(scene) : state.map_color;
  Coloring coloring = ColorCloud(scene.map_display, by);
  if (ShowsScan(scene, state) && state.grey_map_under_scan) {
    std::fill(coloring.colors.begin(), coloring.colors.end(), kMapGrey);
    if (state.layers.map) AddCloud(o3d, "map", scene.map_display, coloring.colors, 2.0f);
    return ScanColoring(scene.FrameScan(state.frame), state);
  }
  if (state.layers.map) AddCloud(o3d, "map", scene.map_display, coloring.colors, 2.0f);
  return coloring;
}

void UpdateFrameLayers(rendering::Open3DScene& o3d, const ViewerScene& scene, const ViewState& state) {
  for (const char* name : {"frame_pose", "frame_scan"})
    if (o3d.HasGeometry(name)) o3d.RemoveGeometry(name);
  if (state.layers.frame) AddFrame(o3d, scene, state);
}

Coloring BuildScene(rendering::Open3DScene& o3d, const ViewerScene& scene, const ViewState& state) {
  o3d.ClearGeometry();
  Coloring coloring = UpdateMapLayer(o3d, scene, state);
  const Layers& layers = state.layers;
  if (layers.ground_truth && scene.ground_truth)
    AddPolyline(o3d, "ground_truth", *scene.ground_truth, kGroundTruthColor, 2.0f);
  if (layers.odometry) AddPolyline(o3d, "odometry", scene.odometry, kOdometryColor, 2.0f);
  if (layers.estimated) AddPolyline(o3d, "estimated", scene.estimated, kEstimatedColor, 3.0f);
  AddLoops(o3d, scene, layers);
  if (layers.keyframes) {
    std::vector<Eigen::Vector3d> keyframes;
    for (long frame : scene.keyframes)
      if (const auto pose = scene.PoseOfFrame(frame)) keyframes.push_back(scene.estimated.Position(*pose));
    AddMarkers(o3d, "keyframes", keyframes, kKeyframeColor, 4.0f);
  }
  UpdateFrameLayers(o3d, scene, state);
  return coloring;
}

void PrepareView(rendering::Open3DScene& o3d) {
  const Eigen::Vector3d bg = Srgb(kBackground);
  o3d.SetBackground(
      {static_cast<float>(bg.x()), static_cast<float>(bg.y()), static_cast<float>(bg.z()), 1.0f});
  // No post-processing: unlit points need no tone mapping or FXAA, the colours stay exact (tone mapping
  // would treat them as linear and re-encode them), and llvmpipe draws a frame about 4x faster without it.
  o3d.GetView()->SetPostProcessing(false);
  o3d.SetDownsampleThreshold(kInteractivePoints);
  // Every layer is unlit, so lights only cost time: with the sun's shadows on, Filament draws every point
  // a second time into the shadow map (on llvmpipe this and MSAA halved the frame rate, viewer/README.md).
  // The view's default is 4x MSAA; points and 1-3 px lines do not need it.
  o3d.GetView()->SetSampleCount(1);
  o3d.GetView()->SetShadowing(false, rendering::View::ShadowType::kPCF);
  o3d.GetScene()->EnableSunLight(false);
  o3d.GetScene()->EnableIndirectLight(false);
}

void ApplyCamera(rendering::Camera& o3d_camera, const ViewCamera& camera) {
  o3d_camera.SetProjection(camera.fov_y_deg, static_cast<double>(camera.width_px) / camera.height_px,
                           camera.near_m, camera.far_m, rendering::Camera::FovType::Vertical);
  o3d_camera.LookAt(camera.center_world.cast<float>(), camera.eye_world.cast<float>(),
                    camera.up_world.cast<float>());
}

float MovingRenderScale() {
  static const float scale = [] {
    const char* env = std::getenv("PGFF_VIEW_MOVING_SCALE");
    if (env == nullptr || *env == '\0') return kDefaultMovingRenderScale;
    char* end = nullptr;
    const float value = std::strtof(env, &end);
    if (*end != '\0' || !(value > 0.0f && value <= 1.0f))
      throw InputError(fmt::format("PGFF_VIEW_MOVING_SCALE={}: not a render scale in (0, 1]", env));
    return value;
  }();
  return scale;
}

std::string ResourcePath() {
  if (const char* env = std::getenv("PGFF_OPEN3D_RESOURCES"); env != nullptr && *env != '\0') return env;
  return PGFF_OPEN3D_RESOURCES_DIR;
}

}  // namespace pgff::viewer::detail
