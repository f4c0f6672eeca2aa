// Golden values of the KITTI odometry devkit metric after Sim(3) alignment on sequence 09
// (../shared/data/README.md, trajectories/kitti_eval_example/), matched to 1e-9.
#include <gtest/gtest.h>

#include "pgff/eval/kitti.h"
#include "pgff/common/trajectory_io.h"
#include "shared_data.h"

namespace pgff::eval {
namespace {

constexpr double kFullDigits = 1e-9;

TEST(GoldenKitti, Sequence09DevkitErrorsAfterSim3MatchReference) {
  PGFF_REQUIRE_SHARED_DATA(gt_path, "trajectories/kitti_eval_example/09_gt.txt");
  PGFF_REQUIRE_SHARED_DATA(est_path, "trajectories/kitti_eval_example/09_estimate.txt");
  const Trajectory gt = ReadKitti(gt_path);
  const Trajectory est = ReadKitti(est_path);
  ASSERT_EQ(est.frame_ids.size(), 1589u);
  const KittiResult result = EvaluateKitti(gt, est);
  ASSERT_TRUE(result.Ok()) << result.failure;
  EXPECT_EQ(result.frames, 1589u);
  EXPECT_EQ(result.unmatched_frames, 0u);
  EXPECT_NEAR(result.t_err_percent, 2.884112511407129, kFullDigits);
  EXPECT_NEAR(result.r_err_deg_per_100m, 0.24905618674615418, kFullDigits);
  EXPECT_NEAR(result.ate_rmse_m, 8.38661922878607, kFullDigits);
}

}  // namespace
}  // namespace pgff::eval
