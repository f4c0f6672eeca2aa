#include "pgff/sim/sequence.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "pgff/common/rng.h"
#include "pgff/lie/so3.h"
#include "pgff/sim/revisits.h"

namespace pgff::sim {

namespace {

// Independent random streams of one simulation, so that e.g. changing the IMU does not change the world.
enum Stream : std::uint64_t { kWorldStream = 1, kMotionStream = 2, kImuStream = 3, kLidarStream = 4 };

RouteTrajectoryParams MotionParams(const SimulationParams& p) {
  const bool vehicle = p.motion == "vehicle" || (p.motion == "auto" && p.world_params.vehicle_mode);
  return vehicle ? RouteTrajectoryParams::Vehicle() : RouteTrajectoryParams::Walking();
}

}  // namespace

ValidationErrors SimulationParams::Validate() const {
  ValidationErrors e;
  const auto& kinds = WorldKinds();
  Require(e, std::find(kinds.begin(), kinds.end(), world) != kinds.end(), "world",
          fmt::format("must be one of {} (got '{}')", fmt::join(kinds, "|"), world));
  const auto models = LidarModelNames();
  Require(e, std::find(models.begin(), models.end(), sensor) != models.end(), "sensor",
          fmt::format("must be one of {} (got '{}')", fmt::join(models, "|"), sensor));
  RequireOneOf(e, motion, {"auto", "walking", "vehicle"}, "motion");
  Require(e, duration_s >= 0.0, "duration_s", fmt::format("must be >= 0 (got {})", duration_s));
  RequireInRange(e, imu_rate_hz, 50.0, 2000.0, "imu_rate_hz");
  RequirePositive(e, loop_radius_m, "loop_radius_m");
  Require(e, loop_min_gap_s >= 0.0, "loop_min_gap_s", "must be >= 0");
  AppendWithPrefix(e, world_params.Validate(), "world_params");
  AppendWithPrefix(e, lidar.Validate(), "lidar");
  return e;
}

Eigen::Isometry3d SimulationParams::T_imu_lidar() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d rpy = rpy_imu_lidar_deg * M_PI / 180.0;
  T.linear() = lie::RotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
  T.translation() = t_imu_lidar_m;
  return T;
}

SequenceSimulator::SequenceSimulator(const SimulationParams& params) : params_(params) {
  const ValidationErrors errors = params_.Validate();
  if (!errors.empty()) throw InputError(fmt::format("invalid simulation: {}", fmt::join(errors, "; ")));
  const Rng root(params_.seed);
  Rng world_rng = root.Split(kWorldStream);
  world_ = BuildWorld(params_.world, params_.world_params, world_rng);
  model_ = LidarModelByName(params_.sensor);
  imu_preset_ = ImuPresetByName(params_.imu_preset);
  if (!params_.noise) imu_preset_ = NoiseFree(imu_preset_);
  Rng motion_rng = root.Split(kMotionStream);
  trajectory_ = std::make_unique<SplineTrajectory>(
      SplineTrajectory::FromRoute(world_.route, MotionParams(params_), motion_rng, &timing_));
  double end_s = trajectory_->EndTime();
  if (params_.duration_s > 0.0) end_s = std::min(end_s, trajectory_->StartTime() + params_.duration_s);
  num_frames_ =
      static_cast<std::size_t>(std::floor((end_s - trajectory_->StartTime()) * model_.scan_rate_hz + 1e-9));
  Rng imu_rng = root.Split(kImuStream);
  imu_ = SynthesizeImu(*trajectory_, imu_preset_, params_.imu_rate_hz, trajectory_->StartTime(),
                       ScanStartTime(num_frames_), params_.start_stamp_ns, imu_rng);
  caster_ = std::make_unique<RayCaster>(world_);
}

SequenceSimulator::~SequenceSimulator() = default;

TimeNs SequenceSimulator::ScanStartStamp(std::size_t i) const {
  // Exact integer arithmetic: 10 Hz gives stamps exactly 100 ms apart.
  const double period_ns = 1e9 / model_.scan_rate_hz;
  return params_.start_stamp_ns + static_cast<TimeNs>(std::llround(period_ns * static_cast<double>(i)));
}

Scan SequenceSimulator::SimulateFrame(std::size_t i, ScanTruth* truth) {
  PGFF_CHECK(i < num_frames_, "frame {} of {}", i, num_frames_);
  LidarSimParams lidar = params_.lidar;
  lidar.noise = lidar.noise && params_.noise;
  ScanRequest request;
  request.start_time_s = ScanStartTime(i);
  request.start_stamp_ns = ScanStartStamp(i);
  request.seed = Rng(params_.seed).Split(kLidarStream).Split(i).NextU64();
  request.T_imu_lidar = params_.T_imu_lidar();
  Scan scan = SimulateScan(*caster_, *trajectory_, model_, lidar, request, truth);
  scan.duration_s = NsToSeconds(ScanEndStamp(i) - ScanStartStamp(i));
  return scan;
}

Trajectory SequenceSimulator::GroundTruthAtScanEnds() const {
  Trajectory gt;
  for (std::size_t i = 0; i < num_frames_; ++i) {
    gt.Add(ScanEndStamp(i), trajectory_->Evaluate(ScanStartTime(i + 1)).T_world_body());
  }
  return gt;
}

Trajectory SequenceSimulator::GroundTruthAtImuRate() const {
  Trajectory gt;
  for (const ImuSample& s : imu_.samples) {
    const double t = trajectory_->StartTime() + NsToSeconds(s.stamp_ns - params_.start_stamp_ns);
    gt.Add(s.stamp_ns, trajectory_->Evaluate(t).T_world_body());
  }
  return gt;
}

std::vector<eval::LoopTruth> SequenceSimulator::TrueRevisits() const {
  const Trajectory gt = GroundTruthAtScanEnds();
  std::vector<double> times(gt.Size());
  for (std::size_t i = 0; i < gt.Size(); ++i) times[i] = ScanStartTime(i + 1);
  return FindTrueRevisits(gt.poses, times, params_.loop_radius_m, params_.loop_min_gap_s);
}

std::vector<SequenceSimulator::FrameSegment> SequenceSimulator::SegmentsAsFrames() const {
  // Along-route distance of each waypoint, then its time, then the frame that contains that time.
  std::vector<double> distance_m(world_.route.size(), 0.0);
  for (std::size_t k = 1; k < world_.route.size(); ++k) {
    distance_m[k] =
        distance_m[k - 1] + (world_.route[k].position_world - world_.route[k - 1].position_world).norm();
  }
  auto frame_at_distance = [&](double d) {
    const auto it = std::lower_bound(distance_m.begin(), distance_m.end(), d);
    const std::size_t k = std::min<std::size_t>(it - distance_m.begin(), timing_.waypoint_time_s.size() - 1);
    const double t = timing_.waypoint_time_s[k];
    return std::min<std::size_t>(static_cast<std::size_t>(std::max(0.0, t * model_.scan_rate_hz)),
                                 num_frames_ == 0 ? 0 : num_frames_ - 1);
  };
  std::vector<FrameSegment> out;
  for (const RouteSegment& s : world_.segments) {
    out.push_back({s.label, frame_at_distance(s.start_m), frame_at_distance(s.end_m)});
  }
  return out;
}

}  // namespace pgff::sim
