#include "pgff/common/scan.h"

#include <gtest/gtest.h>

namespace pgff {
namespace {

Scan MakeScan(int n) {
  Scan scan;
  for (int i = 0; i < n; ++i) {
    scan.points_lidar.emplace_back(static_cast<float>(i), 0.f, 0.f);
    scan.time_offset_s.push_back(0.01f * static_cast<float>(i));
    scan.intensity.push_back(static_cast<float>(10 * i));
  }
  return scan;
}

TEST(ScanTest, FilterKeepsAttributesAligned) {
  Scan scan = MakeScan(5);
  scan.Filter({true, false, true, false, true});
  ASSERT_EQ(scan.Size(), 3u);
  EXPECT_FLOAT_EQ(scan.points_lidar[1].x(), 2.f);
  EXPECT_FLOAT_EQ(scan.time_offset_s[2], 0.04f);
  EXPECT_FLOAT_EQ(scan.intensity[1], 20.f);
  EXPECT_FALSE(scan.HasRing());
  EXPECT_EQ(scan.CheckConsistent(), "");
}

TEST(ScanTest, ConsistencyNamesTheMismatchedAttribute) {
  Scan scan = MakeScan(4);
  scan.intensity.pop_back();
  EXPECT_EQ(scan.CheckConsistent(), "intensity has 3 entries for 4 points");
}

TEST(ScanTest, EndStampAddsDuration) {
  Scan scan;
  scan.start_stamp_ns = 1'000;
  scan.duration_s = 0.1;
  EXPECT_EQ(scan.EndStampNs(), 100'001'000);
}

}  // namespace
}  // namespace pgff
