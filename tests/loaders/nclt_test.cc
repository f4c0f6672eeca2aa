// NCLT reader on synthetic files: the unsigned 5 mm encoding, the z-down to z-up convention applied to
// points, IMU and ground truth, ground-truth interpolation, velodyne_hits.bin sweeps, bad input.
#include "pgff/loaders/nclt.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "loader_fixtures.h"
#include "pgff/common/error.h"
#include "pgff/lie/so3.h"
#include "pgff/loaders/open_sequence.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using test::MaxDiff;
using ::testing::HasSubstr;

std::uint16_t Raw(double metres) {
  return static_cast<std::uint16_t>(std::lround((metres + 100.0) / 0.005));
}

TEST(NcltTest, CoordinatesAreUnsignedWithFiveMillimetreSteps) {
  EXPECT_DOUBLE_EQ(NcltDecode(0), -100.0);
  EXPECT_DOUBLE_EQ(NcltDecode(20000), 0.0);
  EXPECT_NEAR(NcltDecode(40000), 100.0, 1e-12);  // raw > 32767: a signed reader would give -227.7 m
  EXPECT_NEAR(NcltDecode(65535), 227.675, 1e-9);
  EXPECT_EQ(NcltEncode(63.84), 32768);
  EXPECT_EQ(NcltEncode(-0.0024), 20000);
  EXPECT_THROW(NcltEncode(-100.01), InputError);
  EXPECT_THROW(NcltEncode(230.0), InputError);
}

TEST(NcltTest, ImuLidarExtrinsicIsTheFlippedPaperExtrinsic) {
  const Eigen::Isometry3d T = NcltImuLidar();
  // LiDAR 0.957 - 0.71 = 0.247 m above the IMU (z up after the flip), turned about +90.7 deg in yaw.
  EXPECT_NEAR(T.translation().z(), 0.247, 1e-12);
  EXPECT_NEAR(T.translation().x(), 0.112, 1e-12);
  EXPECT_NEAR(T.translation().y(), -0.176, 1e-12);
  EXPECT_NEAR(lie::RollPitchYawFromRotation(T.linear()).z() * 180 / M_PI, 90.703, 0.01);
  EXPECT_LT(MaxDiff(NcltToPgff(NcltToPgff(T)), T), 1e-15);  // F is its own inverse
}

// date folder: velodyne_sync with two sweeps 0.1 s apart, ms25.csv, groundtruth_<date>.csv with NaN rows.
std::filesystem::path MakeNclt(const std::string& name) {
  const auto dir = test::MakeTempDir(name) / "2012-01-08";
  const std::int64_t t0 = 1326000000000000;
  for (int k = 0; k < 2; ++k) {
    std::vector<char> bytes;
    test::AppendNcltHit(bytes, Raw(70.0), Raw(-2.0), Raw(1.5), 200, 31);  // x = +70 m: raw 34000 > 32767
    test::AppendNcltHit(bytes, Raw(-5.0), Raw(3.0), Raw(-0.5), 10, k);
    test::WriteBytes(dir / "velodyne_sync" / fmt::format("{}.bin", t0 + 100000 * k), bytes);
  }
  std::string imu;
  for (int i = 0; i <= 20; ++i)
    imu += fmt::format("{},0.1,0.2,0.3,0.5,-0.25,-9.81,0.01,0.02,0.03\n", t0 + 10000 * i);
  test::WriteText(dir / "ms25.csv", imu);
  std::string gt = fmt::format("{},nan,nan,nan,nan,nan,nan\n", t0 - 20000);
  for (int i = 0; i <= 4; ++i)
    gt += fmt::format("{},{},{},0.5,0,0,{}\n", t0 + 50000 * i, 1.0 * i, -2.0 * i, 0.2 * i);
  test::WriteText(dir.parent_path() / "ground_truth" / "groundtruth_2012-01-08.csv", gt);
  return dir;
}

