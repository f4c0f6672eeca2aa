// Picking without a GUI: which trajectory pose or map point is under a pixel of a given camera.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "pgff/mapping/attributed_cloud.h"
#include "pgff/viewer/scene.h"
#include "pgff/viewer/view_camera.h"

namespace pgff::viewer {

/// The estimated pose whose projection is nearest to `pixel` within `max_distance_px`, and its frame.
struct PosePick {
  std::size_t pose = 0;
  long frame = -1;  ///< scene.pose_frames[pose]
  double distance_px = 0;
};
std::optional<PosePick> PickPose(const ViewerScene& scene, const ViewCamera& camera,
                                 const Eigen::Vector2d& pixel, double max_distance_px = 8.0);

/// The point of `cloud` nearest to `p_world` within `max_distance_m` (a depth-buffer pick gives p_world).
std::optional<std::size_t> NearestPoint(const AttributedCloud& cloud, const Eigen::Vector3d& p_world,
                                        double max_distance_m);

}  // namespace pgff::viewer
