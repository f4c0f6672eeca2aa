// KITTI raw reader on a synthetic drive (real KITTI raw is not in the shared data): date stamps, OXTS
// packets to IMU samples and the devkit's Mercator ground truth, sweep times, the extrinsic.
#include "pgff/loaders/kitti_raw.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "loader_fixtures.h"
#include "pgff/common/error.h"
#include "pgff/loaders/open_sequence.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using ::testing::HasSubstr;

TEST(KittiRawTest, ParsesDateStampsExactlyToNanoseconds) {
  // 2011-09-26 00:00:00 UTC = 1316995200 s since the epoch.
  EXPECT_EQ(ParseKittiRawStamp("2011-09-26 13:02:25.964389445"),
            (1316995200LL + 13 * 3600 + 2 * 60 + 25) * kNsPerSecond + 964389445);
  EXPECT_EQ(ParseKittiRawStamp("1970-01-01 00:00:00"), 0);
  EXPECT_EQ(ParseKittiRawStamp("2000-03-01 00:00:01.5"), 951868801LL * kNsPerSecond + 500'000'000);
  EXPECT_FALSE(ParseKittiRawStamp("2011-09-26T13:02:25.9"));
  EXPECT_FALSE(ParseKittiRawStamp("2011-13-26 13:02:25.9"));
  EXPECT_FALSE(ParseKittiRawStamp("2011-09-26 13:02:25.1234567890"));
}

TEST(KittiRawTest, MercatorPoseFollowsTheDevkit) {
  OxtsPacket p;
  p.lat_deg = 49.0;
  p.lon_deg = 8.4;
  p.alt_m = 110.0;
  p.yaw_rad = 0.3;
  const double scale = MercatorScale(49.0);
  const Eigen::Isometry3d T = OxtsPoseMercator(p, scale);
  EXPECT_NEAR(T.translation().x(), std::cos(49.0 * M_PI / 180) * 8.4 * M_PI * 6378137.0 / 180, 1e-6);
  EXPECT_NEAR(T.translation().y(),
              std::cos(49.0 * M_PI / 180) * 6378137.0 * std::log(std::tan(139.0 * M_PI / 360)), 1e-6);
  EXPECT_DOUBLE_EQ(T.translation().z(), 110.0);
  EXPECT_LT((T.linear() - Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-15);
  // One metre north is about one metre of Mercator y at the reference latitude.
  OxtsPacket north = p;
  north.lat_deg += 1.0 / 111'194.9;
  EXPECT_NEAR((OxtsPoseMercator(north, scale).translation() - T.translation()).norm(), 1.0, 0.01);
}

std::string OxtsLine(double lat, double lon, double yaw, double ax, double wz) {
  std::vector<double> v(kOxtsFields, 0.0);
  v[0] = lat, v[1] = lon, v[2] = 100.0, v[5] = yaw;
  v[11] = ax, v[13] = 9.81, v[14] = 2 * ax, v[16] = 9.8, v[19] = wz, v[22] = 2 * wz;
  std::string out;
  for (double x : v) out += fmt::format("{}{:.12g}", out.empty() ? "" : " ", x);
  return out + "\n";
}

// date/drive_sync with 3 sweeps and 4 OXTS packets, and calib_imu_to_velo.txt in date/.
std::filesystem::path MakeDrive(const std::string& name) {
  const auto date = test::MakeTempDir(name) / "2011_09_26";
  const auto drive = date / "2011_09_26_drive_0001_sync";
  const std::string day = "2011-09-26 13:02:";
  std::string start, end, stamps, oxts_stamps;
  for (int k = 0; k < 3; ++k) {
    test::WriteKittiScan(drive / "velodyne_points" / "data" / fmt::format("{:010d}.bin", k),
                         test::RingPoints(16, 0));
    start += fmt::format("{}{:012.9f}\n", day, 10.0 + 0.1 * k);
    end += fmt::format("{}{:012.9f}\n", day, 10.1 + 0.1 * k);
    stamps += fmt::format("{}{:012.9f}\n", day, 10.05 + 0.1 * k);
  }
  for (int k = 0; k < 4; ++k) {
    // 1e-5 deg of longitude per packet: about 0.73 m east at 49 deg north.
    test::WriteText(drive / "oxts" / "data" / fmt::format("{:010d}.txt", k),
                    OxtsLine(49.0, 8.4 + 1e-5 * k, 0.0, 0.1 * k, 0.01));
    oxts_stamps += fmt::format("{}{:012.9f}\n", day, 10.0 + 0.1 * k);
  }
  test::WriteText(drive / "velodyne_points" / "timestamps_start.txt", start);
  test::WriteText(drive / "velodyne_points" / "timestamps_end.txt", end);
  test::WriteText(drive / "velodyne_points" / "timestamps.txt", stamps);
  test::WriteText(drive / "oxts" / "timestamps.txt", oxts_stamps);
  test::WriteText(date / "calib_imu_to_velo.txt",
                  "calib_time: 25-May-2012 16:47:16\nR: 1 0 0 0 1 0 0 0 1\nT: -0.8 0.3 -0.8\n");
  return drive;
}

TEST(KittiRawTest, DeliversSweepsImuAndGroundTruthInTheImuFrame) {
  const auto drive = MakeDrive("kitti_raw");
  EXPECT_EQ(DetectFormat(drive), "kitti-raw");
  auto source = OpenSequence(drive);
  const SequenceInfo& info = source->Info();
  EXPECT_TRUE(info.has_imu);
  EXPECT_TRUE(info.has_ground_truth);
  EXPECT_FALSE(info.has_point_time);
  EXPECT_TRUE(info.T_imu_lidar.translation().isApprox(Eigen::Vector3d(0.8, -0.3, 0.8), 1e-12));
  const TimeNs t0 = *ParseKittiRawStamp("2011-09-26 13:02:10.000000000");
  const double east_per_packet_m = MercatorScale(49.0) * 1e-5 * M_PI * 6378137.0 / 180.0;
  for (int k = 0; k < 3; ++k) {
    const auto frame = source->Next();
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->scan.start_stamp_ns, t0 + k * 100'000'000);
    EXPECT_EQ(frame->scan.EndStampNs(), t0 + (k + 1) * 100'000'000);
    // Packets at 0, 0.1, 0.2, 0.3 s: sweep 0 ends at 0.1 and gets packets 0 and 1, then one each.
    ASSERT_EQ(frame->imu.size(), k == 0 ? 2u : 1u);
    EXPECT_DOUBLE_EQ(frame->imu.back().accel_mps2.x(), 0.1 * (k + 1));  // ax, body axes by default
    EXPECT_DOUBLE_EQ(frame->imu.back().gyro_rad_s.z(), 0.01);
    ASSERT_TRUE(frame->T_world_body_gt);
    EXPECT_NEAR(frame->T_world_body_gt->translation().x(), east_per_packet_m * (k + 1), 1e-6);
    EXPECT_NEAR(frame->T_world_body_gt->translation().y(), 0.0, 1e-9);
  }
  EXPECT_FALSE(source->Next());
}

