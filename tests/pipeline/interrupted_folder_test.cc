// RunToFolder (the call `pgff run` makes) on a short simulated corridor walk written in the simulator's own
// format, once clean and once with the scan file of frame kFailAt truncated: the interrupted run must
// still leave a consistent results folder (DESIGN.md 1.6 and 5) that the one reader (results/folder.h)
// reads back, and its poses must be the clean run's (same seed; the run is causal).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pgff/app/run_folder.h"
#include "pgff/common/error.h"
#include "pgff/loaders/sim_writer.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"
#include "pgff/results/loops_csv.h"
#include "pgff/results/ply.h"
#include "pgff/results/pose_covariance_csv.h"
#include "pgff/sim/sequence.h"
#include "shared_data.h"

namespace pgff {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFrames = 60;  // 6 s at 10 Hz: 2.3 s at rest, then about 4 m of walk
constexpr std::size_t kFailAt = 45;  // the frame whose scan file is truncated

// The clean sim-format sequence and its copy with scans/<kFailAt>.bin truncated.
struct Sequences {
  fs::path root;
  fs::path clean_dir, broken_dir;
  fs::path broken_scan;  ///< the truncated file
};

// `pgff run SEQUENCE --method pgff --seed 7 --out OUT`; the particles draw random numbers, so equal poses
// across runs are not trivial.
RunRequest Request(const fs::path& input, const fs::path& out) {
  RunRequest request;
  request.input = input.string();
  request.method = "pgff";
  request.seed = 7;
  request.out = out.string();
  return request;
}

// The sequences and results folders of a process (about 100 MB), removed after its tests.
fs::path TempRoot() {
  static const fs::path root = test::MakeTempDir("interrupted_folder");
  return root;
}
struct RemoveTempRoot : ::testing::Environment {
  void TearDown() override { fs::remove_all(TempRoot()); }
};
[[maybe_unused]] ::testing::Environment* const kRemoveTempRoot =
    ::testing::AddGlobalTestEnvironment(new RemoveTempRoot);

// Made once per process, as are the runs below (ray casting and mapping are the slow part).
const Sequences& TheSequences() {
  static const Sequences sequences = [] {
    Sequences s;
    s.root = TempRoot();
    s.clean_dir = s.root / "sequence";
    sim::SimulationParams sp;
    sp.world = "corridor";
    sp.sensor = "vlp16";
    sp.duration_s = 6.0;
    sp.seed = 4;
    sp.world_params.rest_at_ends_s = 0.5;  // enough for the IMU initialisation; then walk into new corridor
    sim::SequenceSimulator simulator(sp);
    const loaders::SimWriteSummary written = loaders::WriteSimulation(simulator, s.clean_dir, {});
    PGFF_CHECK(written.frames == kFrames, "simulated {} frames, expected {}", written.frames, kFrames);
    // A record cut short, as a copy interrupted mid-file leaves it.
    s.broken_dir = s.root / "sequence_broken";
    fs::copy(s.clean_dir, s.broken_dir, fs::copy_options::recursive);
    s.broken_scan = s.broken_dir / "scans" / fmt::format("{:06d}.bin", kFailAt);
    fs::resize_file(s.broken_scan, fs::file_size(s.broken_scan) - 7);
    return s;
  }();
  return sequences;
}

struct FolderRun {
  fs::path out;
  pipeline::RunSummary summary;
};

const FolderRun& BrokenRun() {
  static const FolderRun run = [] {
    const fs::path out = TheSequences().root / "results_broken";
    return FolderRun{out, RunToFolder(Request(TheSequences().broken_dir, out))};
  }();
  return run;
}

const FolderRun& CleanRun() {
  static const FolderRun run = [] {
    const fs::path out = TheSequences().root / "results_clean";
    return FolderRun{out, RunToFolder(Request(TheSequences().clean_dir, out))};
  }();
  return run;
}

std::string FirstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string FirstLine(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

std::vector<std::string> LeftoverTemporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) found.push_back(entry.path().string());
  }
  return found;
}

