// What `pgff run` does after the odometry (DESIGN.md section 3): keyframes, deferred loop closure, the
// pose graph, the corrected trajectory and the global map. One MappingSession per run; it is fed every
// frame's odometry output in order and is independent of the odometry method (uniform / gnc / pgff) and
// mode (LiDAR-inertial / LiDAR-only).
//
// Poses: the loop closer works on odometry poses only (its hypotheses use poses relative to their query
// keyframe, so a correction elsewhere would not change them); the pose graph starts from odometry and is
// optimised on every commit and at the end; CorrectFramePoses carries the keyframe correction to frames.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/graph/keyframes.h"
#include "pgff/graph/params.h"
#include "pgff/graph/pose_graph.h"
#include "pgff/loop/loop_closer.h"
#include "pgff/mapping/attributed_cloud.h"
#include "pgff/mapping/params.h"
#include "pgff/odometry/lio.h"

namespace pgff {

struct MappingSessionParams {
  KeyframeParams keyframes;
  PoseGraphParams pose_graph;
  GlobalMapParams global_map;
  LoopCloserParams loop;  ///< loop.hypotheses.mode: deferred | immediate | off
  /// Odometry edge uncertainty between consecutive keyframes when PoseGraphParams::odometry_edges is
  /// drift: growing with the distance travelled. Floored by PoseGraphParams::odometry_min_sigma_*.
  double odometry_drift_fraction = 0.01;   ///< translation std per metre travelled (1 %)
  double odometry_drift_deg_per_m = 0.05;  ///< rotation std per metre travelled
  int evidence_points = 2000;              ///< registration points handed to the loop closer per frame
};

/// The information of an odometry edge T_i_j between consecutive keyframes under
/// params.pose_graph.odometry_edges (filter: from the two keyframes' filter pose covariances in [rho; phi]
/// order; drift: the drift model above), floored by the pose graph's minimum sigmas: what a run and
/// `pgff merge` give each session's chain.
lie::Matrix6d OdometryEdgeInformation(const MappingSessionParams& params, const Eigen::Isometry3d& T_i_j,
                                      const lie::Matrix6d& covariance_i_xi, const lie::Matrix6d& covariance_j_xi);

struct LoopEvent {
  int hypothesis_id = -1;
  int query_keyframe = -1, match_keyframe = -1;
  std::size_t query_frame = 0, match_frame = 0;  ///< sequence frame indices of the two keyframes
  int commit_frame = -1;
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
  lie::Matrix6d information = lie::Matrix6d::Zero();  ///< the loop edge's, [rho; phi] (LoopConstraint)
  PoseGraphSummary optimisation;
};

/// What the end of a run writes (MappingSession::BuildFinalMaps).
struct FinalMaps {
  AttributedCloud map;   ///< BuildGlobalMap's: keyframe scans at corrected poses
  nlohmann::json stats;  ///< BuildGlobalMap's stats
  /// run.json's map_quality block: the ground-truth-free map residual (mapping/map_quality.h) of `map`
  /// ("after_loops") and of the map without loops ("before_loops", OdometryMapResidual's; equal to
  /// "after_loops" when no loop was committed). Lower is a sharper map.
  nlohmann::json map_quality;
};

class MappingSession {
 public:
  /// T_body_lidar: where the LiDAR sits in the odometry's body frame (LioOdometry's T_imu_lidar).
  MappingSession(const MappingSessionParams& params, const Eigen::Isometry3d& T_body_lidar);

  /// One frame of odometry output (frames without a pose are ignored). Returns the loops committed now.
  std::vector<LoopEvent> AddFrame(const LioFrameOutput& out);

  /// Final optimisation (if any loop was committed since the last one).
  void Finish();

  const Trajectory& odometry() const { return odometry_; }
  /// Every frame's pose with the pose-graph correction (equal to odometry() without loops).
  Trajectory CorrectedTrajectory() const;
  /// Keyframe scans at corrected poses, voxelised (GlobalMapParams).
  AttributedCloud BuildGlobalMap(nlohmann::json* stats = nullptr) const;
  /// The map residual (mapping/map_quality.h) of the keyframes at their odometry poses, the map the run
  /// would have made without loops; nullopt when no loop was committed (it is then BuildGlobalMap's).
  std::optional<nlohmann::json> OdometryMapResidual() const;
  /// The end of a run (FinalMaps). The corrected map with its residual, and OdometryMapResidual, are
  /// built at once on two threads (run.threads permitting) when the keyframe store spilled nothing: its
  /// scans then fit keyframes.store_memory_mb, and the two maps together stay a few hundred MB. A store
  /// that spilled holds a map of a GB or more (1.6 GB on a 2 km drive): one after the other then, the
  /// map without loops freed before the corrected one is built, never both in memory.
  FinalMaps BuildFinalMaps() const;
  /// The loop closer's audit trail (loops.csv), nullptr when loop closure is off.
  const LoopCloser* loop_closer() const { return loop_closer_.get(); }
  /// Counts and timings for run.json.
  nlohmann::json Summary() const;
  /// The committed loop edges in commit order (loop_edges.csv).
  const std::vector<LoopEvent>& loop_events() const { return events_; }
  std::size_t num_keyframes() const { return store_.Size(); }

 private:
  void AddKeyframe(const LioFrameOutput& out, std::size_t frame);
  std::vector<LoopEvent> Commit(const std::vector<LoopConstraint>& loops);
  std::vector<Eigen::Vector3f> EvidencePoints(const LioFrameOutput& out) const;
  nlohmann::json EdgeSigmas() const;

  MappingSessionParams params_;
  Eigen::Isometry3d T_body_lidar_;
  bool loops_on_;
  KeyframeSelector selector_;
  KeyframeStore store_;
  PoseGraph graph_;
  std::unique_ptr<LoopCloser> loop_closer_;
  Trajectory odometry_;
  std::vector<std::size_t> keyframe_pose_index_;  ///< index into odometry_ of each keyframe
  std::vector<lie::Matrix6d> keyframe_covariances_;  ///< filter pose covariance of each keyframe, [rho; phi]
  std::vector<LoopEvent> events_;
  bool dirty_ = false;  ///< loops added since the last optimisation
  double graph_ms_ = 0.0;
};

}  // namespace pgff
