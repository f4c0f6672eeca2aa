#include "pgff/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "eval_test_util.h"

namespace pgff::eval {
namespace {

constexpr double kExact = 1e-12;

TEST(Statistics, MatchesHandComputedValues) {
  const Statistics s = ComputeStatistics({3.0, 1.0, 4.0, 1.0, 5.0});
  EXPECT_EQ(s.n, 5u);
  EXPECT_NEAR(s.mean, 2.8, kExact);
  EXPECT_NEAR(s.median, 3.0, kExact);
  EXPECT_NEAR(s.rmse, std::sqrt(52.0 / 5.0), kExact);
  EXPECT_NEAR(s.std, 1.6, kExact);  // population: sum (x - 2.8)^2 / 5 = 12.8 / 5
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 5.0);
}

TEST(Statistics, EvenCountMedianIsMeanOfMiddleValues) {
  EXPECT_NEAR(ComputeStatistics({4.0, 1.0, 3.0, 2.0}).median, 2.5, kExact);
}

TEST(Statistics, EmptyListGivesZeroCount) {
  const Statistics s = ComputeStatistics({});
  EXPECT_EQ(s.n, 0u);
  EXPECT_EQ(s.rmse, 0.0);
}

TEST(RotationAngle, KnownAnglesIncludingTinyAndNearPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  for (const double angle : {0.0, 1e-9, 1e-4, 0.3, 2.0, std::numbers::pi - 1e-6, std::numbers::pi}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_NEAR(RotationAngleRad(R), angle, 1e-9) << "angle " << angle;
  }
}

TEST(Ate, EstimateMovedBySim3HasZeroErrorAfterSim3AlignmentOnly) {
  const Trajectory ref = synthetic::Helix(300);
  Sim3Transform moved;
  moved.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  moved.translation = Eigen::Vector3d(5.0, 1.0, -2.0);
  moved.scale = 0.5;
  const Trajectory est = Transformed(ref, moved);
  EXPECT_LT(ComputeAte(ref, est, Alignment::kSim3).statistics.max, 1e-9);
  EXPECT_GT(ComputeAte(ref, est, Alignment::kSe3).statistics.rmse, 1.0);
  EXPECT_GT(ComputeAte(ref, est, Alignment::kNone).statistics.rmse, 1.0);
}

TEST(Ate, ConstantOffsetIsTheErrorWithoutAlignment) {
  const Trajectory ref = synthetic::Helix(50);
  Sim3Transform shift;
  shift.translation = Eigen::Vector3d(0.3, 0.4, 0.0);
  const AteResult ate = ComputeAte(ref, Transformed(ref, shift), Alignment::kNone);
  EXPECT_NEAR(ate.statistics.rmse, 0.5, kExact);
  EXPECT_NEAR(ate.statistics.std, 0.0, kExact);
  EXPECT_EQ(ate.statistics.n, 50u);
}

TEST(Ate, DegenerateAlignmentIsReportedNotThrown) {
  const AteResult ate = ComputeAte(synthetic::Line(10, 1.0), synthetic::Line(10, 1.0), Alignment::kSe3);
  EXPECT_FALSE(ate.Ok());
}

TEST(Rpe, IdenticalTrajectoriesHaveZeroError) {
  const Trajectory ref = synthetic::Helix(400);
  for (const DeltaUnit unit : {DeltaUnit::kFrames, DeltaUnit::kMeters}) {
    for (const bool all_pairs : {false, true}) {
      RpeOptions options;
      options.delta = unit == DeltaUnit::kFrames ? 7.0 : 5.0;
      options.delta_unit = unit;
      options.all_pairs = all_pairs;
      const RpeResult rpe = ComputeRpe(ref, ref, options);
      EXPECT_GT(rpe.translation.n, 10u);
      EXPECT_LT(rpe.translation.max, 1e-12);
      EXPECT_LT(rpe.rotation.max, 1e-6);
    }
  }
}

TEST(Rpe, GlobalRigidMotionDoesNotChangeRelativeErrors) {
  const Trajectory ref = synthetic::Helix(100);
  Sim3Transform rigid;
  rigid.rotation = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.0, 0.6, 0.8)).toRotationMatrix();
  rigid.translation = Eigen::Vector3d(100.0, -20.0, 3.0);
  const RpeResult rpe = ComputeRpe(ref, Transformed(ref, rigid), RpeOptions{});
  EXPECT_LT(rpe.translation.max, 1e-9);
  EXPECT_LT(rpe.rotation.max, 1e-6);
}

