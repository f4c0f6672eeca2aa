// Where a run's results go (DESIGN.md section 5), as plain data: the pipeline does no I/O (DESIGN.md
// 1.1). The results folder is one implementation (app/folder_sink.h); tests keep the data in memory.
//
// Call order of MapSequence: BeginRun once, then per frame OnFrame and sometimes OnSnapshot, then EndRun
// once, also when the input broke mid-way (RunOutputs::manifest["stopped"] then says why).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/common/trajectory.h"
#include "pgff/eval/nees.h"
#include "pgff/mapping/attributed_cloud.h"
#include "pgff/odometry/frame_diagnostics.h"
#include "pgff/pipeline/config.h"
#include "pgff/pipeline/mapping_session.h"

namespace pgff::pipeline {

/// Everything a run computed, handed over once after the last frame.
struct RunOutputs {
  Trajectory corrected;  ///< every frame's T_world_body with the loop corrections (= odometry without)
  Trajectory odometry;   ///< before loop closure
  /// The filter's pose block of each odometry pose, index-aligned with odometry.
  std::vector<eval::PoseCovariance6> odometry_covariances;
  /// Every loop hypothesis and candidate (the audit trail of loops.csv); valid during EndRun only,
  /// nullptr when loop closure is off.
  const LoopCloser* loop_audit = nullptr;
  std::vector<LoopEvent> loop_events;  ///< the committed loops, in commit order
  AttributedCloud map;                 ///< the global map at the corrected poses
  nlohmann::json manifest;             ///< run.json, without the command line's provenance if none was given
};

class ResultsSink {
 public:
  virtual ~ResultsSink() = default;
  /// Before the first frame, with the configuration the run uses.
  virtual void BeginRun(const PgffConfig& config) = 0;
  /// Each frame's diagnostics, in order (frames without a pose included).
  virtual void OnFrame(const FrameDiagnostics& frame) = 0;
  /// The weighted registration points of a snapshot frame, world frame, with intensity, surprise,
  /// consensus and weight (the weights figure, Fig. 3).
  virtual void OnSnapshot(std::size_t frame_index, const AttributedCloud& cloud) = 0;
  virtual void EndRun(const RunOutputs& outputs) = 0;
};

}  // namespace pgff::pipeline
