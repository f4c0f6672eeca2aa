// Carrying a pose-graph correction from the keyframes to every frame of the run.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace pgff {

/// Corrected T_world_body of every frame: frame f, whose preceding keyframe k was taken at frame
/// keyframe_frame_indices[k] <= f, gets corrected_keyframe_poses[k] * (T_odom_k^-1 T_odom_f), i.e. the
/// odometry's relative motion since that keyframe applied to the keyframe's corrected pose. Frames before
/// the first keyframe are carried by the first keyframe. keyframe_frame_indices: strictly increasing,
/// < odometry_poses.size(), one per corrected pose (checked).
std::vector<Eigen::Isometry3d> CorrectFramePoses(
    const std::vector<Eigen::Isometry3d>& odometry_poses,
    const std::vector<std::size_t>& keyframe_frame_indices,
    const std::vector<Eigen::Isometry3d>& corrected_keyframe_poses);

}  // namespace pgff
