// The LiDAR-inertial odometry frame pipeline (DESIGN.md section 3): IMU initialisation and propagation to
// the scan end, range filter, backward-propagation deskew, voxel downsampling, the weighted IEKF update
// against the local map (eq 26), map insertion. Point weights come from a PointWeighting (PGFF, issue 5)
// or are uniform (eq 25: the FAST-LIO2-equivalent baseline); `gnc` adds GNC reweighting.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/imu.h"
#include "pgff/common/scan.h"
#include "pgff/features/point_weighting.h"
#include "pgff/imu/initializer.h"
#include "pgff/imu/propagation.h"
#include "pgff/imu/params.h"
#include "pgff/imu/state_layout.h"
#include "pgff/map/local_map.h"
#include "pgff/map/params.h"
#include "pgff/odometry/frame_diagnostics.h"
#include "pgff/odometry/iekf.h"
#include "pgff/odometry/motion_model.h"
#include "pgff/odometry/params.h"

namespace pgff {

struct LioParams {
  ImuParams imu;
  PreprocessParams preprocess;
  LocalMapParams map;
  IekfParams iekf;
  GncParams gnc;
  bool use_gnc = false;          ///< methods gnc and pgff-gnc
  /// LiDAR-only mode (issue 10): the constant-velocity model replaces the IMU; ProcessFrame ignores any
  /// IMU samples. The body frame is then whatever T_imu_lidar says it is (identity: the LiDAR itself).
  bool lidar_only = false;
  MotionModelParams motion_model;
  double blind_m = 1.0;          ///< from SensorParams
  double max_range_m = 100.0;
};

struct LioFrameOutput {
  bool has_pose = false;               ///< false while the IMU initialises
  NavState state;                      ///< posterior at the scan end
  state::Cov covariance = state::Cov::Zero();
  FrameDiagnostics diagnostics;
  /// The filtered, deskewed scan (LiDAR frame at the scan end), all points, and the indices of the points
  /// used for registration.
  Scan deskewed_scan;
  std::vector<std::size_t> registration_indices;
  /// S, C, w of the registration points (empty for uniform / gnc).
  PointWeights weights;
};

class LioOdometry {
 public:
  LioOdometry(const LioParams& params, const Eigen::Isometry3d& T_imu_lidar,
              std::unique_ptr<PointWeighting> weighting = nullptr);

  /// Processes one frame: the scan and the IMU samples with stamps in (previous scan end, scan end]
  /// (unused in LiDAR-only mode).
  LioFrameOutput ProcessFrame(const Scan& scan, const ImuSamples& imu, std::size_t index);

  const LocalMap& map() const { return map_; }
  bool initialized() const { return initialized_; }
  /// Why the last initialisation window was rejected (empty if none was).
  const std::string& init_failure() const { return init_failure_; }

 private:
  /// The prior at the scan end and the in-sweep poses for deskewing, from the IMU or the motion model.
  struct Prior {
    NavState state;
    state::Cov P;
    std::vector<ImuPoseSample> poses;
  };
  bool Initialise(const ImuSamples& imu, LioFrameOutput& out);
  std::optional<Prior> PredictWithImu(const ImuSamples& imu, TimeNs scan_end_ns, LioFrameOutput& out);
  Prior PredictWithMotionModel(const Scan& scan);
  void Preprocess(const Scan& scan, const std::vector<ImuPoseSample>& poses, LioFrameOutput& out) const;
  std::vector<Eigen::Vector3d> RegistrationPointsImu(const LioFrameOutput& out) const;
  void InsertIntoMap(const std::vector<Eigen::Vector3d>& points_imu, const NavState& state);

  LioParams params_;
  Eigen::Isometry3d T_imu_lidar_;
  std::unique_ptr<PointWeighting> weighting_;
  StaticInitializer initializer_;
  LocalMap map_;
  IteratedEkf iekf_;
  ConstantVelocityModel motion_model_;
  bool initialized_ = false;
  NavState state_;
  state::Cov P_ = state::Cov::Zero();
  std::optional<ImuSample> last_imu_;  ///< the previous window's last sample (brackets the next window)
  std::string init_failure_;
};

}  // namespace pgff