TEST(NcltTest, SyncScansImuAndGroundTruthComeOutZUpInTheLidarAndImuFrames) {
  const auto dir = MakeNclt("nclt_sync");
  EXPECT_EQ(DetectFormat(dir), "nclt");
  auto source = OpenSequence(dir);
  const SequenceInfo& info = source->Info();
  EXPECT_EQ(info.num_frames, 2u);
  EXPECT_TRUE(info.has_imu);
  EXPECT_TRUE(info.has_ground_truth);
  EXPECT_FALSE(info.has_point_time);
  EXPECT_LT(MaxDiff(info.T_imu_lidar, NcltImuLidar()), 1e-15);
  const auto f0 = source->Next();
  ASSERT_TRUE(f0);
  ASSERT_EQ(f0->scan.Size(), 2u);
  EXPECT_NEAR(f0->scan.points_lidar[0].x(), 70.0, 1e-4);
  EXPECT_NEAR(f0->scan.points_lidar[0].y(), 2.0, 1e-4);  // y and z flipped: (x, -y, -z)
  EXPECT_NEAR(f0->scan.points_lidar[0].z(), -1.5, 1e-4);
  EXPECT_EQ(f0->scan.ring[0], 31);
  EXPECT_FLOAT_EQ(f0->scan.intensity[0], 200.f);
  EXPECT_EQ(f0->scan.start_stamp_ns, 1326000000000000LL * 1000);
  EXPECT_NEAR(f0->scan.duration_s, 0.1, 1e-12);
  // IMU at 100 Hz from the sweep start: (.., start + 0.1 s] holds 11 samples; accel and rates flipped.
  ASSERT_EQ(f0->imu.size(), 11u);
  EXPECT_TRUE(f0->imu[0].accel_mps2.isApprox(Eigen::Vector3d(0.5, 0.25, 9.81)));
  EXPECT_TRUE(f0->imu[0].gyro_rad_s.isApprox(Eigen::Vector3d(0.01, -0.02, -0.03)));
  // Ground truth at the sweep end (t0 + 0.1 s = GT row 2 exactly), as F T_world_body T_body_ms25 F.
  const Eigen::Isometry3d body = SscToIsometry(2.0, -4.0, 0.5, 0, 0, 0.4);
  ASSERT_TRUE(f0->T_world_body_gt);
  EXPECT_LT(MaxDiff(*f0->T_world_body_gt, NcltToPgff(body * NcltBodyMs25())), 1e-12);
  const auto f1 = source->Next();
  ASSERT_TRUE(f1);
  EXPECT_EQ(f1->imu.size(), 10u);
  EXPECT_FALSE(source->Next());
  EXPECT_THAT(source->Info().warnings,
              ::testing::Contains(HasSubstr("1 ground-truth rows with NaN skipped")));
}

TEST(NcltTest, GroundTruthIsInterpolatedLinearlyAndBySlerpBetweenRows) {
  const auto dir = MakeNclt("nclt_interp");
  // Sweeps 62.5 ms apart (the sweep lasts the median spacing): sweep 0 ends at 0.0625 s, a quarter of the
  // way from the GT row at 0.05 s to the one at 0.1 s; sweep 1 ends at 0.125 s, half-way from 0.1 to 0.15 s.
  std::filesystem::rename(dir / "velodyne_sync" / "1326000000100000.bin",
                          dir / "velodyne_sync" / "1326000000062500.bin");
  auto source = OpenSequence(dir);
  const auto f0 = source->Next(), f1 = source->Next();
  ASSERT_TRUE(f0 && f0->T_world_body_gt && f1 && f1->T_world_body_gt);
  EXPECT_EQ(f1->scan.EndStampNs(), (1326000000000000LL + 125000) * 1000);
  const Eigen::Isometry3d quarter = SscToIsometry(1.25, -2.5, 0.5, 0, 0, 0.25);
  const Eigen::Isometry3d half = SscToIsometry(2.5, -5.0, 0.5, 0, 0, 0.5);
  EXPECT_LT(MaxDiff(*f0->T_world_body_gt, NcltToPgff(quarter * NcltBodyMs25())), 1e-9);
  EXPECT_LT(MaxDiff(*f1->T_world_body_gt, NcltToPgff(half * NcltBodyMs25())), 1e-9);
}

TEST(NcltTest, HitsStreamIsCutIntoSweepsWhereTheAzimuthWraps) {
  const auto dir = test::MakeTempDir("nclt_hits") / "2012-01-08";
  std::vector<char> bytes;
  const auto packet = [&bytes](std::uint64_t utime, double azimuth) {
    const std::uint16_t header[4] = {44444, 44444, 44444, 44444};
    const std::uint32_t hits = 2;
    const std::uint32_t padding = 0;
    const char* h = reinterpret_cast<const char*>(header);
    bytes.insert(bytes.end(), h, h + 8);
    bytes.insert(bytes.end(), reinterpret_cast<const char*>(&hits), reinterpret_cast<const char*>(&hits) + 4);
    bytes.insert(bytes.end(), reinterpret_cast<const char*>(&utime),
                 reinterpret_cast<const char*>(&utime) + 8);
    bytes.insert(bytes.end(), reinterpret_cast<const char*>(&padding),
                 reinterpret_cast<const char*>(&padding) + 4);
    for (int i = 0; i < 2; ++i) {
      test::AppendNcltHit(bytes, Raw(10 * std::cos(azimuth)), Raw(10 * std::sin(azimuth)), Raw(0.1 * i), 7,
                          i);
    }
  };
  // Azimuth decreasing (clockwise) across +-pi twice: 3 packets, wrap, 6 packets, wrap, 1 packet.
  const double az[] = {-2.0, -2.5, -3.0, 3.0, 2.0, 1.0, 0.0, -1.0, -3.1, 3.1};
  for (int i = 0; i < 10; ++i) packet(1'000'000 + 500 * i, az[i]);
  test::WriteBytes(dir / "velodyne_hits.bin", bytes);
  EXPECT_EQ(DetectFormat(dir), "nclt");
  auto source = OpenSequence(dir, "nclt-hits");
  EXPECT_TRUE(source->Info().has_point_time);
  EXPECT_FALSE(source->Info().num_frames);
  const auto f0 = source->Next(), f1 = source->Next(), f2 = source->Next();
  ASSERT_TRUE(f0 && f1 && f2);
  EXPECT_FALSE(source->Next());
  EXPECT_EQ(f0->scan.Size(), 6u);
  EXPECT_EQ(f1->scan.Size(), 12u);
  EXPECT_EQ(f2->scan.Size(), 2u);
  EXPECT_EQ(f1->scan.start_stamp_ns, (1'000'000 + 1500) * 1000LL);
  EXPECT_NEAR(f1->scan.duration_s, 0.0025, 1e-12);
  EXPECT_FLOAT_EQ(f1->scan.time_offset_s[2], 0.0005f);                    // second packet of the sweep
  EXPECT_NEAR(f1->scan.points_lidar[0].y(), -10 * std::sin(3.0), 0.005);  // flipped
}

