// Picking without a GUI: which trajectory pose or map point is under a pixel of a given camera.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pgff/mapping/attributed_cloud.h"
#include "pgff/viewer/scene.h"
#include "pgff/viewer/view_camera.h"
#include "pgff/viewer/viewer.h"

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

/// The displayed point under a pixel: of the points whose projection is within `max_distance_px` of
/// the pixel (the ray through it), the one nearest the eye among those within 1 px of the nearest
/// projection (a point in front hides the ones behind it; a point a pixel away still wins over a far one
/// straight under the cursor only when it is in front).
struct PointPick {
  std::size_t index = 0;  ///< into the cloud
  double distance_px = 0;
  double depth_m = 0;  ///< along the viewing direction
};
std::optional<PointPick> PickPoint(const AttributedCloud& cloud, const ViewCamera& camera,
                                   const Eigen::Vector2d& pixel, double max_distance_px = 5.0);

/// The point's position and every attribute of the cloud at it (file order; NaN stays NaN).
std::vector<std::pair<std::string, float>> PointAttributes(const AttributedCloud& cloud, std::size_t index);

/// Panel text of a picked point: "<what> point N", "x y z (m)" and one line per attribute.
std::string DescribePoint(const AttributedCloud& cloud, std::size_t index, const std::string& what);

/// What a click on `pixel` picks among the drawn clouds: the current frame's scan (`scan`, as drawn) and
/// the map's display cloud when its layer is on; the front one when both have a point there. The panel
/// text of DescribePoint, or nullopt when no drawn point is within `max_distance_px`.
std::optional<std::string> PickDrawnPoint(const ViewerScene& scene, const ViewState& state,
                                          const AttributedCloud& scan, const ViewCamera& camera,
                                          const Eigen::Vector2d& pixel, double max_distance_px = 5.0);

}  // namespace pgff::viewer
