#include "pgff/sim/kitti_trajectory.h"

#include <cmath>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"

namespace pgff::sim {

Eigen::Isometry3d KittiVeloToCam0Seq00To02() {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRows<3>() << 4.276802385584e-04, -9.999672484946e-01, -8.084491683471e-03, -1.198459927713e-02,  //
      -7.210626507497e-03, 8.081198471645e-03, -9.999413164504e-01, -5.403984729748e-02,                //
      9.999738645903e-01, 4.859485810390e-04, -7.206933692422e-03, -2.921968648686e-01;
  return Eigen::Isometry3d(T);
}

Eigen::Matrix3d KittiZUpFromCamera() {
  Eigen::Matrix3d R_zup_cam;
  R_zup_cam << 0.0, 0.0, 1.0,  //
      -1.0, 0.0, 0.0,          //
      0.0, -1.0, 0.0;
  return R_zup_cam;
}

Eigen::Matrix3d LevellingRotation(const Trajectory& poses) {
  Eigen::Vector3d mean_up = Eigen::Vector3d::Zero();
  for (const Eigen::Isometry3d& T : poses.poses) mean_up += T.linear().col(2);
  PGFF_CHECK(mean_up.norm() > 0.0, "no poses, or body z axes that cancel out");
  return Eigen::Quaterniond::FromTwoVectors(mean_up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Trajectory KittiPosesToZUpWorld(const Trajectory& kitti_poses, const KittiGroundTruthOptions& options) {
  PGFF_CHECK(options.rate_hz > 0.0, "rate_hz must be > 0 (got {})", options.rate_hz);
  Trajectory out;
  if (kitti_poses.Empty()) return out;
  const Eigen::Isometry3d T_cam_body = options.T_cam0_velo * options.T_velo_body;
  Eigen::Isometry3d T_world_cam0 = Eigen::Isometry3d::Identity();
  T_world_cam0.linear() = KittiZUpFromCamera();
  for (std::size_t k = 0; k < kitti_poses.Size(); ++k) {
    const TimeNs stamp_ns = options.start_stamp_ns + SecondsToNs(static_cast<double>(k) / options.rate_hz);
    out.Add(stamp_ns, T_world_cam0 * kitti_poses.poses[k] * T_cam_body);
  }
  Eigen::Isometry3d T_level = Eigen::Isometry3d::Identity();
  if (options.level) T_level.linear() = LevellingRotation(out);
  T_level.translation() = -(T_level * out.poses.front()).translation();
  for (Eigen::Isometry3d& T : out.poses) T = T_level * T;
  return out;
}

Trajectory ReadKittiGroundTruth(const std::filesystem::path& path, const KittiGroundTruthOptions& options) {
  const Trajectory kitti_poses = ReadKitti(path);
  if (!kitti_poses.frame_ids.empty()) {
    throw InputError(
        fmt::format("{}: ground truth has frame indices; expected 12 numbers per line", path.string()));
  }
  return KittiPosesToZUpWorld(kitti_poses, options);
}

}  // namespace pgff::sim
