// A whole simulated sequence (issue 3): world, continuous trajectory, IMU stream and LiDAR sweeps, with
// exact ground truth. Core code: no I/O; `pgff simulate` streams the frames to disk.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "pgff/common/params.h"
#include "pgff/common/scan.h"
#include "pgff/common/trajectory.h"
#include "pgff/eval/loop_truth.h"
#include "pgff/sim/imu_synth.h"
#include "pgff/sim/lidar_model.h"
#include "pgff/sim/lidar_sim.h"
#include "pgff/sim/raycaster.h"
#include "pgff/sim/route_params.h"
#include "pgff/sim/spline_trajectory.h"
#include "pgff/sim/worlds.h"

namespace pgff::sim {

struct SimulationParams {
  std::string world = "corridor";        ///< corridor | open | mixed | campus
  std::string sensor = "hdl32";          ///< hdl32 | hdl64 | vlp16 | os1-64
  std::string imu_preset = "3dm-gx3-25"; ///< see ImuPresets()
  std::string motion = "auto";           ///< auto | walking | vehicle (auto: vehicle if world_params.vehicle_mode)
  double duration_s = 0.0;               ///< 0: the whole route
  double imu_rate_hz = 200.0;
  std::uint64_t seed = 1;
  TimeNs start_stamp_ns = 1'600'000'000'000'000'000;  ///< 2020-09-13T12:26:40Z, fixed for determinism
  /// T_imu_lidar: the LiDAR 0.2 m above the IMU by default, axes aligned (x forward, z up).
  Eigen::Vector3d t_imu_lidar_m = Eigen::Vector3d(0.0, 0.0, 0.2);
  Eigen::Vector3d rpy_imu_lidar_deg = Eigen::Vector3d::Zero();
  double loop_radius_m = 5.0;            ///< ground-truth revisit: within this distance ...
  double loop_min_gap_s = 30.0;          ///< ... of a frame at least this much older
  bool noise = true;                     ///< false: noise-free LiDAR and IMU (oracles)
  WorldParams world_params;
  LidarSimParams lidar;

  ValidationErrors Validate() const;
  Eigen::Isometry3d T_imu_lidar() const;
};

class SequenceSimulator {
 public:
  /// Builds the world, the trajectory and the IMU stream. Throws InputError for invalid parameters.
  explicit SequenceSimulator(const SimulationParams& params);
  ~SequenceSimulator();

  std::size_t NumFrames() const { return num_frames_; }
  /// Sweep i covers [i / rate, (i + 1) / rate] on the trajectory clock.
  double ScanStartTime(std::size_t i) const { return static_cast<double>(i) / model_.scan_rate_hz; }
  TimeNs ScanStartStamp(std::size_t i) const;
  TimeNs ScanEndStamp(std::size_t i) const { return ScanStartStamp(i + 1); }
  /// Simulates sweep i (any order; deterministic per index).
  Scan SimulateFrame(std::size_t i, ScanTruth* truth = nullptr);

  /// True T_world_imu at every scan end stamp, and at every IMU stamp.
  Trajectory GroundTruthAtScanEnds() const;
  Trajectory GroundTruthAtImuRate() const;
  std::vector<eval::LoopTruth> TrueRevisits() const;
  /// Route segments ("degenerate", "corridor", ...) as frame ranges [first, last].
  struct FrameSegment {
    std::string label;
    std::size_t first = 0, last = 0;
  };
  std::vector<FrameSegment> SegmentsAsFrames() const;

  const SimulationParams& params() const { return params_; }
  const World& world() const { return world_; }
  const LidarModel& lidar_model() const { return model_; }
  const ImuPreset& imu_preset() const { return imu_preset_; }
  const SynthesizedImu& imu() const { return imu_; }
  const SplineTrajectory& trajectory() const { return *trajectory_; }

 private:
  SimulationParams params_;
  World world_;
  LidarModel model_;
  ImuPreset imu_preset_;
  std::unique_ptr<SplineTrajectory> trajectory_;
  RouteTiming timing_;
  std::unique_ptr<RayCaster> caster_;
  SynthesizedImu imu_;
  std::size_t num_frames_ = 0;
};

}  // namespace pgff::sim
