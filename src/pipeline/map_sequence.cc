// MapSequence: the frame loop of a run and its end-of-run outputs (DESIGN.md section 3).
#include "pgff/pipeline/map_sequence.h"

#include <tbb/global_control.h>

#include <chrono>
#include <optional>

#include "mapping_worker.h"
#include "pgff/common/error.h"
#include "pgff/common/version.h"
#include "pgff/eval/run_metrics.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/odometry_setup.h"
#include "run_steps.h"

namespace pgff::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

// One run's state from the first frame to the outputs.
class SequenceRun {
 public:
  SequenceRun(const PgffConfig& config, const loaders::SequenceInfo& info, const RunPlan& plan,
              ResultsSink& sink, const RunOptions& options)
      : config_(config),
        info_(info),
        plan_(plan),
        sink_(sink),
        options_(options),
        odometry_(LioParamsFor(config, plan), plan.T_imu_lidar, MakeWeighting(config)),
        session_(MakeSessionParams(config), plan.T_imu_lidar),
        // run.threads 1 keeps the whole run on the calling thread.
        mapping_([this](const LioFrameOutput& out) { return ConsumeFrame(out); }, config.run.threads != 1) {}

  /// Every frame of the source; an InputError stops the loop and is kept as the stop reason.
  void ProcessFrames(loaders::SequenceSource& source);
  /// Final optimisation, outputs to the sink, the summary.
  RunSummary Finish(Clock::time_point t0);

 private:
  static LioParams LioParamsFor(const PgffConfig& config, const RunPlan& plan) {
    LioParams p = MakeLioParams(config);
    p.lidar_only = plan.lidar_only;
    return p;
  }
  void ProcessFrame(const loaders::Frame& frame);
  /// A failure that is not bad input: the run stops with it as the reason, keeping the frames so far.
  void Fail(const std::exception& e) {
    stopped_ = fmt::format("{}: failed after {} frames: {}", info_.path, frames_, e.what());
    failed_ = true;
  }
  /// The back end's part of a frame with a pose (MappingWorker's consumer: on its thread when threaded).
  std::vector<LoopEvent> ConsumeFrame(const LioFrameOutput& out);
  void ReportLoops();
  nlohmann::json Manifest(const RunOutputs& outputs, const nlohmann::json& map_stats,
                          double wall_time_s) const;

  const PgffConfig& config_;
  const loaders::SequenceInfo& info_;
  const RunPlan plan_;
  ResultsSink& sink_;
  const RunOptions& options_;
  LioOdometry odometry_;
  MappingSession session_;
  Trajectory ground_truth_;
  std::vector<eval::PoseCovariance6> covariances_;  // the filter pose block, one per odometry pose
  std::size_t frames_ = 0, without_pose_ = 0, imu_dropped_ = 0;
  std::string stopped_;
  bool failed_ = false, interrupted_ = false;
  MappingWorker mapping_;  // last: its thread uses session_ and covariances_
};

std::vector<LoopEvent> SequenceRun::ConsumeFrame(const LioFrameOutput& out) {
  covariances_.push_back(out.covariance.topLeftCorner<6, 6>());
  return session_.AddFrame(out);
}

void SequenceRun::ReportLoops() {
  for (const LoopEvent& e : mapping_.TakeCommitted()) {
    if (options_.on_loop_committed) options_.on_loop_committed(e);
  }
}

void SequenceRun::ProcessFrame(const loaders::Frame& frame) {
  ImuSamples imu = frame.imu;
  imu_dropped_ += DropImplausibleImuSamples(imu);
  LioFrameOutput out = odometry_.ProcessFrame(frame.scan, imu, frame.index);
  sink_.OnFrame(out.diagnostics);
  if (out.has_pose) {
    if (IsSnapshotFrame(frame.index, info_.num_frames) && !out.weights.weight.empty()) {
      sink_.OnSnapshot(out.diagnostics.index, SnapshotCloud(out, plan_.T_imu_lidar));
    }
    mapping_.Push(std::move(out));
    ReportLoops();
  } else {
    ++without_pose_;
  }
  if (frame.T_world_body_gt) ground_truth_.Add(frame.scan.EndStampNs(), *frame.T_world_body_gt);
  ++frames_;
  if (options_.on_progress) options_.on_progress(frames_);
}

void SequenceRun::ProcessFrames(loaders::SequenceSource& source) {
  try {
    while (!(options_.cancel_requested && options_.cancel_requested())) {
      std::optional<loaders::Frame> frame = source.Next();
      if (!frame) break;
      ProcessFrame(*frame);
    }
    interrupted_ = options_.cancel_requested && options_.cancel_requested();
  } catch (const InputError& e) {
    stopped_ = e.what();  // keep what was computed (DESIGN.md 1.6)
  } catch (const std::exception& e) {
    // Whatever library threw (Open3D, bad_alloc), the frames so far are kept and the reason is said.
    Fail(e);
  }
  // The frames the back end has not reached yet are kept too (after a bad record as after the last).
  try {
    mapping_.Drain();
  } catch (const std::exception& e) {
    if (stopped_.empty()) Fail(e);
  }
  ReportLoops();
  if (options_.on_input_end) options_.on_input_end();
}

