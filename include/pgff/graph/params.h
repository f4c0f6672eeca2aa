// Keyframes and the pose graph (Ceres).
#pragma once

#include <string>

#include "pgff/common/params.h"

namespace pgff {

struct KeyframeParams {
  double distance_m = 1.0;           ///< new keyframe after this much translation
  double angle_deg = 10.0;           ///< ... or this much rotation
  double scan_voxel_size_m = 0.2;    ///< keyframe scans are stored downsampled at this resolution

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("distance_m", distance_m, "m", "keyframe translation threshold");
    v("angle_deg", angle_deg, "deg", "keyframe rotation threshold");
    v("scan_voxel_size_m", scan_voxel_size_m, "m", "voxel size of stored keyframe scans");
  }
};

struct PoseGraphParams {
  std::string loop_loss = "cauchy";  ///< cauchy | huber | none: robust loss on loop edges
  double loop_loss_scale = 1.0;      ///< scale of the robust loss (in whitened residual units)
  int max_iterations = 100;          ///< Ceres iterations per optimisation

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("loop_loss", loop_loss, "", "cauchy|huber|none: robust loss of loop edges");
    v("loop_loss_scale", loop_loss_scale, "", "robust loss scale");
    v("max_iterations", max_iterations, "", "Ceres iterations per optimisation");
  }
};

}  // namespace pgff
