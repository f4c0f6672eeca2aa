// The PointCloud2 layout check refuses, naming the message and the field, every layout that would make a
// read go out of bounds or mean nothing; and the time-unit detector's typed-field rule.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "logs/pointcloud2_scan.h"
#include "pgff/common/error.h"
#include "pointcloud2_builder.h"

namespace pgff::loaders {
namespace {

using msgs::PointFieldType;
using test::CloudBuilder;
using ::testing::HasSubstr;
using F = PointFieldType;

constexpr const char* kWhat = "log.bag: message 7 on /points";

msgs::PointCloud2 GoodCloud() {
  CloudBuilder b(
      {{"x", F::kFloat32, 0}, {"y", F::kFloat32, 4}, {"z", F::kFloat32, 8}, {"ring", F::kUint16, 12}}, 16);
  b.Point({1, 2, 3, 4}).Point({5, 6, 7, 8});
  return b.Build(1'000'000'000);
}

// The InputError message of decoding `cloud` after `damage`, or "" when it decodes.
std::string ErrorOf(const std::function<void(msgs::PointCloud2&)>& damage) {
  msgs::PointCloud2 cloud = GoodCloud();
  damage(cloud);
  try {
    ToScan(cloud, {}, kWhat);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PointCloud2LayoutTest, TheUndamagedCloudDecodes) {
  EXPECT_EQ(ErrorOf([](msgs::PointCloud2&) {}), "");
  EXPECT_EQ(ToScan(GoodCloud(), {}, kWhat).scan.Size(), 2u);
}

TEST(PointCloud2LayoutTest, AFieldEndingPastPointStepIsRefusedNamingIt) {
  const std::string e = ErrorOf([](msgs::PointCloud2& c) { c.fields[3].offset = 15; });
  EXPECT_THAT(e, HasSubstr(kWhat));
  EXPECT_THAT(e, HasSubstr("field 'ring': offset 15 + 1 x uint16 bytes ends at byte 17"));
  EXPECT_THAT(e, HasSubstr("point_step 16"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.fields[0].count = 5; }), HasSubstr("field 'x'"));
}

TEST(PointCloud2LayoutTest, BadDatatypeAndZeroCountAreRefused) {
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.fields[1].datatype = 9; }),
              HasSubstr("field 'y': datatype 9, expected 1..8"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.fields[1].datatype = 0; }), HasSubstr("datatype 0"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.fields[2].count = 0; }),
              HasSubstr("field 'z': count 0, expected >= 1"));
}

TEST(PointCloud2LayoutTest, RowsLongerThanRowStepOrDataAreRefused) {
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.row_step = 31; }),
              HasSubstr("point_step 16 x width 2 = 32 bytes, expected <= row_step 31"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.data.pop_back(); }),
              HasSubstr("row_step 32 x height 1 = 32 bytes, but data holds 31 (truncated message)"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.height = 0x80000000u; }), HasSubstr("truncated"));
  // 2^32 - 1 points of 16 bytes overflow 32 bits: the check is done in 64.
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.width = 0xFFFFFFFFu; }),
              HasSubstr("expected <= row_step"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.point_step = 0, c.fields.clear(); }),
              HasSubstr("point_step 0 for 2 x 1 points"));
}

TEST(PointCloud2LayoutTest, TrailingBytesAfterTheRowsAreIgnoredAndCounted) {
  msgs::PointCloud2 cloud = GoodCloud();
  cloud.data.resize(cloud.data.size() + 5, 0);
  const ScanConversion c = ToScan(cloud, {}, kWhat);
  EXPECT_EQ(c.scan.Size(), 2u);
  EXPECT_EQ(c.trailing_bytes, 5u);
}

TEST(PointCloud2LayoutTest, MissingOrIntegerCoordinatesAndAFloatRingAreRefused) {
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.fields[2].name = "height"; }),
              HasSubstr("has no field 'z', expected x, y, z"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) { c.fields[0].datatype = 4; }),
              HasSubstr("field 'x' is uint16, expected float32 or float64"));
  EXPECT_THAT(ErrorOf([](msgs::PointCloud2& c) {
                c.fields[3].datatype = 7;
                c.fields[3].offset = 12;
              }),
              HasSubstr("ring field 'ring' is float32, expected an integer type"));
}

TEST(PointCloud2LayoutTest, ANegativeRingIsRefusedNamingThePoint) {
  CloudBuilder b(
      {{"x", F::kFloat32, 0}, {"y", F::kFloat32, 4}, {"z", F::kFloat32, 8}, {"line", F::kInt8, 12}}, 13);
  b.Point({1, 2, 3, 4}).Point({1, 2, 3, -1});
  try {
    ToScan(b.Build(0), {}, kWhat);
    FAIL() << "a ring of -1 decoded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("point 1: line = -1, expected 0..65535"));
  }
}

TEST(PointCloud2LayoutTest, AnEmptyCloudIsAnEmptyScanAtTheHeaderStamp) {
  msgs::PointCloud2 cloud = GoodCloud();
  cloud.width = 0, cloud.row_step = 0, cloud.data.clear();
  const ScanConversion c = ToScan(cloud, {}, kWhat);
  EXPECT_TRUE(c.scan.Empty());
  EXPECT_EQ(c.scan.start_stamp_ns, 1'000'000'000);
}

TEST(PointTimeTest, ATypedFieldKeepsItsUnitUnlessTheValuesContradictIt) {
  const auto ns = DetectPointTimeConvention({0.0, 1.3e6}, "t", std::nullopt, TimeUnit::kNanoseconds);
  EXPECT_EQ(ns->unit, TimeUnit::kNanoseconds);
  EXPECT_TRUE(ns->expected);
  EXPECT_THAT(ns->Describe(), HasSubstr("nanoseconds (from the field type)"));
  // 0..100 "s" would be a 100 s sweep: the values win, ms.
  const auto ms = DetectPointTimeConvention({0.0, 100.0}, "time", std::nullopt, TimeUnit::kSeconds);
  EXPECT_EQ(ms->unit, TimeUnit::kMilliseconds);
  EXPECT_FALSE(ms->expected);
  // A UNIX time in ns with a packet's spread: the magnitude decides, not the spread (which says us).
  const auto abs_ns = DetectPointTimeConvention({1.7e18, 1.7e18 + 1e6}, "timestamp");
  EXPECT_EQ(abs_ns->unit, TimeUnit::kNanoseconds);
  EXPECT_TRUE(abs_ns->absolute);
  // The forced unit beats the expected one.
  EXPECT_EQ(DetectPointTimeConvention({0.0, 1.0}, "t", TimeUnit::kMilliseconds, TimeUnit::kNanoseconds)->unit,
            TimeUnit::kMilliseconds);
}

}  // namespace
}  // namespace pgff::loaders
