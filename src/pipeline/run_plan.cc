// Decisions MapSequence takes before and around the frame loop: mode and extrinsic, which frames become
// snapshots, and the parameters of the mapping session.
#include <fmt/format.h>

#include "pgff/common/error.h"
#include "pgff/pipeline/map_sequence.h"
#include "pgff/pipeline/odometry_setup.h"
#include "run_steps.h"

namespace pgff::pipeline {

RunPlan PlanRun(const PgffConfig& config, const loaders::SequenceInfo& info, const std::string& input_name) {
  RunPlan plan;
  plan.lidar_only = config.run.mode == RunMode::kLidarOnly || (config.run.mode == RunMode::kAuto && !info.has_imu);
  if (!plan.lidar_only && !info.has_imu) {
    throw InputError(fmt::format("{}: no IMU stream, but --mode lidar-inertial was asked for", input_name));
  }
  plan.imu_ignored = plan.lidar_only && info.has_imu;
  plan.T_imu_lidar = info.extrinsic_known ? info.T_imu_lidar : ConfigExtrinsic(config.sensor);
  if (plan.lidar_only && !info.extrinsic_known) plan.T_imu_lidar = Eigen::Isometry3d::Identity();
  return plan;
}

bool IsSnapshotFrame(std::size_t index, std::optional<std::size_t> num_frames) {
  if (!num_frames || *num_frames < 10) return index > 0 && index % 100 == 0;
  for (int k = 1; k <= 5; ++k) {
    if (index == *num_frames * static_cast<std::size_t>(k) / 6) return true;
  }
  return false;
}

AttributedCloud SnapshotCloud(const LioFrameOutput& out, const Eigen::Isometry3d& T_imu_lidar) {
  AttributedCloud cloud;
  PointAttribute intensity{"intensity", {}}, surprise{"surprise", {}}, consensus{"consensus", {}},
      weight{"weight", {}};
  const Eigen::Isometry3f T_world_lidar = (out.state.T_world_imu() * T_imu_lidar).cast<float>();
  const Scan& scan = out.deskewed_scan;
  for (std::size_t k = 0; k < out.registration_indices.size(); ++k) {
    const std::size_t i = out.registration_indices[k];
    cloud.points.push_back(T_world_lidar * scan.points_lidar[i]);
    intensity.values.push_back(scan.intensity.empty() ? 0.f : scan.intensity[i]);
    surprise.values.push_back(out.weights.surprise[k]);
    consensus.values.push_back(out.weights.consensus[k]);
    weight.values.push_back(out.weights.weight[k]);
  }
  cloud.attributes = {intensity, surprise, consensus, weight};
  return cloud;
}

}  // namespace pgff::pipeline