TEST(InterruptedFolderTest, RunReportsTheStopNamingTheTruncatedFile) {
  const FolderRun& broken = BrokenRun();
  const Sequences& sequences = TheSequences();
  EXPECT_EQ(broken.summary.frames, kFailAt);
  EXPECT_NE(broken.summary.stopped.find(sequences.broken_scan.string()), std::string::npos)
      << broken.summary.stopped;
  EXPECT_NE(broken.summary.stopped.find("24-byte point records"), std::string::npos)
      << broken.summary.stopped;
  try {
    ThrowIfStopped(broken.summary);
    FAIL() << "a stopped run was not reported";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), broken.summary.stopped + " (results so far were written)");
  }
}

TEST(InterruptedFolderTest, RunJsonSaysStoppedAfterTheFramesRead) {
  const FolderRun& broken = BrokenRun();
  const Sequences& sequences = TheSequences();
  const results::ResultsFolder folder = results::LoadResultsFolder(broken.out);
  // The one warning is the status (issue 25: readers say clearly that the folder is not a complete run).
  ASSERT_EQ(folder.warnings.size(), 1u);
  EXPECT_NE(folder.warnings.front().find("status \"stopped\""), std::string::npos) << folder.warnings.front();
  ASSERT_TRUE(fs::is_regular_file(broken.out / results::kRunJson));
  const nlohmann::json& run = folder.run;
  EXPECT_EQ(run["status"], "stopped");
  ASSERT_TRUE(run.contains("stopped")) << run.dump();
  EXPECT_EQ(run["stopped"]["after_frames"], kFailAt);
  const std::string error = run["stopped"]["error"].get<std::string>();
  EXPECT_EQ(error, broken.summary.stopped);
  EXPECT_NE(error.find(sequences.broken_scan.string()), std::string::npos) << error;
  EXPECT_EQ(run["counts"]["frames"], kFailAt);
  EXPECT_EQ(run["input"]["path"], sequences.broken_dir.string());
}

TEST(InterruptedFolderTest, FramesAndTrajectoriesCoverTheFramesRead) {
  const FolderRun& broken = BrokenRun();
  const results::ResultsFolder folder = results::LoadResultsFolder(broken.out);
  ASSERT_TRUE(folder.frames);
  ASSERT_EQ(folder.frames->rows, kFailAt);
  const std::vector<double> index = folder.frames->Column("index");
  for (std::size_t i = 0; i < kFailAt; ++i) EXPECT_EQ(index[i], static_cast<double>(i)) << "row " << i;

  // Frames without a pose are those while the IMU initialises, at the start.
  const std::size_t poses = kFailAt - broken.summary.frames_without_pose;
  ASSERT_GT(poses, kFailAt / 2);
  EXPECT_EQ(folder.run["counts"]["poses"], poses);
  ASSERT_EQ(folder.trajectory.Size(), poses);
  ASSERT_EQ(folder.odometry.Size(), poses);
  const results::OdometryWithCovariance odometry = results::ReadOdometryWithCovariance(broken.out);
  const results::StampedPoseCovariances covariances =
      results::ReadPoseCovariancesCsv(broken.out / results::kOdometryCovarianceCsv);
  ASSERT_EQ(odometry.poses.Size(), poses);
  ASSERT_EQ(covariances.stamps_ns.size(), poses);
  ASSERT_EQ(covariances.covariances.size(), poses);

  const std::vector<TimeNs> frame_stamps = results::ReadFrameStamps(broken.out);
  ASSERT_EQ(frame_stamps.size(), kFailAt);
  for (std::size_t k = 0; k < poses; ++k) {
    const TimeNs frame_stamp = frame_stamps[broken.summary.frames_without_pose + k];
    EXPECT_EQ(folder.trajectory.stamps_ns[k], frame_stamp) << "pose " << k;
    EXPECT_EQ(folder.odometry.stamps_ns[k], frame_stamp) << "pose " << k;
    EXPECT_EQ(covariances.stamps_ns[k], frame_stamp) << "pose " << k;
    EXPECT_GT(covariances.covariances[k].trace(), 0.0) << "pose " << k;
  }
}

