// One results folder as a session of a multi-session map (issue 24, `pgff merge`): its corrected poses
// (trajectory_tum.txt, T_world_body in the session's own world frame), its keyframes chosen as the run
// chose them (KeyframeSelector over odometry_tum.txt), and their scans re-read from the input named in
// run.json: a results folder does not hold the keyframe scans.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/graph/keyframes.h"
#include "pgff/lie/se3.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff::merge {

struct MergeSession {
  std::string name;  ///< the folder's name
  std::filesystem::path dir;
  std::string input;         ///< run.json input.path
  Trajectory trajectory;     ///< trajectory_tum.txt: corrected T_world_body per frame, session frame
  std::vector<std::size_t> keyframe_pose_index;  ///< index into trajectory of each keyframe
  std::vector<KeyframeScan> scans;                ///< one per keyframe, body frame at the scan end
  /// Per keyframe, the filter's pose covariance in the graph's [rho; phi] order (PoseCovarianceFromFilter
  /// of odometry_covariance.csv); empty for a folder written without that file.
  std::vector<lie::Matrix6d> keyframe_covariances_xi;
  MappingSessionParams params;                    ///< from config_resolved.yaml
  std::size_t frames_read = 0;                    ///< input frames read to find the keyframes

  const Eigen::Isometry3d& KeyframePose(std::size_t k) const { return trajectory.poses[keyframe_pose_index[k]]; }
  TimeNs KeyframeStamp(std::size_t k) const { return trajectory.stamps_ns[keyframe_pose_index[k]]; }
};

/// Reads the folder and its input. The scans are preprocessed as the run did (point stride, range
/// filter, deskew to the scan end, keyframe voxel size), with one difference: the in-sweep motion for the
/// deskew is the constant velocity between the odometry poses of the previous and this frame, not the IMU
/// propagation (the folder keeps no IMU state; the difference is second order in the sweep time).
/// Throws InputError naming the folder or file when run.json, the trajectories or the configuration are
/// missing or broken, when the input cannot be opened, or when a keyframe's frame is not in the input.
MergeSession LoadMergeSession(const std::filesystem::path& dir);

}  // namespace pgff::merge
