// PointCloud2 -> Scan on hand-built clouds in the layouts of the common drivers: coordinates, attributes
// and per-point time decoded to exact values, the time unit and origin detected, the header stamp placed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "logs/pointcloud2_scan.h"
#include "msgs/ros1_serialization.h"
#include "pgff/common/error.h"
#include "pointcloud2_builder.h"

namespace pgff::loaders {
namespace {

using msgs::PointFieldType;
using test::CloudBuilder;
using ::testing::HasSubstr;
using F = PointFieldType;

constexpr TimeNs kStamp = 1'700'000'000'000'000'000;  // 2023-11-14, exact in double
constexpr const char* kWhat = "log.bag: message 7 on /points";
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

CloudBuilder VelodyneLayout(bool big_endian = false) {
  return CloudBuilder({{"x", F::kFloat32, 0},
                       {"y", F::kFloat32, 4},
                       {"z", F::kFloat32, 8},
                       {"intensity", F::kFloat32, 12},
                       {"ring", F::kUint16, 16},
                       {"time", F::kFloat32, 18}},
                      22, big_endian);
}

ScanConversion Decode(const msgs::PointCloud2& cloud, PointCloud2Options options = {}) {
  return ToScan(cloud, options, kWhat);
}

TEST(PointCloud2Test, VelodyneFloatTimeIsSecondsFromAHeaderAtTheSweepStart) {
  CloudBuilder b = VelodyneLayout();
  b.Point({1.5, -2.25, 0.125, 17, 3, 0.0}).Point({4, 5, 6, 255, 15, 0.05}).Point({-7, 8, -9, 0, 0, 0.0995});
  const ScanConversion c = Decode(b.Build(kStamp));
  ASSERT_EQ(c.scan.Size(), 3u);
  EXPECT_EQ(c.scan.points_lidar[0], Eigen::Vector3f(1.5f, -2.25f, 0.125f));
  EXPECT_EQ(c.scan.points_lidar[2], Eigen::Vector3f(-7, 8, -9));
  EXPECT_EQ(c.scan.intensity, (std::vector<float>{17, 255, 0}));
  EXPECT_EQ(c.scan.ring, (std::vector<std::uint16_t>{3, 15, 0}));
  EXPECT_EQ(c.scan.start_stamp_ns, kStamp);
  EXPECT_NEAR(c.scan.duration_s, 0.0995, 1e-7);
  EXPECT_NEAR(c.scan.time_offset_s[1], 0.05, 1e-7);
  ASSERT_TRUE(c.time_convention);
  EXPECT_EQ(c.time_convention->unit, TimeUnit::kSeconds);
  EXPECT_FALSE(c.time_convention->absolute);
  EXPECT_THAT(c.time_note, HasSubstr("header stamp = sweep start"));
}

TEST(PointCloud2Test, Float64CoordinatesDecode) {
  CloudBuilder b({{"x", F::kFloat64, 0}, {"y", F::kFloat64, 8}, {"z", F::kFloat64, 16}}, 24);
  b.Point({1.25, -1000.5, 3.0625});
  const ScanConversion c = Decode(b.Build(kStamp));
  ASSERT_EQ(c.scan.Size(), 1u);
  EXPECT_EQ(c.scan.points_lidar[0], Eigen::Vector3f(1.25f, -1000.5f, 3.0625f));
  EXPECT_FALSE(c.scan.HasTime());
  EXPECT_FALSE(c.scan.HasIntensity());
  EXPECT_EQ(c.scan.start_stamp_ns, kStamp);
  EXPECT_EQ(c.scan.duration_s, 0.0);
  EXPECT_THAT(c.time_note, HasSubstr("no per-point time: header stamp taken as the sweep start"));
}

// ouster_ros: x y z, 4 bytes padding, intensity, t (uint32 ns), reflectivity, ring, padding to 48 bytes.
CloudBuilder OusterLayout() {
  return CloudBuilder({{"x", F::kFloat32, 0},
                       {"y", F::kFloat32, 4},
                       {"z", F::kFloat32, 8},
                       {"intensity", F::kFloat32, 16},
                       {"t", F::kUint32, 20},
                       {"reflectivity", F::kUint16, 24},
                       {"ring", F::kUint16, 26}},
                      48);
}

TEST(PointCloud2Test, OusterTIsNanosecondsAndPaddingIsSkipped) {
  CloudBuilder b = OusterLayout();
  b.Point({1, 0, 0, 80, 0, 9, 63})
      .Point({0, 1, 0, 90, 49'951'000, 9, 0})
      .Point({0, 0, 1, 7, 99'902'000, 9, 31});
  const ScanConversion c = Decode(b.Build(kStamp));
  ASSERT_EQ(c.scan.Size(), 3u);
  EXPECT_EQ(c.scan.intensity, (std::vector<float>{80, 90, 7}));  // "intensity" wins over "reflectivity"
  EXPECT_EQ(c.scan.ring, (std::vector<std::uint16_t>{63, 0, 31}));
  EXPECT_EQ(c.time_convention->unit, TimeUnit::kNanoseconds);
  EXPECT_TRUE(c.time_convention->expected);
  EXPECT_NEAR(c.scan.time_offset_s[1], 0.049951, 4e-9);  // float32 at 0.05 s
  EXPECT_DOUBLE_EQ(c.scan.duration_s, 0.099902);
}

// A cloud of one packet spans ~1.3 ms: 1.3e6 would read as us by its spread (1.3 s, a plausible sweep);
// the uint32 type of ouster_ros's "t" keeps it ns.
TEST(PointCloud2Test, PacketCloudTKeepsNanosecondsWhereTheSpreadSuggestsMicroseconds) {
  CloudBuilder b = OusterLayout();
  b.Point({1, 0, 0, 1, 0, 0, 0}).Point({1, 1, 0, 1, 1'300'000, 0, 0});
  const ScanConversion c = Decode(b.Build(kStamp));
  EXPECT_EQ(c.time_convention->unit, TimeUnit::kNanoseconds);
  EXPECT_DOUBLE_EQ(c.scan.duration_s, 0.0013);
  EXPECT_EQ(DetectPointTimeConvention({0.0, 1.3e6}, "t")->unit, TimeUnit::kMicroseconds);
}

// A full turn whose times span one packet: the times restart per packet and are no sweep offsets.
TEST(PointCloud2Test, TimesSpanningAPacketOverAFullTurnAreIgnoredUnlessNamed) {
  CloudBuilder b = OusterLayout();
  for (int deg = 0; deg < 360; ++deg) {
    const double a = (deg + 0.5) * std::numbers::pi / 180.0;  // bin centres
    b.Point({std::cos(a), std::sin(a), 0, 1, (deg % 24) * 55'296.0, 0, 0});
  }
  const ScanConversion ignored = Decode(b.Build(kStamp));
  EXPECT_FALSE(ignored.scan.HasTime());
  EXPECT_EQ(ignored.scan.start_stamp_ns, kStamp);
  EXPECT_THAT(ignored.time_note, HasSubstr("field 't' spans 1.272 ms while the points cover 100% of a turn"));
  PointCloud2Options named;
  named.time_field = "t";
  EXPECT_DOUBLE_EQ(Decode(b.Build(kStamp), named).scan.duration_s, 23 * 55'296e-9);
}

TEST(PointCloud2Test, HesaiFloat64TimestampIsAbsoluteSecondsAndTheHeaderTheSweepEnd) {
  CloudBuilder b({{"x", F::kFloat32, 0},
                  {"y", F::kFloat32, 4},
                  {"z", F::kFloat32, 8},
                  {"timestamp", F::kFloat64, 16},
                  {"ring", F::kUint16, 24}},
                 32);
  b.Point({1, 2, 3, 1'700'000'000.0, 5}).Point({3, 2, 1, 1'700'000'000.1, 6});
  const ScanConversion c = Decode(b.Build(kStamp + 100'000'000));
  EXPECT_TRUE(c.time_convention->absolute);
  EXPECT_EQ(c.time_convention->unit, TimeUnit::kSeconds);
  EXPECT_EQ(c.scan.start_stamp_ns, kStamp);
  EXPECT_NEAR(c.scan.duration_s, 0.1, 1e-6);  // float64 s near 1.7e9 resolves 0.24 us
  EXPECT_THAT(c.time_note, HasSubstr("header stamp = sweep end"));
}

TEST(PointCloud2Test, LivoxFloat64TimestampInNanosecondsIsAbsoluteNanoseconds) {
  CloudBuilder b(
      {{"x", F::kFloat32, 0}, {"y", F::kFloat32, 4}, {"z", F::kFloat32, 8}, {"timestamp", F::kFloat64, 12}},
      20);
  b.Point({1, 2, 3, 1.7e18 + 2048}).Point({3, 2, 1, 1.7e18 + 2048 + 4'000'256});
  const ScanConversion c = Decode(b.Build(kStamp));
  EXPECT_EQ(c.time_convention->unit, TimeUnit::kNanoseconds);
  EXPECT_TRUE(c.time_convention->absolute);
  EXPECT_FALSE(c.time_convention->expected);  // float implies s; 1.7e18 s is no UNIX time
  EXPECT_EQ(c.scan.start_stamp_ns, kStamp + 2048);
  EXPECT_DOUBLE_EQ(c.scan.duration_s, 0.004000256);
  EXPECT_THAT(c.time_note, HasSubstr("header stamp = sweep start"));
}

TEST(PointCloud2Test, LivoxOffsetTimeAndNebulaTimeStampAreNanosecondsFromTheHeader) {
  for (const char* name : {"offset_time", "time_stamp"}) {
    CloudBuilder b(
        {{"x", F::kFloat32, 0}, {"y", F::kFloat32, 4}, {"z", F::kFloat32, 8}, {name, F::kUint32, 12}}, 16);
    b.Point({1, 2, 3, 5'000'000}).Point({3, 2, 1, 105'000'000});
    const ScanConversion c = Decode(b.Build(kStamp));
    EXPECT_EQ(c.time_convention->field, name);
    EXPECT_EQ(c.time_convention->unit, TimeUnit::kNanoseconds) << name;
    EXPECT_EQ(c.scan.start_stamp_ns, kStamp + 5'000'000) << name;
    EXPECT_DOUBLE_EQ(c.scan.duration_s, 0.1) << name;
    EXPECT_THAT(c.time_note, HasSubstr("header stamp 5.000 ms before the first point")) << name;
  }
}

TEST(PointCloud2Test, OptionsOverrideTheTimeFieldAndUnit) {
  CloudBuilder b({{"x", F::kFloat32, 0},
                  {"y", F::kFloat32, 4},
                  {"z", F::kFloat32, 8},
                  {"time", F::kFloat32, 12},
                  {"stamp_us", F::kUint32, 16}},
                 20);
  b.Point({1, 2, 3, 0, 0}).Point({3, 2, 1, 0, 250});
  PointCloud2Options options;
  options.time_field = "stamp_us";
  options.time_unit = TimeUnit::kMicroseconds;
  const ScanConversion c = Decode(b.Build(kStamp), options);
  EXPECT_TRUE(c.time_convention->forced);
  EXPECT_DOUBLE_EQ(c.scan.duration_s, 250e-6);
  options.time_field = "absent";
  EXPECT_THROW(
      {
        try {
          Decode(b.Build(kStamp), options);
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("no time field 'absent'"));
          EXPECT_THAT(e.what(), HasSubstr("x y z time stamp_us"));
          throw;
        }
      },
      InputError);
}

TEST(PointCloud2Test, BigEndianCloudDecodesToTheSameValues) {
  for (const bool big_endian : {false, true}) {
    CloudBuilder b = VelodyneLayout(big_endian);
    b.Point({1.5, -2.25, 0.125, 17, 258, 0.0}).Point({4, 5, 6, 255, 1, 0.0625});
    const ScanConversion c = Decode(b.Build(kStamp));
    ASSERT_EQ(c.scan.Size(), 2u);
    EXPECT_EQ(c.scan.points_lidar[0], Eigen::Vector3f(1.5f, -2.25f, 0.125f)) << big_endian;
    EXPECT_EQ(c.scan.ring, (std::vector<std::uint16_t>{258, 1}))
        << big_endian;  // 258 = 0x0102: order matters
    EXPECT_EQ(c.scan.time_offset_s[1], 0.0625f) << big_endian;
  }
}

TEST(PointCloud2Test, OrganisedCloudDropsAndCountsNanAndOriginPointsAcrossRowPadding) {
  CloudBuilder b = VelodyneLayout();
  b.Point({1, 0, 0, 1, 0, 0.00}).Point({kNan, kNan, kNan, 2, 1, 0.01}).Point({0, 0, 0, 3, 2, 0.02});
  b.Point({2, 0, 0, 4, 0, 0.03}).Point({INFINITY, 1, 1, 5, 1, 0.04}).Point({3, 0, 0, 6, 2, 0.05});
  const ScanConversion c = Decode(b.Build(kStamp, /*height=*/2, /*row_padding=*/6));
  ASSERT_EQ(c.scan.Size(), 3u);
  EXPECT_EQ(c.dropped_non_finite, 2u);
  EXPECT_EQ(c.dropped_origin, 1u);
  EXPECT_EQ(c.scan.intensity, (std::vector<float>{1, 4, 6}));
  EXPECT_EQ(c.scan.ring, (std::vector<std::uint16_t>{0, 0, 2}));
  EXPECT_NEAR(c.scan.time_offset_s[2], 0.05, 1e-7);
  PointCloud2Options keep_origin;
  keep_origin.drop_origin_points = false;
  EXPECT_EQ(Decode(b.Build(kStamp, 2, 6), keep_origin).scan.Size(), 4u);
}

TEST(PointCloud2Test, FromScanToScanRoundTripsTheVelodyneLayout) {
  Scan s;
  s.start_stamp_ns = kStamp + 123'456'789;
  for (int i = 0; i < 100; ++i) {
    s.points_lidar.emplace_back(0.1f * i + 1, -0.2f * i, 0.01f * i);
    s.intensity.push_back(static_cast<float>(i % 7));
    s.ring.push_back(static_cast<std::uint16_t>(i % 16));
    s.time_offset_s.push_back(0.001f * i);
  }
  s.duration_s = s.time_offset_s.back();
  for (const TimeNs header : {s.start_stamp_ns, s.start_stamp_ns + 200'000'000}) {
    const msgs::PointCloud2 cloud = FromScan(s, header, "velodyne");
    EXPECT_EQ(cloud.point_step, 22u);
    EXPECT_EQ(cloud.fields[5].name, "time");
    EXPECT_EQ(cloud.fields[5].offset, 18u);
    const ScanConversion back = Decode(cloud);
    EXPECT_NEAR(static_cast<double>(back.scan.start_stamp_ns - s.start_stamp_ns), 0.0, 10.0);
    EXPECT_NEAR(back.scan.duration_s, s.duration_s, 1e-7);
    EXPECT_EQ(back.scan.points_lidar, s.points_lidar);
    EXPECT_EQ(back.scan.intensity, s.intensity);
    EXPECT_EQ(back.scan.ring, s.ring);
    for (std::size_t i = 0; i < s.Size(); ++i)
      EXPECT_NEAR(back.scan.time_offset_s[i], s.time_offset_s[i], 1e-7);
  }
  EXPECT_THAT(Decode(FromScan(s, s.start_stamp_ns + 200'000'000, "v")).time_note,
              HasSubstr("header stamp 101.000 ms after the last point"));
}

// Found by fuzz/ros1_msgs_fuzzer.cc (and the CDR and MCAP harnesses): a ROS 1 PointCloud2 whose float32
// "time" values are far beyond any sweep; their nanosecond conversion overflowed int64 (UBSan: signed
// overflow in Scan::EndStampNs) and gave a negative sweep start instead of an error.
TEST(PointCloud2Test, PointTimesBeyondAnyStampAreAnInputErrorNamingTheField) {
  const std::vector<std::uint8_t> message = {
      0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x05, 0x00, 0x00, 0x00,
      0x6c, 0x69, 0x64, 0x61, 0x72, 0x01, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00, 0x00, 0x06, 0x00, 0x00,
      0x00, 0x01, 0x00, 0x00, 0x00, 0x78, 0x00, 0x00, 0x00, 0x00, 0x07, 0x01, 0x00, 0x00, 0x00, 0x01,
      0x00, 0x00, 0x00, 0x79, 0x04, 0x00, 0x00, 0x00, 0x07, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00,
      0x00, 0x7a, 0x08, 0x00, 0x00, 0x00, 0x07, 0x01, 0x00, 0x00, 0x00, 0x09, 0x00, 0x00, 0x00, 0x69,
      0x6e, 0x74, 0x65, 0x6e, 0x73, 0x69, 0x74, 0x79, 0x0c, 0x00, 0x00, 0x00, 0x07, 0x01, 0x00, 0x00,
      0x00, 0x04, 0x00, 0x00, 0x00, 0x72, 0x69, 0x6e, 0x67, 0x10, 0x00, 0x00, 0x00, 0x04, 0x01, 0x00,
      0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x74, 0x69, 0x6d, 0x65, 0x12, 0x00, 0x00, 0x00, 0x07, 0x01,
      0x00, 0x00, 0x00, 0x00, 0x16, 0x00, 0x00, 0x00, 0xb0, 0x00, 0x00, 0x00, 0xb0, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x80, 0xbf, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00,
      0x80, 0xbe, 0x00, 0x00, 0x20, 0x41, 0x20, 0x41, 0x01, 0x00, 0xa4, 0x70, 0x7d, 0xbf, 0x74, 0x69,
      0x6d, 0x65, 0x12, 0x00, 0x00, 0x00, 0x07, 0x01, 0x00, 0x00, 0x00, 0x00, 0x16, 0x00, 0x00, 0x00,
      0xb0, 0x00, 0x00, 0x00, 0xb0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0xf0, 0x41, 0x03, 0x00, 0xec, 0x51, 0x78, 0xbf, 0x00, 0x00, 0xa0, 0x40, 0x00, 0x00,
      0x00, 0x40, 0x00, 0x00, 0x80, 0xbf, 0x00, 0x00, 0x20, 0x42, 0x00, 0x00, 0x8f, 0xc2, 0x75, 0xbf,
      0x00, 0x00, 0xc0, 0x40, 0x00, 0x00, 0x20, 0x40, 0x00, 0x00, 0xa0, 0xbf, 0x00, 0x00, 0x48, 0x42,
      0x01, 0x00, 0x33, 0x33, 0x73, 0xbf, 0x00, 0x00, 0xe0, 0x40, 0x00, 0x00, 0x40, 0x40, 0x00, 0x00,
      0xc0, 0xbf, 0x00, 0x00, 0x70, 0x42, 0x02, 0x00, 0xd7, 0xa3, 0x70, 0xbf, 0x00, 0x00, 0x00, 0x41,
      0x00, 0x00, 0x60, 0x40, 0x00, 0x00, 0xe0, 0xbf, 0x00, 0x00, 0x8c, 0x42, 0x03, 0x00, 0x7b, 0xbf,
      0x01,
  };
  const msgs::PointCloud2 cloud = msgs::ros1::DecodePointCloud2(message, "fuzz message");
  try {
    ToScan(cloud, PointCloud2Options{}, "fuzz message");
    ADD_FAILURE() << "point times out of range were accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fuzz message: field 'time'"));
  }
}

}  // namespace
}  // namespace pgff::loaders
