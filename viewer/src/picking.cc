#include "pgff/viewer/picking.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace pgff::viewer {

std::optional<PosePick> PickPose(const ViewerScene& scene, const ViewCamera& camera,
                                 const Eigen::Vector2d& pixel, double max_distance_px) {
  std::optional<PosePick> best;
  for (std::size_t i = 0; i < scene.estimated.Size(); ++i) {
    const auto projected = camera.Project(scene.estimated.Position(i));
    if (!projected) continue;
    const double d = (*projected - pixel).norm();
    if (d > max_distance_px || (best && d >= best->distance_px)) continue;
    best = PosePick{i, i < scene.pose_frames.size() ? scene.pose_frames[i] : -1, d};
  }
  return best;
}

std::optional<std::size_t> NearestPoint(const AttributedCloud& cloud, const Eigen::Vector3d& p_world,
                                        double max_distance_m) {
  std::optional<std::size_t> best;
  double best_d2 = max_distance_m * max_distance_m;
  const Eigen::Vector3f p = p_world.cast<float>();
  for (std::size_t i = 0; i < cloud.Size(); ++i) {
    const double d2 = (cloud.points[i] - p).squaredNorm();
    if (d2 <= best_d2) best_d2 = d2, best = i;
  }
  return best;
}

std::optional<PointPick> PickPoint(const AttributedCloud& cloud, const ViewCamera& camera,
                                   const Eigen::Vector2d& pixel, double max_distance_px) {
  const Eigen::Vector3d forward = (camera.center_world - camera.eye_world).normalized();
  std::vector<PointPick> candidates;
  double nearest_px = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cloud.Size(); ++i) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const auto projected = camera.Project(p);
    if (!projected) continue;
    const double d = (*projected - pixel).norm();
    if (d > max_distance_px) continue;
    candidates.push_back({i, d, (p - camera.eye_world).dot(forward)});
    nearest_px = std::min(nearest_px, d);
  }
  std::optional<PointPick> best;
  for (const PointPick& c : candidates) {
    if (c.distance_px > nearest_px + 1.0) continue;
    if (!best || c.depth_m < best->depth_m) best = c;
  }
  return best;
}

std::vector<std::pair<std::string, float>> PointAttributes(const AttributedCloud& cloud, std::size_t index) {
  std::vector<std::pair<std::string, float>> values;
  if (index >= cloud.Size()) return values;
  for (const PointAttribute& a : cloud.attributes)
    values.emplace_back(a.name, index < a.values.size() ? a.values[index] : NAN);
  return values;
}

std::string DescribePoint(const AttributedCloud& cloud, std::size_t index, const std::string& what) {
  if (index >= cloud.Size()) return "";
  const Eigen::Vector3f& p = cloud.points[index];
  std::string text =
      fmt::format("{} point {}\nx {:.3f}  y {:.3f}  z {:.3f} m", what, index, p.x(), p.y(), p.z());
  for (const auto& [name, value] : PointAttributes(cloud, index))
    text += std::isfinite(value) ? fmt::format("\n{} {:.4g}", name, value) : fmt::format("\n{} -", name);
  return text;
}

std::optional<std::string> PickDrawnPoint(const ViewerScene& scene, const ViewState& state,
                                          const AttributedCloud& scan, const ViewCamera& camera,
                                          const Eigen::Vector2d& pixel, double max_distance_px) {
  const auto in_scan = PickPoint(scan, camera, pixel, max_distance_px);
  std::optional<PointPick> in_map;
  if (state.layers.map) in_map = PickPoint(scene.map_display, camera, pixel, max_distance_px);
  if (in_scan && (!in_map || in_scan->depth_m <= in_map->depth_m + 1e-3))
    return DescribePoint(scan, in_scan->index, fmt::format("frame {} scan", state.frame));
  if (in_map) return DescribePoint(scene.map_display, in_map->index, "map");
  return std::nullopt;
}

}  // namespace pgff::viewer
