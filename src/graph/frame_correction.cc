#include "pgff/graph/frame_correction.h"

#include "pgff/common/error.h"

namespace pgff {

std::vector<Eigen::Isometry3d> CorrectFramePoses(
    const std::vector<Eigen::Isometry3d>& odometry_poses,
    const std::vector<std::size_t>& keyframe_frame_indices,
    const std::vector<Eigen::Isometry3d>& corrected_keyframe_poses) {
  PGFF_CHECK(keyframe_frame_indices.size() == corrected_keyframe_poses.size(),
             "{} keyframe frame indices for {} corrected poses", keyframe_frame_indices.size(),
             corrected_keyframe_poses.size());
  for (std::size_t k = 0; k < keyframe_frame_indices.size(); ++k) {
    PGFF_CHECK(keyframe_frame_indices[k] < odometry_poses.size(), "keyframe frame {} beyond {} frames",
               keyframe_frame_indices[k], odometry_poses.size());
    PGFF_CHECK(k == 0 || keyframe_frame_indices[k] > keyframe_frame_indices[k - 1],
               "keyframe frame indices not increasing at {}", k);
  }
  if (keyframe_frame_indices.empty()) return odometry_poses;

  std::vector<Eigen::Isometry3d> corrected(odometry_poses.size());
  std::size_t k = 0;  // the keyframe carrying frame f: the last one at or before f (or the first)
  for (std::size_t f = 0; f < odometry_poses.size(); ++f) {
    while (k + 1 < keyframe_frame_indices.size() && keyframe_frame_indices[k + 1] <= f) ++k;
    const Eigen::Isometry3d& T_odom_k = odometry_poses[keyframe_frame_indices[k]];
    corrected[f] = corrected_keyframe_poses[k] * (T_odom_k.inverse() * odometry_poses[f]);
  }
  return corrected;
}

}  // namespace pgff