nlohmann::json SequenceRun::Manifest(const RunOutputs& outputs, const nlohmann::json& map_stats,
                                     double wall_time_s) const {
  nlohmann::json manifest;
  manifest["pgff_version"] = VersionString();
  manifest["command_line"] = options_.command_line;
  manifest["input"] = {{"path", options_.input_path.empty() ? info_.path : options_.input_path},
                       {"format", info_.format},
                       {"frames_total", info_.num_frames.value_or(0)}};
  manifest["method"] = std::string(Spelling(config_.run.method));
  manifest["ablation"] = std::string(Spelling(config_.consensus.ablation));
  manifest["loop"] = session_.Summary();
  manifest["map"] = map_stats;
  manifest["seed"] = config_.run.seed;
  manifest["threads"] = config_.run.threads;
  manifest["mode"] = std::string(Spelling(plan_.lidar_only ? RunMode::kLidarOnly : RunMode::kLidarInertial));
  manifest["counts"] = {{"frames", frames_},
                        {"frames_without_pose", without_pose_},
                        {"poses", outputs.corrected.Size()},
                        {"imu_samples_dropped", imu_dropped_}};
  if (without_pose_ == frames_ && !odometry_.init_failure().empty()) {
    manifest["imu_init_failure"] = odometry_.init_failure();
  }
  manifest["wall_time_s"] = wall_time_s;
  if (!ground_truth_.Empty()) {
    // NEES belongs to the filter: it is computed on the odometry, whose poses the covariances describe.
    manifest["metrics_odometry"] =
        eval::ComputeRunMetrics(ground_truth_, outputs.odometry, covariances_, config_.drift_model);
    manifest["metrics"] = outputs.loop_events.empty()
                              ? manifest["metrics_odometry"]
                              : eval::ComputeRunMetrics(ground_truth_, outputs.corrected, {});
  }
  // "status": complete (the source ran to its end) or stopped (bad input mid-way; "stopped" says where).
  // interrupted (SIGINT/SIGTERM: cancel_requested).
  manifest["status"] = !stopped_.empty() ? "stopped" : interrupted_ ? "interrupted" : "complete";
  if (!stopped_.empty()) manifest["stopped"] = {{"error", stopped_}, {"after_frames", frames_}};
  return manifest;
}

RunSummary SequenceRun::Finish(Clock::time_point t0) {
  session_.Finish();
  RunOutputs outputs;
  outputs.corrected = session_.CorrectedTrajectory();
  outputs.odometry = session_.odometry();
  PGFF_CHECK(outputs.odometry.Size() == covariances_.size(), "{} odometry poses but {} covariances",
             outputs.odometry.Size(), covariances_.size());
  outputs.odometry_covariances = covariances_;
  outputs.loop_audit = session_.loop_closer();
  outputs.loop_events = session_.loop_events();
  FinalMaps final_maps = session_.BuildFinalMaps();
  outputs.map = std::move(final_maps.map);
  const nlohmann::json& map_stats = final_maps.stats;
  RunSummary summary;
  summary.plan = plan_;
  summary.frames = frames_;
  summary.frames_without_pose = without_pose_;
  if (without_pose_ == frames_) summary.imu_init_failure = odometry_.init_failure();
  summary.keyframes = session_.num_keyframes();
  summary.loops_committed = outputs.loop_events.size();
  summary.map_points = map_stats.value("points", std::size_t{0});
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  summary.stopped = stopped_;
  summary.stopped_by_failure = failed_;
  summary.interrupted = interrupted_;
  summary.imu_samples_dropped = imu_dropped_;
  outputs.manifest = Manifest(outputs, map_stats, summary.wall_time_s);
  outputs.manifest["map_quality"] = final_maps.map_quality;
  summary.manifest = outputs.manifest;
  sink_.EndRun(outputs);
  return summary;
}

}  // namespace

RunSummary MapSequence(loaders::SequenceSource& source, const PgffConfig& config, ResultsSink& sink,
                       const RunOptions& options) {
  const Clock::time_point t0 = Clock::now();
  const loaders::SequenceInfo& info = source.Info();
  const RunPlan plan = PlanRun(config, info, options.input_path.empty() ? info.path : options.input_path);
  if (options.on_start) options.on_start(plan, info);
  // run.threads bounds every parallel loop of the run (TBB); 0 leaves TBB its default, all cores.
  std::optional<tbb::global_control> thread_limit;
  if (config.run.threads > 0) {
    thread_limit.emplace(tbb::global_control::max_allowed_parallelism, config.run.threads);
  }
  SequenceRun run(config, info, plan, sink, options);
  sink.BeginRun(config);
  run.ProcessFrames(source);
  return run.Finish(t0);
}

}  // namespace pgff::pipeline