// Found by fuzz/nclt_fuzzer.cc: a 168-byte hits file whose first packet claims 1.5e9 hits made the reader
// allocate 12 GB before noticing the file is short; the count is now checked against the bytes left.
TEST(NcltTest, HitsCountBeyondTheFileIsAnInputErrorBeforeAllocating) {
  const std::vector<char> bytes = {
      -100, -83, -100, -83, -100, -83, -100, -83, 4, 0, 0, 91, 0, 20, -102, 108,
      -107, -74, 4, 0, 0, 0, 0, 0, 32, 78, 32, 78, 32, 78, 50, 0,
      -124, 78, 32, 78, 42, 78, 50, 1, -24, 78, 32, 78, 52, 78, 50, 2,
      76, 79, 32, 78, 62, 78, 50, 3, -100, -83, -100, -83, -100, -83, -100, -83,
      4, 0, 0, 0, -4, 94, -102, 108, -107, -74, 4, 0, 0, 0, 0, 0,
      32, 78, 32, 78, 32, 78, 50, 0, -124, 78, 32, 78, 42, 78, 50, 1,
      -24, 78, 32, 78, 52, 78, 50, 2, 76, 79, 32, 78, 62, 78, 50, 3,
      -100, -83, -100, -83, -100, -83, -100, -83, 4, 0, 0, 0, -28, 98, -102, 108,
      -107, -74, 4, 0, 0, 0, 0, 0, 32, 78, 32, 78, 32, 78, 50, 0,
      -124, 78, 32, 78, 42, 78, 50, 1, -24, 78, 32, 78, 52, 78, 50, 2,
      76, 79, 32, 78, 62, 78, 50, 3,
  };
  const auto path = test::MakeTempDir("nclt_huge_count") / "velodyne_hits.bin";
  test::WriteBytes(path, bytes);
  NcltHitsReader reader(path);
  NcltHitsPacket packet;
  EXPECT_THAT([&] { reader.Next(packet); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("packet 0 at byte 0: truncated: 1526726660 hits")));
}

TEST(NcltTest, BadHitsMagicAndTruncatedSyncFilesAreNamed) {
  const auto dir = test::MakeTempDir("nclt_bad") / "2012-01-08";
  test::WriteBytes(dir / "velodyne_hits.bin", std::vector<char>(24, 1));
  EXPECT_THAT([&] { OpenSequence(dir, "nclt-hits")->Next(); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("velodyne_hits.bin: packet 0 at byte 0: expected the magic")));
  std::vector<char> hit;
  test::AppendNcltHit(hit, 1, 2, 3, 4, 5);
  hit.pop_back();
  test::WriteBytes(dir / "velodyne_sync" / "1326000000000000.bin", hit);
  EXPECT_THAT(
      [&] { OpenSequence(dir)->Next(); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("7 bytes is not a multiple of the 8-byte record")));
}

TEST(NcltTest, ImuCsvWithBadColumnsNamesTheLineAndKeepsEarlierFrames) {
  const auto dir = MakeNclt("nclt_badimu");
  std::string imu;
  for (int i = 0; i <= 20; ++i)
    imu += fmt::format("{},0,0,0,0,0,-9.81,0,0,0\n", 1326000000000000 + 10000 * i);
  imu += "1326000000210000,0,0,0,0,0,-9.81,0,0\n";
  test::WriteText(dir / "ms25.csv", imu);
  auto source = OpenSequence(dir);
  EXPECT_TRUE(source->Next());
  EXPECT_TRUE(source->Next());  // the bad row comes after the last sweep's end
  test::WriteText(dir / "ms25.csv",
                  "1326000000000000,0,0,0,0,0,-9.81,0,0,0\n1326000000050000,0,0,0,x,0,-9.81,0,0,0\n");
  auto again = OpenSequence(dir);
  EXPECT_THAT(
      [&] {
        again->Next();
        again->Next();
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("ms25.csv:2: column 'accel_x': expected a finite number")));
}

}  // namespace
}  // namespace pgff::loaders
