#include "pgff/graph/params.h"

#include <gtest/gtest.h>

namespace pgff {
namespace {

TEST(GraphParams, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_TRUE(KeyframeParams{}.Validate().empty());
  EXPECT_TRUE(PoseGraphParams{}.Validate().empty());
  PoseGraphParams p;
  p.loop_loss = static_cast<LoopLoss>(7);  // only a cast can leave the table
  p.num_threads = 0;
  const ValidationErrors errors = p.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "loop_loss: must be one of cauchy|huber|none (got 7)");
  EXPECT_NE(errors[1].find("num_threads"), std::string::npos);
}

}  // namespace
}  // namespace pgff
