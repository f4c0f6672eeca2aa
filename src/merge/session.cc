#include "pgff/merge/session.h"

#include <fmt/format.h>

#include <map>

#include "pgff/app/config_loader.h"
#include "pgff/common/error.h"
#include "pgff/graph/information.h"
#include "pgff/imu/deskew.h"
#include "pgff/lie/so3.h"
#include "pgff/loaders/open_sequence.h"
#include "pgff/odometry/preprocess.h"
#include "pgff/pipeline/map_sequence.h"
#include "pgff/pipeline/odometry_setup.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"

namespace pgff::merge {

namespace {

namespace fs = std::filesystem;

std::vector<std::size_t> SelectKeyframes(const Trajectory& odometry, const KeyframeParams& params) {
  KeyframeSelector selector(params);
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < odometry.Size(); ++i) {
    if (selector.IsKeyframe(odometry.poses[i])) indices.push_back(i);
  }
  return indices;
}

// The in-sweep motion: pose i-1 moving at the constant velocity that reaches pose i (DeskewToScanEnd
// extrapolates the first entry for points before it).
std::vector<ImuPoseSample> SweepPoses(const Trajectory& odometry, std::size_t i) {
  ImuPoseSample end;
  end.stamp_ns = odometry.stamps_ns[i];
  end.R_world_imu = odometry.poses[i].linear();
  end.p_world_imu = odometry.poses[i].translation();
  if (i == 0) return {end};
  ImuPoseSample start;
  start.stamp_ns = odometry.stamps_ns[i - 1];
  start.R_world_imu = odometry.poses[i - 1].linear();
  start.p_world_imu = odometry.poses[i - 1].translation();
  const double dt_s = NsToSeconds(end.stamp_ns - start.stamp_ns);
  if (dt_s > 0.0) {
    start.v_world_imu = (end.p_world_imu - start.p_world_imu) / dt_s;
    start.omega_imu_rad_s = lie::LogSO3(start.R_world_imu.transpose() * end.R_world_imu) / dt_s;
    end.v_world_imu = start.v_world_imu;
    end.omega_imu_rad_s = start.omega_imu_rad_s;
  }
  return {start, end};
}

struct ScanReader {
  const LioParams& lio;
  const Eigen::Isometry3d& T_imu_lidar;
  double voxel_m;

  KeyframeScan Read(Scan scan, const Trajectory& odometry, std::size_t pose_index) const {
    KeepEveryNth(scan, lio.preprocess.point_stride);
    FilterRange(scan, lio.blind_m, lio.max_range_m);
    if (lio.preprocess.deskew != DeskewMode::kNone && scan.HasTime()) {
      DeskewToScanEnd(scan, SweepPoses(odometry, pose_index), T_imu_lidar, scan.EndStampNs());
    }
    KeyframeScanSource source;
    source.scan = &scan;
    source.T_body_lidar = T_imu_lidar;
    return MakeKeyframeScan(source, voxel_m);
  }
};

std::string RequireString(const nlohmann::json& run, const char* section, const char* key, const fs::path& file) {
  if (!run.contains(section) || !run[section].contains(key) || !run[section][key].is_string()) {
    throw InputError(fmt::format("{}: no string {}.{} (expected the run's input)", file.string(), section, key));
  }
  return run[section][key].get<std::string>();
}

}  // namespace

MergeSession LoadMergeSession(const fs::path& dir) {
  MergeSession s;
  s.dir = dir;
  s.name = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  const fs::path run_path = dir / results::kRunJson;
  std::string error;
  const nlohmann::json run = results::ReadJsonFile(run_path, &error);
  if (run.is_null()) throw InputError(fmt::format("{}: {}", run_path.string(), error.empty() ? "missing" : error));
  s.input = RequireString(run, "input", "path", run_path);
  const std::string format = run["input"].value("format", std::string("auto"));
  PgffConfig config;
  ApplyConfigFile(dir / results::kConfigResolved, config);
  s.params = MakeSessionParams(config);
  s.trajectory = results::ReadFinalTrajectory(dir);
  const results::OdometryWithCovariance read = results::ReadOdometryWithCovariance(dir);
  const Trajectory& odometry = read.poses;
  if (odometry.Size() != s.trajectory.Size() || odometry.stamps_ns != s.trajectory.stamps_ns) {
    throw InputError(fmt::format("{}: odometry and trajectory poses differ in number or stamps", dir.string()));
  }
  s.keyframe_pose_index = SelectKeyframes(odometry, s.params.keyframes);
  if (s.keyframe_pose_index.empty()) throw InputError(fmt::format("{}: no poses, so no keyframes", dir.string()));
  if (!read.covariances.empty()) {
    for (std::size_t i : s.keyframe_pose_index)
      s.keyframe_covariances_xi.push_back(PoseCovarianceFromFilter(read.covariances[i], odometry.poses[i].rotation()));
  }

  loaders::LoaderOptions loader_options;
  loader_options.synthesize_point_time = config.preprocess.missing_time == MissingTimePolicy::kAzimuth;
  const auto source = loaders::OpenSequence(s.input, format, loaders::FrameRange{}, loader_options);
  const pipeline::RunPlan plan = pipeline::PlanRun(config, source->Info(), s.input);
  LioParams lio = MakeLioParams(config);
  const ScanReader reader{lio, plan.T_imu_lidar, s.params.keyframes.scan_voxel_size_m};
  std::map<TimeNs, std::size_t> wanted;  // scan end stamp -> keyframe number
  for (std::size_t k = 0; k < s.keyframe_pose_index.size(); ++k) wanted[s.KeyframeStamp(k)] = k;
  s.scans.resize(s.keyframe_pose_index.size());
  std::size_t found = 0;
  while (found < wanted.size()) {
    std::optional<loaders::Frame> frame = source->Next();
    if (!frame) break;
    ++s.frames_read;
    const auto it = wanted.find(frame->scan.EndStampNs());
    if (it == wanted.end()) continue;
    s.scans[it->second] = reader.Read(std::move(frame->scan), odometry, s.keyframe_pose_index[it->second]);
    ++found;
  }
  if (found < wanted.size()) {
    throw InputError(fmt::format("{}: {} of {} keyframe scans of {} not found (input ended after {} frames)",
                                 s.input, wanted.size() - found, wanted.size(), dir.string(), s.frames_read));
  }
  return s;
}

}  // namespace pgff::merge
