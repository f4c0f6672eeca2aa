// A whole mapping run as one library call (DESIGN.md sections 3 and 8): the source's frames through the
// odometry (LiDAR-inertial or LiDAR-only), keyframes, loop closure and the pose graph (MappingSession),
// the final optimisation, the global map and run.json's manifest, all handed to a ResultsSink. `pgff run`,
// `pgff demo` and `pgff bench` call it; it prints nothing (progress and loop commits go to callbacks).
//
// Bad input mid-way (DESIGN.md 1.6): an InputError from the source stops the frame loop; what was
// computed up to there is still handed to the sink, and RunSummary::stopped says why.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgff/pipeline/config.h"
#include "pgff/pipeline/mapping_session.h"
#include "pgff/pipeline/results_sink.h"
#include "pgff/pipeline/sequence_source.h"

namespace pgff::pipeline {

/// What the run decided from the configuration and the source before the first frame.
struct RunPlan {
  /// Constant-velocity motion model instead of the IMU (run.mode lidar-only, or auto without an IMU).
  bool lidar_only = false;
  bool imu_ignored = false;  ///< lidar_only although the source has an IMU
  /// Where the LiDAR sits in the body frame: the source's extrinsic when it knows it, else the config's;
  /// identity (body = LiDAR) in LiDAR-only mode without a known extrinsic, so that poses stay in the frame
  /// of the source's ground truth.
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
};

/// The mode and extrinsic of a run. Throws InputError naming input_name when lidar-inertial is asked of a
/// source without an IMU.
RunPlan PlanRun(const PgffConfig& config, const loaders::SequenceInfo& info, const std::string& input_name);

struct RunOptions {
  /// run.json's input.path (empty: the source's SequenceInfo::path) and command_line.
  std::string input_path;
  std::vector<std::string> command_line;
  /// Once the plan is made, before the first frame (a CLI prints the source's warnings and the mode and
  /// starts a progress display over info.num_frames).
  std::function<void(const RunPlan&, const loaders::SequenceInfo& info)> on_start;
  std::function<void(std::size_t frames_done)> on_progress;  ///< after each frame
  /// After the last frame (or the frame the input broke at), before the final optimisation.
  std::function<void()> on_input_end;
  std::function<void(const LoopEvent&)> on_loop_committed;  ///< as loops are committed mid-run
  /// Asked between frames; true stops the run after the current frame (SIGINT/SIGTERM in the CLI): the
  /// outputs of the frames so far are written and run.json's status is "interrupted".
  std::function<bool()> cancel_requested;
};

struct RunSummary {
  RunPlan plan;
  std::size_t frames = 0;               ///< frames read and processed
  std::size_t frames_without_pose = 0;  ///< while the IMU initialises
  /// Why the last static initialisation window was refused ("moving during initialisation: ..."), when
  /// no frame got a pose; empty otherwise.
  std::string imu_init_failure;
  std::size_t keyframes = 0;
  std::size_t loops_committed = 0;
  std::size_t map_points = 0;
  double wall_time_s = 0.0;  ///< from the call to the outputs being handed over (not their writing)
  /// The InputError's message when the input broke mid-way (the outputs are those of the frames before);
  /// empty when the source ran to its end.
  std::string stopped;
  /// The stop was not the input's fault (an exception other than InputError: out of memory, a library's
  /// failure): exit code 1 rather than 2.
  bool stopped_by_failure = false;
  bool interrupted = false;             ///< cancel_requested said so; the outputs are the frames so far
  std::size_t imu_samples_dropped = 0;  ///< beyond the plausible range or not finite (run_steps.h)
  nlohmann::json manifest;              ///< what the sink received as run.json
};

/// Maps the source with config (validated by the caller) into sink. run.threads bounds every parallel loop
/// of the run (TBB) for its duration; 0 leaves TBB its default. Same source, config and seed give the same
/// outputs whatever the thread count.
RunSummary MapSequence(loaders::SequenceSource& source, const PgffConfig& config, ResultsSink& sink,
                       const RunOptions& options = {});

/// Frames whose weighted scan goes to ResultsSink::OnSnapshot (the weights figure, Fig. 3): five spread
/// over the sequence when its length is known (and >= 10), else one every 100 frames.
bool IsSnapshotFrame(std::size_t index, std::optional<std::size_t> num_frames);

}  // namespace pgff::pipeline