TEST(KittiRawTest, FluOptionReadsTheLevelAxes) {
  LoaderOptions options;
  options.kitti_raw_imu_axes = "flu";
  options.synthesize_point_time = true;
  auto source = OpenSequence(MakeDrive("kitti_raw_flu"), "kitti-raw", {}, options);
  const auto frame = source->Next();
  ASSERT_TRUE(frame);
  EXPECT_DOUBLE_EQ(frame->imu.back().accel_mps2.x(), 0.2);
  EXPECT_DOUBLE_EQ(frame->imu.back().gyro_rad_s.z(), 0.02);
  ASSERT_EQ(frame->scan.time_offset_s.size(), 16u);
  EXPECT_NEAR(frame->scan.time_offset_s.back(), 0.1 * (1 - 0.5 / 16), 1e-6);
}

TEST(KittiRawTest, BadOxtsPacketNamesTheFileAndTheFieldCount) {
  const auto drive = MakeDrive("kitti_raw_badoxts");
  test::WriteText(drive / "oxts" / "data" / "0000000002.txt", "49.0 8.4 100\n");
  auto source = OpenSequence(drive);
  EXPECT_TRUE(source->Next());
  try {
    source->Next();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("0000000002.txt:1: expected 30 fields"));
    EXPECT_THAT(e.what(), HasSubstr("found 3"));
  }
}

TEST(KittiRawTest, NonMonotonicSweepStampsStopAtTheBadLine) {
  const auto drive = MakeDrive("kitti_raw_badstamp");
  test::WriteText(drive / "velodyne_points" / "timestamps_start.txt",
                  "2011-09-26 13:02:10.0\n2011-09-26 13:02:10.1\n2011-09-26 13:02:09.0\n");
  auto source = OpenSequence(drive);
  EXPECT_TRUE(source->Next());
  EXPECT_TRUE(source->Next());
  EXPECT_THAT([&] { source->Next(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("timestamps_start.txt:3: stamp")));
}

}  // namespace
}  // namespace pgff::loaders
