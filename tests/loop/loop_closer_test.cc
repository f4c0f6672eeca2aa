#include "pgff/loop/loop_closer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/results/loops_csv.h"
#include "synthetic_scene.h"

namespace pgff {
namespace {

using loop_test::AngleDeg;
using loop_test::Box;
using loop_test::PlanarPose;
using loop_test::Scene;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kAliasOffsetX = 400.0;  // place B, an alias of part of place A
constexpr int kFramesPerPass = 41;
constexpr int kKeyframeEvery = 3;

// Place A around the origin; place B at x + 400 repeats A's boxes in x < kSharedMaxX (the aliased part) and
// has different boxes elsewhere. Ground everywhere.
constexpr double kSharedMaxX = -12.0;

Scene RevisitWorld() {
  Rng rng(42);
  const std::vector<Box> boxes_a = loop_test::RandomBoxes(rng, {-50, -30}, {50, 30}, 70);
  std::vector<Box> boxes_b = loop_test::RandomBoxes(rng, {kSharedMaxX, -30}, {50, 30}, 45);
  for (const Box& b : boxes_a) {
    if (b.centre_xy.x() < kSharedMaxX) boxes_b.push_back(b);
  }
  for (Box& b : boxes_b) b.centre_xy.x() += kAliasOffsetX;
  Scene scene;
  scene.AddGround({-60, -40}, {60, 40}, 1.0);
  scene.AddGround({kAliasOffsetX - 60, -40}, {kAliasOffsetX + 60, 40}, 1.0);
  scene.AddBoxes(boxes_a, 0.4);
  scene.AddBoxes(boxes_b, 0.4);
  return scene;
}

struct Frame {
  Eigen::Isometry3d T_world_true;
  Eigen::Isometry3d T_world_odom;
};

// Pass 1 through A (+x), pass 2 through B (+x) from its aliased end, pass 3 back through A (-x, 1 m to the
// side) with the odometry drifted by several metres and degrees.
std::vector<Frame> RevisitRoute() {
  std::vector<Frame> frames;
  for (int k = 0; k < kFramesPerPass; ++k) {
    const Eigen::Isometry3d T = PlanarPose(-20.0 + k, 0.0, 0.0);
    frames.push_back({T, T});
  }
  const Eigen::Isometry3d drift_b = PlanarPose(5.0, -3.0, 3.0 * kDeg, 0.0);
  for (int k = 0; k < kFramesPerPass; ++k) {
    const Eigen::Isometry3d T = PlanarPose(kAliasOffsetX - 20.0 + k, 0.0, 0.0);
    frames.push_back({T, drift_b * T});
  }
  for (int k = 0; k < kFramesPerPass; ++k) {
    const Eigen::Isometry3d drift = PlanarPose(-6.0 + 0.005 * k, 4.0, (-5.0 + 0.03 * k) * kDeg, 0.0);
    const Eigen::Isometry3d T = PlanarPose(20.0 - k, 1.0, std::numbers::pi);
    frames.push_back({T, drift * T});
  }
  return frames;
}

LoopCloserParams TestParams(const std::string& mode) {
  LoopCloserParams p;
  p.scan_context.exclude_recent_keyframes = 10;
  p.verification.max_verifications = 2;
  p.hypotheses.mode = ParseSpellingOrThrow<LoopMode>(mode, "hypotheses.mode");
  // The alias here sits where odometry could never put it; these tests are about the paper's evidence,
  // so the odometry gate (a pgff addition, tested below) is off.
  p.verification.odometry_gate_fraction = 0.0;
  return p;
}

struct RunResult {
  std::vector<LoopConstraint> constraints;
  std::vector<Frame> frames;
  std::vector<int> keyframe_frame;  // keyframe id -> frame index
};

/// Runs the first num_frames frames of RevisitRoute (all by default) through the closer.
RunResult RunRevisit(LoopCloser& closer, int num_frames = 3 * kFramesPerPass) {
  const Scene scene = RevisitWorld();
  RunResult run;
  run.frames = RevisitRoute();
  run.frames.resize(num_frames);
  Rng rng(7);
  for (int f = 0; f < static_cast<int>(run.frames.size()); ++f) {
    const Frame& frame = run.frames[f];
    const std::vector<Eigen::Vector3f> scan = scene.ScanFrom(frame.T_world_true, 30.0, rng, 0.5, 0.02);
    const TimeNs stamp = SecondsToNs(0.1 * f);
    if (f % kKeyframeEvery == 0) {
      const int id = static_cast<int>(run.keyframe_frame.size());
      run.keyframe_frame.push_back(f);
      for (const LoopConstraint& c : closer.AddKeyframe({id, f, stamp, frame.T_world_odom, scan})) {
        run.constraints.push_back(c);
      }
    }
    for (const LoopConstraint& c : closer.OnFrame(f, frame.T_world_odom, scan, stamp))
      run.constraints.push_back(c);
  }
  return run;
}

Eigen::Isometry3d TrueRelative(const RunResult& run, const LoopConstraint& c) {
  const Eigen::Isometry3d& T_world_match = run.frames[run.keyframe_frame[c.match_keyframe]].T_world_true;
  const Eigen::Isometry3d& T_world_query = run.frames[run.keyframe_frame[c.query_keyframe]].T_world_true;
  return T_world_match.inverse() * T_world_query;
}

bool InAlias(const RunResult& run, int keyframe) {
  const int f = run.keyframe_frame[keyframe];
  return f >= kFramesPerPass && f < 2 * kFramesPerPass;
}

// loops.csv (results/loops_csv.h): the exact header, one row per record, 14 fields, statuses from the
// documented set, histories of pending/resolved hypotheses as frame:posterior pairs; WriteLoopsCsv writes the
// same text.
void ExpectLoopsCsvIsComplete(const LoopCloser& closer) {
  const std::string csv = results::LoopsCsv(&closer);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(
      line,
      "id,query_frame,match_frame,query_keyframe,match_keyframe,created_frame,descriptor_score,yaw_guess_deg,"
      "fitness,rmse_m,status,reason,resolved_frame,posterior_history");
  const std::set<std::string> statuses = {"committed", "rejected", "pruned",
                                          "expired",   "pending",  "unverified"};
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    ASSERT_EQ(f.size(), 14u) << line;
    EXPECT_TRUE(statuses.contains(f[10])) << line;
    if (f[10] != "pending") {
      EXPECT_FALSE(f[11].empty()) << line;  // every decision has a reason
    }
    if (f[10] == "committed" || f[10] == "pending") {
      EXPECT_NE(f[13].find(':'), std::string::npos) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, closer.Records().size());
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("pgff_loops_test_" + std::to_string(::getpid()) + ".csv");
  results::WriteLoopsCsv(path, &closer);
  std::ifstream file(path);
  const std::string written((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, csv);
  std::filesystem::remove(path);
  EXPECT_THROW(results::WriteLoopsCsv("/nonexistent_dir_pgff/loops.csv", &closer), RuntimeError);
}

TEST(LoopCloserTest, DeferredCommitsTheTrueRevisitAndNotTheAlias) {
  LoopCloser closer(TestParams("deferred"));
  const RunResult run = RunRevisit(closer);
  std::printf("%s", results::LoopsCsv(&closer).c_str());
  const LoopCloserStats s = closer.Stats();
  std::printf(
      "hypotheses %d committed %d rejected %d expired %d pending %d; mean active %.2f, frames to commit "
      "%.1f (%.2f s); OnFrame %.3f ms (max %.2f), AddKeyframe %.1f ms (max %.1f)\n",
      s.hypotheses, s.committed, s.rejected, s.expired, s.pending, s.mean_active_hypotheses,
      s.mean_frames_to_commit, s.mean_seconds_to_commit, s.mean_on_frame_ms, s.max_on_frame_ms,
      s.mean_add_keyframe_ms, s.max_add_keyframe_ms);
  ASSERT_FALSE(run.constraints.empty());
  // The alias did become a hypothesis (descriptor and registration were fooled), and was not committed.
  int alias_hypotheses = 0;
  for (const auto& [id, h] : closer.Hypotheses().All()) {
    if (!InAlias(run, h.query_keyframe)) continue;
    ++alias_hypotheses;
    EXPECT_NE(h.status, HypothesisStatus::kCommitted) << "alias hypothesis " << id;
  }
  EXPECT_GT(alias_hypotheses, 0);
  for (const LoopConstraint& c : run.constraints) {
    EXPECT_FALSE(InAlias(run, c.query_keyframe)) << "alias committed: hypothesis " << c.hypothesis_id;
    const Eigen::Isometry3d error = TrueRelative(run, c).inverse() * c.T_match_query;
    EXPECT_LT(error.translation().norm(), 0.1) << "hypothesis " << c.hypothesis_id;
    EXPECT_LT(AngleDeg(error.rotation()), 1.0) << "hypothesis " << c.hypothesis_id;
    EXPECT_GT(c.commit_frame, run.keyframe_frame[c.query_keyframe]);  // deferred
    EXPECT_GT(c.information.trace(), 0.0);
  }
  EXPECT_EQ(s.committed, static_cast<int>(run.constraints.size()));
  EXPECT_GT(s.mean_frames_to_commit, 0.0);
  EXPECT_NEAR(s.mean_seconds_to_commit, 0.1 * s.mean_frames_to_commit, 1e-6);
  ExpectLoopsCsvIsComplete(closer);
}

TEST(LoopCloserTest, ImmediateModeCommitsAtVerificationAliasIncluded) {
  LoopCloserParams params = TestParams("immediate");
  params.verification.max_verifications = 1;
  params.verification.method =
      RegistrationMethod::kIcp;  // the cheaper registration keeps the test fast; the mode is under test
  LoopCloser closer(params);
  const RunResult run = RunRevisit(closer, kFramesPerPass + 20);  // A, then the first half of its alias B
  ASSERT_FALSE(run.constraints.empty());
  for (const LoopConstraint& c : run.constraints)
    EXPECT_EQ(c.commit_frame, run.keyframe_frame[c.query_keyframe]);
  int alias = 0;
  for (const LoopConstraint& c : run.constraints) alias += InAlias(run, c.query_keyframe) ? 1 : 0;
  std::printf("immediate: %zu commits, %d in the alias\n", run.constraints.size(), alias);
  // The baseline the paper compares against: the aliased place is committed.
  EXPECT_GT(alias, 0);
  EXPECT_EQ(closer.Stats().mean_active_hypotheses, 0.0);
}

TEST(LoopCloserTest, OffModeDoesNothing) {
  LoopCloser closer(TestParams("off"));
  const RunResult run = RunRevisit(closer);
  EXPECT_TRUE(run.constraints.empty());
  EXPECT_TRUE(closer.Records().empty());
}

// With the odometry gate on (the default), the alias is never registered nor committed, in either mode,
// while the true revisit still closes.
TEST(LoopCloserTest, OdometryGateKeepsTheAliasOutInBothModes) {
  for (const std::string mode : {"immediate", "deferred"}) {
    LoopCloserParams params = TestParams(mode);
    params.verification.odometry_gate_fraction = LoopVerificationParams{}.odometry_gate_fraction;
    LoopCloser closer(params);
    const RunResult r = RunRevisit(closer);
    int gated = 0;
    for (const LoopCandidateRecord& rec : closer.Records()) gated += rec.reason.rfind("odometry gate", 0) == 0;
    EXPECT_GT(gated, 0) << mode;
    EXPECT_EQ(closer.Stats().odometry_gated, gated) << mode;
    ASSERT_FALSE(r.constraints.empty()) << mode;
    for (const LoopConstraint& c : r.constraints) {
      const Eigen::Isometry3d T_true = r.frames[r.keyframe_frame[c.match_keyframe]].T_world_true.inverse() *
                                       r.frames[r.keyframe_frame[c.query_keyframe]].T_world_true;
      EXPECT_LT((T_true.inverse() * c.T_match_query).translation().norm(), 0.1) << mode;
    }
  }
}

}  // namespace
}  // namespace pgff
