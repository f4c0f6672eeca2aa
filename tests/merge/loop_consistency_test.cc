// SelectConsistentLoops (issue 24): across sessions a verified loop is kept only when enough loops agree
// on one alignment T_worldA_worldB and no other alignment has comparable support.
#include <gtest/gtest.h>

#include "pgff/merge/cross_session.h"

namespace pgff::merge {
namespace {

InterSessionLoop LoopImplying(double x_m, double yaw_deg) {
  InterSessionLoop l;
  l.session_a = 0;
  l.session_b = 1;
  l.T_worldA_worldB = Eigen::Translation3d(x_m, 0.0, 0.0) *
                      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  return l;
}

TEST(LoopConsistency, KeepsTheLoopsOfTheBestSupportedAlignmentOnly) {
  std::vector<InterSessionLoop> loops;
  for (int k = 0; k < 6; ++k) loops.push_back(LoopImplying(10.0 + 0.05 * k, 0.1 * k));  // one alignment
  loops.push_back(LoopImplying(56.0, 0.0));    // a look-alike block 46 m on
  loops.push_back(LoopImplying(10.0, 180.0));  // the same place turned round
  EXPECT_EQ(SelectConsistentLoops(loops, MergeParams{}), 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_TRUE(loops[k].accepted) << k;
    EXPECT_EQ(loops[k].support, 6) << k;
  }
  EXPECT_FALSE(loops[6].accepted);
  EXPECT_FALSE(loops[7].accepted);
  EXPECT_NE(loops[6].reason.find("disagrees"), std::string::npos) << loops[6].reason;
}

TEST(LoopConsistency, TooFewAgreeingLoopsConnectNothing) {
  std::vector<InterSessionLoop> loops = {LoopImplying(10.0, 0.0), LoopImplying(10.1, 0.0), LoopImplying(40.0, 0.0)};
  EXPECT_EQ(SelectConsistentLoops(loops, MergeParams{}), 0);  // 2 < min_consistent_loops = 3
  for (const InterSessionLoop& l : loops) EXPECT_NE(l.reason.find("only 2 loops agree"), std::string::npos) << l.reason;
}

TEST(LoopConsistency, AnAlignmentWithoutAClearMarginOverItsRivalIsAmbiguous) {
  std::vector<InterSessionLoop> loops;
  for (int k = 0; k < 5; ++k) loops.push_back(LoopImplying(10.0 + 0.01 * k, 0.0));
  for (int k = 0; k < 4; ++k) loops.push_back(LoopImplying(56.0 + 0.01 * k, 0.0));  // 5 < 1.5 x 4
  EXPECT_EQ(SelectConsistentLoops(loops, MergeParams{}), 0);
  EXPECT_NE(loops[0].reason.find("ambiguous: 5 loops"), std::string::npos) << loops[0].reason;
  MergeParams lenient;
  lenient.ambiguity_ratio = 1.2;  // 5 >= 1.2 x 4
  EXPECT_EQ(SelectConsistentLoops(loops, lenient), 5);
}

TEST(MergeParams, DefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_TRUE(MergeParams{}.Validate().empty());
  MergeParams bad;
  bad.max_verifications_per_query = 0;
  bad.ambiguity_ratio = 0.5;
  const ValidationErrors e = bad.Validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("ambiguity_ratio"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("max_verifications_per_query"), std::string::npos) << e[1];
}

}  // namespace
}  // namespace pgff::merge
