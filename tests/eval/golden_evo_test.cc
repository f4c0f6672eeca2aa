// Golden values of evo 1.36.5 (../shared/data/README.md, trajectories/evo/). The values given with all
// their digits are matched to 1e-9 (both sides compute in double; the differences are summation order);
// the ones given with 6 decimals are matched to half a unit of their last digit.
#include <gtest/gtest.h>

#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/eval/metrics.h"
#include "pgff/common/trajectory_io.h"
#include "shared_data.h"

namespace pgff::eval {
namespace {

constexpr double kFullDigits = 1e-9;
constexpr double kSixDecimals = 5e-7;

struct Pair {
  Trajectory ref;
  Trajectory est;
};

Pair AssociatedPair(const std::filesystem::path& ref_path, const std::filesystem::path& est_path) {
  const Trajectory ref = ReadTrajectory(ref_path, GuessFormat(ref_path));
  const Trajectory est = ReadTrajectory(est_path, GuessFormat(est_path));
  const Association association = Associate(ref, est);
  EXPECT_TRUE(association.Ok()) << association.failure;
  return {Subset(ref, association.ref_indices), Subset(est, association.est_indices)};
}

TEST(GoldenEvo, Kitti00OrbApeSe3MatchesEvo) {
  PGFF_REQUIRE_SHARED_DATA(gt, "trajectories/evo/KITTI_00_gt.txt");
  PGFF_REQUIRE_SHARED_DATA(orb, "trajectories/evo/KITTI_00_ORB.txt");
  const Pair pair = AssociatedPair(gt, orb);
  const AteResult ate = ComputeAte(pair.ref, pair.est, Alignment::kSe3);
  ASSERT_TRUE(ate.Ok()) << ate.failure;
  EXPECT_EQ(ate.statistics.n, 4541u);
  EXPECT_NEAR(ate.statistics.rmse, 1.3034497145650266, kFullDigits);
  EXPECT_NEAR(ate.statistics.mean, 1.1569971285389768, kFullDigits);
  EXPECT_NEAR(ate.statistics.median, 1.065624769555848, kFullDigits);
  EXPECT_NEAR(ate.statistics.std, 0.6002822693968323, kFullDigits);
  EXPECT_NEAR(ate.statistics.min, 0.06931322021483087, kFullDigits);
  EXPECT_NEAR(ate.statistics.max, 3.587949120678954, kFullDigits);
}

TEST(GoldenEvo, Kitti00OrbRpeTranslation10mMatchesEvo) {
  PGFF_REQUIRE_SHARED_DATA(gt, "trajectories/evo/KITTI_00_gt.txt");
  PGFF_REQUIRE_SHARED_DATA(orb, "trajectories/evo/KITTI_00_ORB.txt");
  const Pair pair = AssociatedPair(gt, orb);
  RpeOptions options;
  options.delta = 10.0;
  options.delta_unit = DeltaUnit::kMeters;
  const RpeResult rpe = ComputeRpe(pair.ref, pair.est, options);
  EXPECT_NEAR(rpe.translation.rmse, 0.22626134329310163, kFullDigits);
  EXPECT_NEAR(rpe.translation.mean, 0.16901737200653275, kFullDigits);
  EXPECT_NEAR(rpe.translation.median, 0.13848432516645606, kFullDigits);
  EXPECT_NEAR(rpe.translation.max, 1.2722090778658726, kFullDigits);
}

TEST(GoldenEvo, Kitti00OrbRpeTranslation100mMatchesEvo) {
  PGFF_REQUIRE_SHARED_DATA(gt, "trajectories/evo/KITTI_00_gt.txt");
  PGFF_REQUIRE_SHARED_DATA(orb, "trajectories/evo/KITTI_00_ORB.txt");
  const Pair pair = AssociatedPair(gt, orb);
  RpeOptions options;
  options.delta = 100.0;
  options.delta_unit = DeltaUnit::kMeters;
  const RpeResult rpe = ComputeRpe(pair.ref, pair.est, options);
  EXPECT_EQ(rpe.translation.n, 35u);
  EXPECT_NEAR(rpe.translation.rmse, 1.102742, kSixDecimals);
}

TEST(GoldenEvo, Freiburg1XyzAssociatesTo785Pairs) {
  PGFF_REQUIRE_SHARED_DATA(gt, "trajectories/evo/freiburg1_xyz-groundtruth.txt");
  PGFF_REQUIRE_SHARED_DATA(est, "trajectories/evo/freiburg1_xyz-rgbdslam.txt");
  const Association association = Associate(ReadTum(gt), ReadTum(est));
  EXPECT_EQ(association.method, AssociationMethod::kStamps);
  EXPECT_EQ(association.Size(), 785u);
}

TEST(GoldenEvo, Freiburg1XyzApeMatchesEvoForEachAlignment) {
  PGFF_REQUIRE_SHARED_DATA(gt, "trajectories/evo/freiburg1_xyz-groundtruth.txt");
  PGFF_REQUIRE_SHARED_DATA(est, "trajectories/evo/freiburg1_xyz-rgbdslam.txt");
  const Pair pair = AssociatedPair(gt, est);
  const AteResult se3 = ComputeAte(pair.ref, pair.est, Alignment::kSe3);
  EXPECT_EQ(se3.statistics.n, 785u);
  EXPECT_NEAR(se3.statistics.rmse, 0.013470088849733684, kFullDigits);
  EXPECT_NEAR(se3.statistics.mean, 0.012024498709110232, kFullDigits);
  EXPECT_NEAR(ComputeAte(pair.ref, pair.est, Alignment::kNone).statistics.rmse, 0.020079, kSixDecimals);
  EXPECT_NEAR(ComputeAte(pair.ref, pair.est, Alignment::kSim3).statistics.rmse, 0.013389, kSixDecimals);
}

}  // namespace
}  // namespace pgff::eval
