#include "pgff/graph/params.h"

#include <gtest/gtest.h>

namespace pgff {
namespace {

TEST(GraphParams, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_TRUE(KeyframeParams{}.Validate().empty());
  EXPECT_TRUE(PoseGraphParams{}.Validate().empty());
  PoseGraphParams p;
  p.loop_loss = "tukey";
  p.num_threads = 0;
  const ValidationErrors errors = p.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("loop_loss"), std::string::npos);
  EXPECT_NE(errors[1].find("num_threads"), std::string::npos);
}

}  // namespace
}  // namespace pgff
