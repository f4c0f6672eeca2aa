#include <Eigen/Geometry>
#include <cmath>

#include "pgff/graph/keyframes.h"

namespace pgff {

bool KeyframeSelector::IsKeyframe(const Eigen::Isometry3d& T_world_body) {
  if (!last_) {
    last_ = T_world_body;
    return true;
  }
  const Eigen::Isometry3d T_last_body = last_->inverse() * T_world_body;
  const double distance_m = T_last_body.translation().norm();
  // AngleAxis of a rotation matrix gives the angle in [0, pi].
  const double angle_deg = Eigen::AngleAxisd(T_last_body.rotation()).angle() * 180.0 / M_PI;
  if (distance_m < params_.distance_m && angle_deg < params_.angle_deg) return false;
  last_ = T_world_body;
  return true;
}

}  // namespace pgff
