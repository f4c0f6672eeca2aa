// MapSequence end to end on a short simulated corridor walk held in memory: bad input mid-way still gives
// a consistent end of run, and the same seed gives the same trajectories.
#include "pgff/pipeline/map_sequence.h"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/results/loops_csv.h"
#include "pgff/sim/sequence.h"

namespace pgff::pipeline {
namespace {

constexpr std::size_t kFrames = 30;  // 3 s at 10 Hz

// The simulated frames, made once for every test (ray casting is the slow part).
const std::vector<loaders::Frame>& SimulatedFrames(loaders::SequenceInfo* info) {
  static loaders::SequenceInfo sequence_info;
  static const std::vector<loaders::Frame> frames = [] {
    sim::SimulationParams sp;
    sp.world = "corridor";
    sp.sensor = "vlp16";
    sp.duration_s = 3.0;
    sp.seed = 4;
    // Issue 19's errors off: the walker stands still for these 3 s (the ground truth does not move), and
    // the ATE check below only aligns because the estimate's noise is tiny.
    sp.imu_errors = sim::ImuErrorParams::Off();
    sp.platform_errors = sim::PlatformErrorParams::Off();
    sim::SequenceSimulator simulator(sp);
    const Trajectory gt = simulator.GroundTruthAtScanEnds();
    const ImuSamples& imu = simulator.imu().samples;
    std::vector<loaders::Frame> out;
    std::size_t next_imu = 0;
    for (std::size_t i = 0; i < simulator.NumFrames(); ++i) {
      loaders::Frame frame;
      frame.index = i;
      frame.scan = simulator.SimulateFrame(i);
      while (next_imu < imu.size() && imu[next_imu].stamp_ns <= frame.scan.EndStampNs())
        frame.imu.push_back(imu[next_imu++]);
      frame.T_world_body_gt = gt.poses[i];
      out.push_back(std::move(frame));
    }
    sequence_info.format = "memory";
    sequence_info.path = "memory:corridor";
    sequence_info.num_frames = out.size();
    sequence_info.has_imu = true;
    sequence_info.has_point_time = true;
    sequence_info.has_ground_truth = true;
    sequence_info.T_imu_lidar = sp.T_imu_lidar();
    sequence_info.extrinsic_known = true;
    return out;
  }();
  *info = sequence_info;
  return frames;
}

// The simulated frames; Next() throws InputError instead of returning frame fail_at, if set.
class MemorySource : public loaders::SequenceSource {
 public:
  explicit MemorySource(std::optional<std::size_t> fail_at = std::nullopt)
      : frames_(SimulatedFrames(&info_)), fail_at_(fail_at) {}
  const loaders::SequenceInfo& Info() const override { return info_; }
  std::optional<loaders::Frame> Next() override {
    if (fail_at_ && next_ == *fail_at_) {
      throw InputError("memory:corridor/frame_" + std::to_string(next_) + ": truncated record");
    }
    if (next_ >= frames_.size()) return std::nullopt;
    return frames_[next_++];
  }

 private:
  loaders::SequenceInfo info_;
  const std::vector<loaders::Frame>& frames_;
  std::optional<std::size_t> fail_at_;
  std::size_t next_ = 0;
};

// Keeps everything in memory and counts the calls.
class MemorySink : public ResultsSink {
 public:
  void BeginRun(const PgffConfig& config) override {
    ++begin_calls;
    seed = config.run.seed;
  }
  void OnFrame(const FrameDiagnostics& frame) override { frames.push_back(frame); }
  void OnSnapshot(std::size_t frame_index, const AttributedCloud& cloud) override {
    snapshot_frames.push_back(frame_index);
    snapshot_points.push_back(cloud.Size());
  }
  void EndRun(const RunOutputs& out) override {
    ++end_calls;
    outputs = out;
    outputs.loop_audit = nullptr;  // valid during EndRun only: keep its text
    loops_csv = results::LoopsCsv(out.loop_audit);
  }