TEST(InterruptedFolderTest, LoopFilesMapAndSnapshotsAreThoseOfTheFramesRead) {
  const FolderRun& broken = BrokenRun();
  const results::ResultsFolder folder = results::LoadResultsFolder(broken.out);
  // loops.csv and loop_edges.csv exist with their headers (rows only if loops were found).
  EXPECT_TRUE(folder.loops);
  const std::string loops_header = FirstLine(broken.out / results::kLoopsCsv);
  EXPECT_EQ(loops_header.rfind("id,query_frame,match_frame,", 0), 0u) << loops_header;
  EXPECT_EQ(loops_header, FirstLine(results::LoopsCsv(nullptr)));
  const std::string edges_header = FirstLine(broken.out / results::kLoopEdgesCsv);
  EXPECT_EQ(edges_header.rfind("hypothesis_id,query_frame,match_frame,", 0), 0u) << edges_header;
  EXPECT_EQ(results::ReadLoopEdgesCsv(broken.out / results::kLoopEdgesCsv).size(),
            broken.summary.loops_committed);

  // map.ply: the keyframes read so far, as many points as the run said.
  ASSERT_EQ(folder.map_ply, broken.out / results::kMapPly);
  const AttributedCloud map = results::ReadPly(folder.map_ply);
  EXPECT_GT(broken.summary.keyframes, 0u);
  EXPECT_GT(map.Size(), 1000u);
  EXPECT_EQ(map.Size(), broken.summary.map_points);
  EXPECT_EQ(folder.run["map"]["points"], map.Size());
  EXPECT_EQ(folder.run["map"]["keyframes"], broken.summary.keyframes);
  EXPECT_TRUE(map.CheckConsistent().empty()) << map.CheckConsistent();

  // Snapshots are frames 10, 20, 30, 40, 50 of 60 (pipeline::IsSnapshotFrame): those before kFailAt only.
  std::vector<std::string> snapshots;
  for (const fs::path& p : folder.snapshots) snapshots.push_back(p.filename().string());
  EXPECT_EQ(snapshots, (std::vector<std::string>{"frame_000010.ply", "frame_000020.ply", "frame_000030.ply",
                                                 "frame_000040.ply"}));

  EXPECT_EQ(LeftoverTemporaries(broken.out), std::vector<std::string>{});
}

TEST(InterruptedFolderTest, CleanRunIsCompleteAndStartsWithTheInterruptedRunsPoses) {
  const FolderRun& clean_run = CleanRun();
  const FolderRun& broken_run = BrokenRun();
  EXPECT_TRUE(clean_run.summary.stopped.empty()) << clean_run.summary.stopped;
  EXPECT_NO_THROW(ThrowIfStopped(clean_run.summary));
  const results::ResultsFolder clean = results::LoadResultsFolder(clean_run.out);
  const results::ResultsFolder broken = results::LoadResultsFolder(broken_run.out);
  EXPECT_EQ(clean.run["status"], "complete");
  EXPECT_FALSE(clean.run.contains("stopped"));
  EXPECT_EQ(clean_run.summary.frames, kFrames);
  ASSERT_TRUE(clean.frames);
  EXPECT_EQ(clean.frames->rows, kFrames);
  EXPECT_EQ(clean_run.summary.frames_without_pose, broken_run.summary.frames_without_pose);
  ASSERT_EQ(clean.odometry.Size(), kFrames - clean_run.summary.frames_without_pose);
  EXPECT_EQ(clean.trajectory.Size(), clean.odometry.Size());
  EXPECT_GT(clean_run.summary.keyframes, broken_run.summary.keyframes);
  EXPECT_GT(clean_run.summary.map_points, broken_run.summary.map_points);  // 1.5 s more walk: new keyframes
  EXPECT_EQ(clean.snapshots.size(), 5u);                                   // frames 10, 20, 30, 40, 50
  EXPECT_EQ(LeftoverTemporaries(clean_run.out), std::vector<std::string>{});

  // The odometry is causal: the interrupted run's poses are the clean run's first ones, bit for bit.
  ASSERT_LT(broken.odometry.Size(), clean.odometry.Size());
  for (std::size_t k = 0; k < broken.odometry.Size(); ++k) {
    EXPECT_EQ(broken.odometry.stamps_ns[k], clean.odometry.stamps_ns[k]) << "pose " << k;
    EXPECT_TRUE(broken.odometry.poses[k].matrix() == clean.odometry.poses[k].matrix()) << "pose " << k;
  }
}

}  // namespace
}  // namespace pgff
