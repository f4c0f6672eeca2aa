#include "pgff/eval/association.h"

#include <gtest/gtest.h>

#include "eval_test_util.h"

namespace pgff::eval {
namespace {

constexpr TimeNs kMs = 1'000'000;

Trajectory AtStamps(const std::vector<TimeNs>& stamps_ns) {
  Trajectory trajectory;
  for (const TimeNs stamp : stamps_ns) trajectory.Add(stamp, Eigen::Isometry3d::Identity());
  return trajectory;
}

TEST(AssociateByStamps, MatchesEachShorterStampToNearestWithinTolerance) {
  const Trajectory ref = AtStamps({0, 10 * kMs, 20 * kMs, 30 * kMs, 40 * kMs, 50 * kMs});
  const Trajectory est = AtStamps({1 * kMs, 19 * kMs, 33 * kMs, 70 * kMs});
  const Association a = AssociateByStamps(ref, est, 5 * kMs);
  ASSERT_TRUE(a.Ok());
  EXPECT_EQ(a.est_indices, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.ref_indices, (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_EQ(a.unmatched, 1u);  // 70 ms is 20 ms from the last reference stamp
}

TEST(AssociateByStamps, ToleranceIsInclusiveAndExact) {
  const Trajectory ref = AtStamps({0, 100 * kMs});
  const Trajectory est = AtStamps({10 * kMs, 89 * kMs + 999'999});
  const Association a = AssociateByStamps(ref, est, 10 * kMs);
  EXPECT_EQ(a.est_indices, (std::vector<std::size_t>{0}));  // |dt| = 10 ms kept, 10.000001 ms dropped
}

TEST(AssociateByStamps, ReferenceIsMatchedIntoEstimateWhenShorter) {
  const Trajectory ref = AtStamps({10 * kMs, 30 * kMs});
  const Trajectory est = AtStamps({0, 11 * kMs, 20 * kMs, 29 * kMs});
  const Association a = AssociateByStamps(ref, est, 5 * kMs);
  EXPECT_EQ(a.ref_indices, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(a.est_indices, (std::vector<std::size_t>{1, 3}));
}

TEST(AssociateByStamps, TieGoesToTheEarlierStampAndLongerStampsMayRepeat) {
  // As evo (numpy argmin): the same reference stamp can serve two estimate stamps.
  const Trajectory ref = AtStamps({0, 10 * kMs, 20 * kMs});
  const Trajectory est = AtStamps({5 * kMs, 9 * kMs});
  const Association a = AssociateByStamps(ref, est, 10 * kMs);
  EXPECT_EQ(a.ref_indices, (std::vector<std::size_t>{0, 1}));
  const Trajectory est2 = AtStamps({9 * kMs, 11 * kMs});
  EXPECT_EQ(AssociateByStamps(ref, est2, 10 * kMs).ref_indices, (std::vector<std::size_t>{1, 1}));
}

TEST(AssociateByStamps, NoPairIsAFailureInWords) {
  const Association a = AssociateByStamps(AtStamps({0}), AtStamps({1000 * kMs}), 10 * kMs);
  EXPECT_FALSE(a.Ok());
  EXPECT_NE(a.failure.find("no pair"), std::string::npos);
}

TEST(AssociateByFrameIds, PlainReferenceUsesLineIndexAsFrameId) {
  const Trajectory gt = synthetic::Line(10, 1.0);
  Trajectory est = synthetic::Line(4, 1.0);
  est.frame_ids = {2, 3, 7, 12};
  const Association a = AssociateByFrameIds(gt, est);
  EXPECT_EQ(a.method, AssociationMethod::kFrameIds);
  EXPECT_EQ(a.ref_indices, (std::vector<std::size_t>{2, 3, 7}));
  EXPECT_EQ(a.est_indices, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.unmatched, 1u);
}

TEST(AssociateByIndex, DifferentLengthsFailWithBothCounts) {
  const Association a = AssociateByIndex(synthetic::Line(5, 1.0), synthetic::Line(4, 1.0));
  EXPECT_FALSE(a.Ok());
  EXPECT_NE(a.failure.find("5"), std::string::npos);
  EXPECT_NE(a.failure.find("4"), std::string::npos);
  EXPECT_EQ(AssociateByIndex(synthetic::Line(5, 1.0), synthetic::Line(5, 2.0)).Size(), 5u);
}

TEST(Associate, PicksStampsThenFrameIdsThenIndex) {
  EXPECT_EQ(Associate(synthetic::Helix(5), synthetic::Helix(5)).method, AssociationMethod::kStamps);
  Trajectory with_ids = synthetic::Line(3, 1.0);
  with_ids.frame_ids = {0, 1, 2};
  EXPECT_EQ(Associate(synthetic::Line(3, 1.0), with_ids).method, AssociationMethod::kFrameIds);
  EXPECT_EQ(Associate(synthetic::Line(3, 1.0), synthetic::Line(3, 1.0)).method, AssociationMethod::kIndex);
  EXPECT_EQ(Associate(synthetic::Helix(3), synthetic::Line(3, 1.0)).method, AssociationMethod::kIndex);
}

TEST(Subset, KeepsStampsAndFrameIdsOfTheChosenPoses) {
  Trajectory trajectory = synthetic::Helix(5);
  trajectory.frame_ids = {10, 11, 12, 13, 14};
  const Trajectory subset = Subset(trajectory, {4, 1});
  ASSERT_EQ(subset.Size(), 2u);
  EXPECT_EQ(subset.frame_ids, (std::vector<long>{14, 11}));
  EXPECT_EQ(subset.stamps_ns[0], trajectory.stamps_ns[4]);
  EXPECT_TRUE(subset.poses[1].isApprox(trajectory.poses[1]));
}

}  // namespace
}  // namespace pgff::eval
