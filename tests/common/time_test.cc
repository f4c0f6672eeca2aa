#include "pgff/common/time.h"

#include <gtest/gtest.h>

namespace pgff {
namespace {

TEST(TimeTest, ParsesTumStampsExactly) {
  EXPECT_EQ(ParseSecondsToNs("1305031102.175304"), TimeNs{1305031102175304000});
  EXPECT_EQ(ParseSecondsToNs("12"), TimeNs{12'000'000'000});
  EXPECT_EQ(ParseSecondsToNs("0.000000001"), TimeNs{1});
  EXPECT_EQ(ParseSecondsToNs("-0.5"), TimeNs{-500'000'000});
  EXPECT_EQ(ParseSecondsToNs(".25"), TimeNs{250'000'000});
}

TEST(TimeTest, RoundsTheTenthDecimal) {
  EXPECT_EQ(ParseSecondsToNs("1.0000000015"), TimeNs{1'000'000'002});
  EXPECT_EQ(ParseSecondsToNs("1.0000000014"), TimeNs{1'000'000'001});
}

TEST(TimeTest, AcceptsScientificNotation) { EXPECT_EQ(ParseSecondsToNs("1.5e3"), TimeNs{1'500'000'000'000}); }

TEST(TimeTest, RejectsGarbage) {
  EXPECT_FALSE(ParseSecondsToNs(""));
  EXPECT_FALSE(ParseSecondsToNs("abc"));
  EXPECT_FALSE(ParseSecondsToNs("1.2.3"));
  EXPECT_FALSE(ParseSecondsToNs("1.2x"));
  EXPECT_FALSE(ParseSecondsToNs("-"));
  EXPECT_FALSE(ParseSecondsToNs("nan"));
}

TEST(TimeTest, SecondsRoundTrip) {
  EXPECT_EQ(SecondsToNs(0.1), TimeNs{100'000'000});
  EXPECT_DOUBLE_EQ(NsToSeconds(2'500'000'000), 2.5);
}

}  // namespace
}  // namespace pgff
