// The loaders on the real recordings in ../shared/data/scans (data/README.md): the NCLT HDL-32E scan, the
// KITTI 00 pair 94/95 with its ground truth, the six consecutive HDL-64E scans, a real VLP-16 PCD.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "loader_fixtures.h"
#include "pgff/loaders/kitti.h"
#include "pgff/loaders/nclt.h"
#include "pgff/loaders/open_sequence.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kHdl32MaxRangeM = 100.0;  // HDL-32E data sheet: 80-100 m
constexpr const char* kNcltScan = "scans/nclt_velodyne_sync/1326652795280148.bin";

// Raw uint16 values above 32767, i.e. coordinates a signed int16 reader would put below -100 m.
std::size_t CountRawAboveInt16(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint16_t hit[4];
  std::size_t count = 0;
  while (in.read(reinterpret_cast<char*>(hit), sizeof hit))
    count += (hit[0] > 32767) + (hit[1] > 32767) + (hit[2] > 32767);
  return count;
}

TEST(RealDataTest, NcltScanDecodesUnsignedInsideTheSensorRange) {
  PGFF_REQUIRE_SHARED_DATA(path, kNcltScan);
  const Scan scan = ReadNcltSyncScan(path);
  ASSERT_EQ(scan.Size(), 23546u);
  double max_range = 0.0, min_range = INFINITY, max_coordinate = -INFINITY;
  for (std::size_t i = 0; i < scan.Size(); ++i) {
    const Eigen::Vector3f& p = scan.points_lidar[i];
    max_range = std::max(max_range, static_cast<double>(p.norm()));
    min_range = std::min(min_range, static_cast<double>(p.norm()));
    max_coordinate = std::max(max_coordinate, static_cast<double>(p.maxCoeff()));
    EXPECT_LE(scan.ring[i], 31) << i;
  }
  RecordProperty("nclt_min_range_m", std::to_string(min_range));
  RecordProperty("nclt_max_range_m", std::to_string(max_range));
  EXPECT_GT(min_range, 0.5);
  EXPECT_LE(max_range, kHdl32MaxRangeM);
  // The signed-int16 bug would turn these raw values into coordinates below -100 m, beyond the range.
  EXPECT_GT(CountRawAboveInt16(path), 0u);
  EXPECT_GT(max_coordinate, 63.835);
}

TEST(RealDataTest, NcltScanLoadsAsASequenceFlippedToZUp) {
  PGFF_REQUIRE_SHARED_DATA(path, kNcltScan);
  const fs::path dir = test::MakeTempDir("real_nclt") / "2012-01-15";
  fs::create_directories(dir / "velodyne_sync");
  fs::create_symlink(path, dir / "velodyne_sync" / path.filename());
  auto source = OpenSequence(dir);
  EXPECT_EQ(source->Info().format, "nclt");
  const auto frame = source->Next();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->scan.start_stamp_ns, 1326652795280148LL * 1000);
  const Scan raw = ReadNcltSyncScan(path);
  ASSERT_EQ(frame->scan.Size(), raw.Size());
  EXPECT_EQ(frame->scan.points_lidar[7],
            Eigen::Vector3f(raw.points_lidar[7].x(), -raw.points_lidar[7].y(), -raw.points_lidar[7].z()));
  EXPECT_FALSE(source->Next());
  // Passing the scan folder itself opens the same sequence (not a bin-dir of 16-byte records).
  EXPECT_EQ(OpenSequence(dir / "velodyne_sync")->Info().format, "nclt");
}

TEST(RealDataTest, Kitti00Pair94And95LoadsWithItsGroundTruthMotionInTheLidarFrame) {
  PGFF_REQUIRE_SHARED_DATA(data, "scans/kitti00_94_95/000094.bin");
  auto source = OpenSequence(test::MakeKitti00Pair(data.parent_path().parent_path().parent_path()));
  EXPECT_EQ(source->Info().format, "kitti");
  const auto f94 = source->Next(), f95 = source->Next();
  ASSERT_TRUE(f94 && f95);
  EXPECT_FALSE(source->Next());
  EXPECT_EQ(f94->scan.Size(), 1945888u / 16);
  EXPECT_EQ(f95->scan.Size(), 1946736u / 16);
  ASSERT_TRUE(f94->T_world_body_gt && f95->T_world_body_gt);
  const Eigen::Isometry3d T_94_95 = f94->T_world_body_gt->inverse() * *f95->T_world_body_gt;
  const double motion_m = T_94_95.translation().norm();
  RecordProperty("kitti_94_95_motion_m", std::to_string(motion_m));
  // data/README.md gives 0.474 m (three decimals): the LiDAR-frame value is 0.47476 m (0.47464 m in the
  // camera frame; the lever arm of Tr makes the difference).
  EXPECT_GE(motion_m, 0.474);
  EXPECT_LT(motion_m, 0.475);
  // The car drives forward: in the LiDAR frame (x forward) the motion is along +x.
  EXPECT_GT(T_94_95.translation().x(), 0.99 * motion_m);
}

TEST(RealDataTest, SixHdl64ScansLoadAsASequence) {
  PGFF_REQUIRE_SHARED_DATA(dir, "scans/hdl64_consecutive6");
  auto source = OpenSequence(dir);
  EXPECT_EQ(source->Info().format, "bin-dir");
  EXPECT_EQ(source->Info().num_frames, 6u);
  EXPECT_THAT(source->Info().warnings, ::testing::Contains(HasSubstr("10 Hz")));
  std::size_t frames = 0;
  while (const auto frame = source->Next()) {
    EXPECT_GT(frame->scan.Size(), 115'000u);
    EXPECT_LT(frame->scan.Size(), 130'000u);
    EXPECT_EQ(frame->scan.start_stamp_ns, static_cast<TimeNs>(frames) * 100'000'000);
    ++frames;
  }
  EXPECT_EQ(frames, 6u);
}

TEST(RealDataTest, Vlp16PcdKeepsItsTimeStampField) {
  PGFF_REQUIRE_SHARED_DATA(dir, "bags/ros2_velodyne/nebula_velodyne_vlp16");
  LoaderOptions options;
  options.point_time_unit = "ns";  // nebula's time_stamp is uint32 ns (data/README.md)
  auto source = OpenSequence(dir, "auto", {}, options);
  EXPECT_EQ(source->Info().format, "pcd-dir");
  EXPECT_THAT(source->Info().point_time_note, HasSubstr("field 'time_stamp': nanoseconds (as given)"));
  const auto frame = source->Next();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->scan.Size(), 14831u);
  EXPECT_EQ(frame->scan.time_offset_s.size(), 14831u);
  EXPECT_EQ(frame->scan.ring.size(), 14831u);  // 'channel'
  // The values span one VLP-16 packet (24 x 55.296 us = 1.327 ms), not a 0.1 s sweep: they are offsets
  // within a packet, which is why `pgff inspect` warns about this field.
  EXPECT_NEAR(frame->scan.duration_s, 0.0013, 0.0001);
}

}  // namespace
}  // namespace pgff::loaders
