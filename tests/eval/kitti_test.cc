#include "pgff/eval/kitti.h"

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "pgff/eval/association.h"

namespace pgff::eval {
namespace {

constexpr double kExact = 1e-9;

KittiOptions NoAlignment() {
  KittiOptions options;
  options.alignment = Alignment::kNone;
  return options;
}

TEST(KittiDevkit, IdenticalTrajectoriesHaveZeroDrift) {
  const Trajectory gt = synthetic::Helix(3000);  // ~1200 m
  const KittiResult result = EvaluateKitti(gt, gt, NoAlignment());
  ASSERT_TRUE(result.Ok()) << result.failure;
  EXPECT_FALSE(result.segments.empty());
  EXPECT_NEAR(result.t_err_percent, 0.0, kExact);
  EXPECT_NEAR(result.r_err_deg_per_100m, 0.0, 1e-5);  // acos loses precision near 0, as in the devkit
  EXPECT_NEAR(result.ate_rmse_m, 0.0, kExact);
}

TEST(KittiDevkit, ScaledLineDriftsByItsScaleError) {
  // 1 m per frame ground truth, 1.01 m per frame estimate: 1 % translation drift on every segment.
  const KittiResult result =
      EvaluateKitti(synthetic::Line(1000, 1.0), synthetic::Line(1000, 1.01), NoAlignment());
  ASSERT_TRUE(result.Ok()) << result.failure;
  EXPECT_NEAR(result.t_err_percent, 1.0, 0.02);  // segment ends overshoot by < 1 frame of 100..800 m
  EXPECT_NEAR(result.r_err_deg_per_100m, 0.0, kExact);
}

TEST(KittiDevkit, Sim3AlignmentRemovesAScaleError) {
  const KittiResult result = EvaluateKitti(synthetic::Helix(3000), [] {
    Trajectory est = synthetic::Helix(3000);
    for (auto& T : est.poses) T.translation() *= 3.0;
    return est;
  }());
  ASSERT_TRUE(result.Ok()) << result.failure;
  EXPECT_NEAR(result.alignment.scale, 1.0 / 3.0, kExact);
  EXPECT_NEAR(result.t_err_percent, 0.0, kExact);
  EXPECT_NEAR(result.ate_rmse_m, 0.0, 1e-8);
}

TEST(KittiDevkit, SegmentsFollowGroundTruthPathAndEveryTenthFrame) {
  // 1 m steps, 901 frames: segments of 100..800 m start at frames 0, 10, ...; the last frame is the first
  // one strictly farther than the length (devkit rule), so 100 m from frame 0 ends at frame 101.
  const KittiResult result =
      EvaluateKitti(synthetic::Line(901, 1.0), synthetic::Line(901, 1.0), NoAlignment());
  ASSERT_FALSE(result.segments.empty());
  EXPECT_EQ(result.segments.front().first_frame, 0);
  EXPECT_EQ(result.segments.front().last_frame, 101);
  for (const KittiSegmentError& segment : result.segments) {
    EXPECT_EQ(segment.first_frame % 10, 0);
    EXPECT_GT(static_cast<double>(segment.last_frame - segment.first_frame), segment.length_m);
  }
  // Lengths L fit when first + L + 1 <= 900: for L = 800 only first in {0, ..., 90} -> 10 segments.
  std::size_t longest = 0;
  for (const auto& segment : result.segments) longest += segment.length_m == 800.0 ? 1 : 0;
  EXPECT_EQ(longest, 10u);
}

TEST(KittiDevkit, MissingEstimateFramesSkipTheirSegments) {
  const Trajectory gt = synthetic::Line(400, 1.0);
  Trajectory est = synthetic::Line(400, 1.0);
  est.frame_ids.resize(est.Size());
  for (std::size_t i = 0; i < est.Size(); ++i) est.frame_ids[i] = static_cast<long>(i);
  const std::size_t all = EvaluateKitti(gt, est, NoAlignment()).segments.size();
  // Drop frame 10 (a segment start) and frame 121 (a segment end).
  est = Subset(est, [] {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < 400; ++i) {
      if (i != 10 && i != 121) keep.push_back(i);
    }
    return keep;
  }());
  const KittiResult result = EvaluateKitti(gt, est, NoAlignment());
  ASSERT_TRUE(result.Ok()) << result.failure;
  EXPECT_EQ(result.frames, 398u);
  // Frame 10 starts 3 segments (100, 200, 300 m); frame 121 ends 100 m from frame 20.
  EXPECT_EQ(result.segments.size(), all - 4);
}

TEST(KittiDevkit, EstimateWithoutCommonFramesFails) {
  Trajectory est = synthetic::Line(5, 1.0);
  est.frame_ids = {100, 101, 102, 103, 104};
  const KittiResult result = EvaluateKitti(synthetic::Line(50, 1.0), est);
  EXPECT_FALSE(result.Ok());
}

TEST(KittiOptions, ValidateRejectsZeroStep) {
  KittiOptions options;
  options.step_frames = 0;
  EXPECT_FALSE(options.Validate().empty());
  EXPECT_TRUE(KittiOptions{}.Validate().empty());
}

}  // namespace
}  // namespace pgff::eval
