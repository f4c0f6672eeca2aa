#include "pgff/loaders/sim_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using ::testing::HasSubstr;

Scan MakeScan(TimeNs start, int n, float offset) {
  Scan scan;
  scan.start_stamp_ns = start;
  scan.duration_s = 0.1;
  for (int i = 0; i < n; ++i) {
    scan.points_lidar.emplace_back(offset + i, -0.5f * i, 0.25f);
    scan.intensity.push_back(static_cast<float>(i % 256));
    scan.time_offset_s.push_back(0.1f * i / n);
    scan.ring.push_back(static_cast<std::uint16_t>(i % 32));
  }
  return scan;
}

// Writes a 3-frame folder with IMU at 100 Hz and ground truth at each scan end.
std::filesystem::path WriteSample(const std::string& name) {
  const auto dir = test::MakeTempDir(name);
  SimFormatWriter writer(dir);
  Trajectory gt;
  const TimeNs t0 = 1'000'000'000'000;
  for (int f = 0; f < 3; ++f) {
    const Scan scan = MakeScan(t0 + f * 100'000'000, 10 + f, static_cast<float>(f));
    std::vector<std::uint8_t> flags(scan.Size(), 0);
    flags[1] = 1;
    writer.WriteFrame(static_cast<std::size_t>(f), scan, flags);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(f, 0, 0);
    gt.Add(scan.EndStampNs(), T);
  }
  ImuSamples imu;
  for (int k = 0; k <= 30; ++k) imu.push_back({t0 + k * 10'000'000, Eigen::Vector3d(k, 0, 0), Eigen::Vector3d(0, 0, 9.81)});
  writer.WriteImu(imu, {});
  writer.WriteLoops({{2, 0, 1.5, 10.0, 0.2}});
  pgff::WriteTum(dir / "gt_scan_end_tum.txt", gt);
  nlohmann::json manifest;
  manifest["lidar_model"] = "hdl32";
  manifest["T_imu_lidar"] = {1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0.2, 0, 0, 0, 1};
  writer.Finish(manifest);
  return dir;
}

TEST(SimFormatTest, RoundTripsScansImuAndGroundTruth) {
  const auto dir = WriteSample("roundtrip");
  auto source = OpenSimSequence(dir);
  EXPECT_EQ(source->Info().num_frames, 3u);
  EXPECT_TRUE(source->Info().has_imu);
  EXPECT_TRUE(source->Info().has_ground_truth);
  EXPECT_DOUBLE_EQ(source->Info().T_imu_lidar.translation().z(), 0.2);
  std::size_t imu_total = 0;
  for (int f = 0; f < 3; ++f) {
    auto frame = source->Next();
    ASSERT_TRUE(frame);
    const Scan expected = MakeScan(1'000'000'000'000 + f * 100'000'000, 10 + f, static_cast<float>(f));
    EXPECT_EQ(frame->index, static_cast<std::size_t>(f));
    ASSERT_EQ(frame->scan.Size(), expected.Size());
    EXPECT_EQ(frame->scan.points_lidar, expected.points_lidar);
    EXPECT_EQ(frame->scan.time_offset_s, expected.time_offset_s);
    EXPECT_EQ(frame->scan.ring, expected.ring);
    EXPECT_EQ(frame->scan.EndStampNs(), expected.EndStampNs());
    ASSERT_TRUE(frame->T_world_body_gt);
    EXPECT_DOUBLE_EQ(frame->T_world_body_gt->translation().x(), f);
    for (const ImuSample& s : frame->imu) EXPECT_LE(s.stamp_ns, expected.EndStampNs());
    imu_total += frame->imu.size();
  }
  EXPECT_FALSE(source->Next());
  EXPECT_EQ(imu_total, 31u);  // every sample up to the last scan end, none twice
  const auto loops = ReadLoopTruth(dir / "loops_gt.csv");
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].query, 2u);
  std::vector<std::uint8_t> flags;
  ReadSimScan(dir / "scans" / "000000.bin", &flags);
  EXPECT_EQ(flags[1], 1);
}

// Found by fuzz/sim_folder_fuzzer.cc: a manifest whose JSON is not an object, lacks num_frames or has a
// key of the wrong type ended in an uncaught nlohmann exception (std::terminate) instead of an InputError.
TEST(SimFormatTest, ManifestOfWrongShapeIsAnInputErrorNamingIt) {
  const auto dir = WriteSample("sim_bad_manifest");
  const std::string manifests[] = {
      R"("pgff-sim")",                                                         // a string, not an object
      R"({"format": "pgff-sim", "version": 1})",                               // no num_frames
      R"({"format": "pgff-sim", "version": 1, "num_frames": "three"})",        // num_frames a string
      R"({"format": "pgff-sim", "version": 1, "num_frames": 3, "lidar_model": 7})",
      R"({"format": "pgff-sim", "version": 1, "num_frames": 3, "T_imu_lidar": [1,0,0,0, 0,1,0,0, 0,0,1,0,)"
      R"( 0,0,0,"x"]})"};
  for (const std::string& text : manifests) {
    std::ofstream(dir / "manifest.json", std::ios::trunc) << text;
    try {
      OpenSimSequence(dir);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("manifest.json")) << text;
    }
  }
}

TEST(SimFormatTest, TruncatedScanNamesTheFile) {
  const auto dir = WriteSample("truncated");
  std::filesystem::resize_file(dir / "scans" / "000001.bin", 24 * 5 + 7);
  auto source = OpenSimSequence(dir);
  ASSERT_TRUE(source->Next());  // frame 0 still comes through
  try {
    source->Next();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("000001.bin"));
    EXPECT_THAT(e.what(), HasSubstr("127 bytes"));
  }
}

TEST(SimFormatTest, UnfinishedFolderIsRejectedClearly) {
  const auto dir = WriteSample("unfinished");
  std::filesystem::remove(dir / "manifest.json");
  try {
    OpenSimSequence(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("manifest.json"));
    EXPECT_THAT(e.what(), HasSubstr("interrupted"));
  }
}

TEST(SimFormatTest, BadImuRowNamesFileLineAndColumn) {
  const auto dir = WriteSample("badimu");
  {
    std::ofstream imu(dir / "imu.csv", std::ios::app);
    imu << "1000300000000,abc,0,0,0,0,9.81\n";
  }
  auto source = OpenSimSequence(dir);
  source->Next();
  source->Next();
  try {
    source->Next();  // the last frame reads up to its end stamp and meets the bad row
    source->Next();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("imu.csv:33: column 'gyro_x': expected a finite number, found 'abc'"));
  }
}

}  // namespace
}  // namespace pgff::loaders
