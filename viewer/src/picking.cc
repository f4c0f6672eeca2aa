#include "pgff/viewer/picking.h"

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

}  // namespace pgff::viewer