TEST(Rpe, ScaledLineGivesScaledStepAsError) {
  RpeOptions options;
  options.delta = 2.0;
  const RpeResult rpe = ComputeRpe(synthetic::Line(11, 1.0), synthetic::Line(11, 1.1), options);
  EXPECT_EQ(rpe.translation.n, 5u);
  EXPECT_NEAR(rpe.translation.rmse, 0.2, kExact);  // 2 frames: 2.2 m instead of 2 m, not divided by delta
  EXPECT_NEAR(rpe.rotation.max, 0.0, kExact);
}

TEST(SelectPairs, FrameDeltas) {
  RpeOptions options;
  options.delta = 3.0;
  EXPECT_EQ(SelectPairs(synthetic::Line(10, 1.0), options), (std::vector<IndexPair>{{0, 3}, {3, 6}, {6, 9}}));
  options.all_pairs = true;
  EXPECT_EQ(SelectPairs(synthetic::Line(6, 1.0), options), (std::vector<IndexPair>{{0, 3}, {1, 4}, {2, 5}}));
}

TEST(SelectPairs, MetreDeltasWalkThePathAndNeverStartAtZero) {
  RpeOptions options;
  options.delta = 2.5;
  options.delta_unit = DeltaUnit::kMeters;
  // 1 m steps: ids where 2.5 m have accumulated since the last id: 3, 6, 9 (index 0 is not an id).
  EXPECT_EQ(SelectPairs(synthetic::Line(11, 1.0), options), (std::vector<IndexPair>{{3, 6}, {6, 9}}));
}

/// numpy-style oracle of evo's all-pairs path filter: argmin over every later pose.
std::vector<IndexPair> BruteForceAllPairs(const Trajectory& trajectory, double delta_m, double tolerance_m) {
  std::vector<double> accumulated(trajectory.Size(), 0.0);
  for (std::size_t k = 1; k < trajectory.Size(); ++k) {
    accumulated[k] = accumulated[k - 1] + (trajectory.Position(k) - trajectory.Position(k - 1)).norm();
  }
  std::vector<IndexPair> pairs;
  for (std::size_t i = 0; i + 1 < trajectory.Size(); ++i) {
    std::size_t best = i + 1;
    for (std::size_t j = i + 1; j < trajectory.Size(); ++j) {
      if (std::abs(accumulated[j] - accumulated[i] - delta_m) <
          std::abs(accumulated[best] - accumulated[i] - delta_m))
        best = j;
    }
    if (std::abs(accumulated[best] - accumulated[i] - delta_m) <= tolerance_m) pairs.emplace_back(i, best);
  }
  return pairs;
}

TEST(SelectPairs, AllPairsByPathMatchesBruteForce) {
  Trajectory trajectory = synthetic::Helix(600);
  for (std::size_t i = 200; i < 230; ++i) trajectory.poses[i] = trajectory.poses[199];  // standing still
  RpeOptions options;
  options.delta_unit = DeltaUnit::kMeters;
  options.all_pairs = true;
  for (const double delta : {0.3, 2.0, 7.77, 50.0}) {
    options.delta = delta;
    EXPECT_EQ(SelectPairs(trajectory, options), BruteForceAllPairs(trajectory, delta, 0.1 * delta))
        << "delta " << delta;
  }
}

TEST(RpeOptions, ValidateNamesTheProblem) {
  RpeOptions options;
  options.delta = 1.5;
  EXPECT_NE(options.Validate().find("integer"), std::string::npos);
  options.delta_unit = DeltaUnit::kMeters;
  EXPECT_TRUE(options.Validate().empty());
  options.delta = -1.0;
  EXPECT_FALSE(options.Validate().empty());
}

}  // namespace
}  // namespace pgff::eval
