#include "pgff/odometry/lio.h"

#include <chrono>
#include <cmath>

#include "pgff/common/error.h"
#include "pgff/imu/deskew.h"
#include "pgff/imu/propagation.h"
#include "pgff/odometry/preprocess.h"

namespace pgff {

namespace {

class Stopwatch {
 public:
  double LapMs() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// FrameDiagnostics' pose sigmas: sqrt(trace / 3) of the position block (m) and the rotation block (deg).
void SetPoseSigmas(const state::Cov& P, double& sigma_pos_m, double& sigma_rot_deg) {
  sigma_pos_m = std::sqrt(P.block<3, 3>(state::kPos, state::kPos).trace() / 3.0);
  sigma_rot_deg = std::sqrt(P.block<3, 3>(state::kRot, state::kRot).trace() / 3.0) * 180.0 / M_PI;
}

}  // namespace

LioOdometry::LioOdometry(const LioParams& params, const Eigen::Isometry3d& T_imu_lidar,
                         std::unique_ptr<PointWeighting> weighting)
    : params_(params),
      T_imu_lidar_(T_imu_lidar),
      weighting_(std::move(weighting)),
      initializer_(params.imu),
      map_(params.map),
      iekf_(params.iekf, params.gnc, params.use_gnc),
      motion_model_(params.motion_model) {}

bool LioOdometry::Initialise(const ImuSamples& imu, LioFrameOutput& out) {
  out.diagnostics.note = "imu initialisation";
  for (const ImuSample& sample : imu) initializer_.Add(sample);
  if (!initializer_.WindowComplete()) return false;
  const StaticInitResult init = initializer_.Initialize();
  if (!init.ok) {
    // Moving during the window: start a new one (FAST-LIO2 would initialise anyway, biased).
    init_failure_ = init.report.failure;
    initializer_.Reset();
    return false;
  }
  state_ = init.state;
  P_ = init.P;
  params_.imu = WithInitialisedAccelScale(params_.imu, init.report);
  initialized_ = true;
  out.diagnostics.note = "";
  return true;
}

void LioOdometry::Preprocess(const Scan& scan, const std::vector<ImuPoseSample>& poses, LioFrameOutput& out) const {
  out.deskewed_scan = scan;
  Scan& s = out.deskewed_scan;
  KeepEveryNth(s, params_.preprocess.point_stride);
  FilterRange(s, params_.blind_m, params_.max_range_m);
  CorrectElevation(s, params_.preprocess.elevation_correction_deg);
  const bool deskew = params_.preprocess.deskew != DeskewMode::kNone && s.HasTime();
  if (deskew) out.diagnostics.deskewed = DeskewToScanEnd(s, poses, T_imu_lidar_, scan.EndStampNs()).deskewed;
  out.registration_indices = VoxelDownsampleIndices(s.points_lidar, params_.preprocess.voxel_size_m);
  out.diagnostics.points_used = out.registration_indices.size();
}

std::vector<Eigen::Vector3d> LioOdometry::RegistrationPointsImu(const LioFrameOutput& out) const {
  std::vector<Eigen::Vector3d> points_imu;
  points_imu.reserve(out.registration_indices.size());
  for (std::size_t i : out.registration_indices) {
    points_imu.push_back(T_imu_lidar_ * out.deskewed_scan.points_lidar[i].cast<double>());
  }
  return points_imu;
}

void LioOdometry::InsertIntoMap(const std::vector<Eigen::Vector3d>& points_imu, const NavState& state) {
  std::vector<Eigen::Vector3d> points_world;
  points_world.reserve(points_imu.size());
  for (const Eigen::Vector3d& p : points_imu) points_world.push_back(state.R_world_imu * p + state.p_world_imu);
  map_.Insert(points_world);
  map_.RemoveFar(state.T_world_imu() * T_imu_lidar_.translation());
}

std::optional<LioOdometry::Prior> LioOdometry::PredictWithImu(const ImuSamples& imu, TimeNs scan_end_ns,
                                                              LioFrameOutput& out) {
  ImuSamples window;
  if (last_imu_) window.push_back(*last_imu_);
  window.insert(window.end(), imu.begin(), imu.end());
  if (!imu.empty()) last_imu_ = imu.back();
  if (!initialized_ && !Initialise(imu, out)) return std::nullopt;
  if (window.empty()) {
    throw InputError(fmt::format("frame {}: no IMU samples to propagate with", out.diagnostics.index));
  }
  PropagationResult prop = Propagate(state_, P_, window, scan_end_ns, params_.imu);
  return Prior{prop.state, prop.P, std::move(prop.poses)};
}

LioOdometry::Prior LioOdometry::PredictWithMotionModel(const Scan& scan) {
  if (!initialized_) {
    state_ = motion_model_.Start(scan.start_stamp_ns, P_);
    initialized_ = true;
  }
  MotionPrediction prediction = motion_model_.Predict(state_, P_, scan.start_stamp_ns, scan.EndStampNs());
  return Prior{prediction.state, prediction.P, std::move(prediction.poses)};
}

LioFrameOutput LioOdometry::ProcessFrame(const Scan& scan, const ImuSamples& imu, std::size_t index) {
  Stopwatch watch;
  LioFrameOutput out;
  FrameDiagnostics& d = out.diagnostics;
  d.index = index;
  d.stamp_ns = scan.EndStampNs();
  d.points_in = scan.Size();
  std::optional<Prior> prior;
  if (params_.lidar_only) {
    prior = PredictWithMotionModel(scan);
  } else {
    prior = PredictWithImu(imu, d.stamp_ns, out);
    if (!prior) return out;
  }
  const Prior& prop = *prior;
  d.ms.imu = watch.LapMs();
  Preprocess(scan, prop.poses, out);
  const std::vector<Eigen::Vector3d> points_imu = RegistrationPointsImu(out);
  d.ms.preprocess = watch.LapMs();
  if (map_.Empty()) {
    state_ = prop.state;
    // LiDAR-only: the first pose defines the world frame, so it keeps the Start covariance (tiny).
    if (!params_.lidar_only) P_ = prop.P;
    d.note = "first map";
  } else {
    std::vector<double> weights;
    if (weighting_) {
      weights = weighting_->Compute(points_imu, prop.state, prop.P, map_, d.weighting);
      // The frame has one note: the weighting's (e.g. a consensus fallback) when it gives one.
      if (*d.weighting.note != '\0') d.note = d.weighting.note;
      out.weights = weighting_->LastWeights();
    }
    d.ms.weights = watch.LapMs();
    // Not in LiDAR-only mode: the constant-velocity model cannot carry a direction for long (stops,
    // speed changes); measured on the tunnel (seed 1), the along-axis drift grew from 147 m to 431 m.
    const InformationMap* information_map =
        weighting_ && !params_.lidar_only ? weighting_->LastInformationMap() : nullptr;
    const IekfResult result = iekf_.Update(prop.state, prop.P, points_imu, weights, map_, information_map);
    d.ms.update = watch.LapMs();
    state_ = result.state;
    P_ = result.covariance;
    d.iterations = result.iterations;
    d.converged = result.converged;
    d.correspondences = result.num_correspondences;
    d.condition_number = result.condition_number;
    d.degenerate = result.degenerate;
  }
  SetPoseSigmas(prop.P, d.prior_sigma_pos_m, d.prior_sigma_rot_deg);
  SetPoseSigmas(P_, d.sigma_pos_m, d.sigma_rot_deg);
  if (params_.lidar_only) motion_model_.Correct(state_);
  InsertIntoMap(points_imu, state_);
  d.ms.map = watch.LapMs();
  d.ms.total = d.ms.imu + d.ms.preprocess + d.ms.weights + d.ms.update + d.ms.map;
  out.has_pose = true;
  out.state = state_;
  out.covariance = P_;
  return out;
}

}  // namespace pgff