  int begin_calls = 0, end_calls = 0, seed = -1;
  std::vector<FrameDiagnostics> frames;
  std::vector<std::size_t> snapshot_frames, snapshot_points;
  RunOutputs outputs;
  std::string loops_csv;
};

PgffConfig TestConfig() {
  PgffConfig config;
  config.run.method = OdometryMethod::kPgff;  // the particles draw random numbers: determinism is not trivial
  config.run.seed = 7;
  config.sensor.blind_m = 0.5;
  return config;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b, std::size_t n) {
  ASSERT_GE(a.Size(), n);
  ASSERT_GE(b.Size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(a.stamps_ns[i], b.stamps_ns[i]) << "pose " << i;
    EXPECT_TRUE(a.poses[i].matrix() == b.poses[i].matrix()) << "pose " << i;
  }
}

TEST(MapSequenceTest, SameSeedGivesIdenticalTrajectories) {
  MemorySource source_a, source_b;
  MemorySink sink_a, sink_b;
  const RunSummary a = MapSequence(source_a, TestConfig(), sink_a);
  const RunSummary b = MapSequence(source_b, TestConfig(), sink_b);
  EXPECT_EQ(a.frames, kFrames);
  EXPECT_TRUE(a.stopped.empty());
  ASSERT_GT(sink_a.outputs.odometry.Size(), kFrames / 2);  // the filter tracked most of the walk
  ASSERT_EQ(sink_a.outputs.odometry.Size(), sink_b.outputs.odometry.Size());
  ExpectSamePoses(sink_a.outputs.odometry, sink_b.outputs.odometry, sink_a.outputs.odometry.Size());
  ExpectSamePoses(sink_a.outputs.corrected, sink_b.outputs.corrected, sink_a.outputs.corrected.Size());
  EXPECT_EQ(sink_a.outputs.map.Size(), sink_b.outputs.map.Size());
  EXPECT_EQ(sink_a.loops_csv, sink_b.loops_csv);
  EXPECT_EQ(a.manifest["metrics"], b.manifest["metrics"]);
  // Ground truth came with every frame: the odometry is scored, and is good on a 3 s corridor walk.
  ASSERT_TRUE(a.manifest["metrics"].contains("ate_se3_m")) << a.manifest.dump();
  EXPECT_LT(a.manifest["metrics"]["ate_se3_m"]["rmse"].get<double>(), 0.2);
}

// run.threads 1 keeps the back end on the calling thread, any other count gives it a thread of its own
// (MappingWorker): the outputs must not depend on it.
TEST(MapSequenceTest, TheBackEndsThreadChangesNothing) {
  PgffConfig one_thread = TestConfig(), threaded = TestConfig();
  one_thread.run.threads = 1;
  threaded.run.threads = 2;
  MemorySource source_a, source_b;
  MemorySink sink_a, sink_b;
  std::size_t loops_a = 0, loops_b = 0;
  RunOptions options_a, options_b;
  options_a.on_loop_committed = [&](const LoopEvent&) { ++loops_a; };
  options_b.on_loop_committed = [&](const LoopEvent&) { ++loops_b; };
  const RunSummary a = MapSequence(source_a, one_thread, sink_a, options_a);
  const RunSummary b = MapSequence(source_b, threaded, sink_b, options_b);
  ASSERT_GT(sink_a.outputs.odometry.Size(), kFrames / 2);
  ASSERT_EQ(sink_a.outputs.odometry.Size(), sink_b.outputs.odometry.Size());
  ExpectSamePoses(sink_a.outputs.odometry, sink_b.outputs.odometry, sink_a.outputs.odometry.Size());
  ExpectSamePoses(sink_a.outputs.corrected, sink_b.outputs.corrected, sink_a.outputs.corrected.Size());
  EXPECT_EQ(sink_a.outputs.odometry_covariances.size(), sink_b.outputs.odometry_covariances.size());
  EXPECT_EQ(a.keyframes, b.keyframes);
  EXPECT_GT(a.keyframes, 0u);
  EXPECT_EQ(sink_a.outputs.map.Size(), sink_b.outputs.map.Size());
  EXPECT_EQ(sink_a.loops_csv, sink_b.loops_csv);
  EXPECT_EQ(loops_a, a.loops_committed);
  EXPECT_EQ(loops_b, b.loops_committed);
  EXPECT_EQ(a.manifest["metrics"], b.manifest["metrics"]);
}

TEST(MapSequenceTest, BadInputMidWayHandsOverTheFramesBefore) {
  constexpr std::size_t kFailAt = 20;
  MemorySource full_source, failing_source(kFailAt);
  MemorySink full, sink;
  std::size_t progress_calls = 0, input_end_calls = 0;
  RunOptions options;
  options.on_progress = [&](std::size_t done) { EXPECT_EQ(done, ++progress_calls); };
  options.on_input_end = [&] { ++input_end_calls; };
  MapSequence(full_source, TestConfig(), full);
  const RunSummary s = MapSequence(failing_source, TestConfig(), sink, options);

  EXPECT_EQ(s.stopped, "memory:corridor/frame_20: truncated record");
  EXPECT_EQ(s.frames, kFailAt);
  EXPECT_EQ(progress_calls, kFailAt);
  EXPECT_EQ(input_end_calls, 1u);
  EXPECT_EQ(sink.begin_calls, 1);
  EXPECT_EQ(sink.end_calls, 1);
  EXPECT_EQ(sink.seed, 7);
  ASSERT_EQ(sink.frames.size(), kFailAt);
  EXPECT_EQ(sink.frames.back().index, kFailAt - 1);

  const RunOutputs& out = sink.outputs;
  const std::size_t poses = kFailAt - s.frames_without_pose;
  ASSERT_GT(poses, 0u);
  EXPECT_EQ(out.odometry.Size(), poses);
  EXPECT_EQ(out.corrected.Size(), poses);
  EXPECT_EQ(out.odometry_covariances.size(), poses);
  // The last pose is that of the last frame read, and every pose is the full run's (the run is causal).
  EXPECT_EQ(out.odometry.stamps_ns.back(), sink.frames.back().stamp_ns);
  ExpectSamePoses(out.odometry, full.outputs.odometry, poses);
  for (const eval::PoseCovariance6& P : out.odometry_covariances) EXPECT_GT(P.trace(), 0.0);

  const nlohmann::json& m = out.manifest;
  EXPECT_EQ(m["status"], "stopped");
  EXPECT_EQ(m["stopped"]["error"], s.stopped);
  EXPECT_EQ(m["stopped"]["after_frames"], kFailAt);
  EXPECT_EQ(m["counts"]["frames"], kFailAt);
  EXPECT_EQ(m["counts"]["poses"], poses);
  EXPECT_EQ(m["input"]["frames_total"], kFrames);
  EXPECT_EQ(m["input"]["path"], "memory:corridor");  // no input_path given: the source's
  EXPECT_EQ(m["mode"], "lidar-inertial");
  EXPECT_EQ(s.manifest, m);
  EXPECT_FALSE(full.outputs.manifest.contains("stopped"));
  EXPECT_EQ(full.outputs.manifest["status"], "complete");
}

TEST(MapSequenceTest, SnapshotsAreFiveFramesSpreadOverAKnownLength) {
  const std::vector<std::size_t> expected = {5, 10, 15, 20, 25};  // k * 30 / 6
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < kFrames; ++i) {
    if (IsSnapshotFrame(i, kFrames)) chosen.push_back(i);
  }
  EXPECT_EQ(chosen, expected);
  EXPECT_FALSE(IsSnapshotFrame(0, std::nullopt));
  EXPECT_FALSE(IsSnapshotFrame(50, std::nullopt));
  EXPECT_TRUE(IsSnapshotFrame(200, std::nullopt));
  MemorySource source;
  MemorySink sink;
  MapSequence(source, TestConfig(), sink);
  EXPECT_EQ(sink.snapshot_frames, expected);  // method pgff: every snapshot frame has weights
  for (std::size_t n : sink.snapshot_points) EXPECT_GT(n, 100u);
}

TEST(MapSequenceTest, PlanFollowsModeAndExtrinsic) {
  loaders::SequenceInfo info;
  info.has_imu = false;
  PgffConfig config;
  config.sensor.t_imu_lidar_m = Eigen::Vector3d(0.1, 0.0, 0.3);
  config.run.mode = RunMode::kAuto;
  RunPlan plan = PlanRun(config, info, "in.bag");
  EXPECT_TRUE(plan.lidar_only);
  EXPECT_FALSE(plan.imu_ignored);
  EXPECT_TRUE(plan.T_imu_lidar.isApprox(Eigen::Isometry3d::Identity()));  // body = LiDAR
  config.run.mode = RunMode::kLidarInertial;
  try {
    PlanRun(config, info, "in.bag");
    FAIL() << "lidar-inertial without an IMU was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in.bag: no IMU stream"), std::string::npos) << e.what();
  }
  info.has_imu = true;
  plan = PlanRun(config, info, "in.bag");
  EXPECT_FALSE(plan.lidar_only);
  EXPECT_NEAR(plan.T_imu_lidar.translation().z(), 0.3, 1e-12);  // the config's extrinsic
  config.run.mode = RunMode::kLidarOnly;
  plan = PlanRun(config, info, "in.bag");
  EXPECT_TRUE(plan.lidar_only);
  EXPECT_TRUE(plan.imu_ignored);
}

}  // namespace
}  // namespace pgff::pipeline
