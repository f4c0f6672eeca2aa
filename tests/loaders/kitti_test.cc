// KITTI odometry reader on small synthetic sequences: layout, ground truth in the LiDAR frame, per-point
// time, and bad input (truncated scan, missing or short times.txt, non-monotonic stamps).
#include "pgff/loaders/kitti.h"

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

using test::MaxDiff;
using ::testing::HasSubstr;

struct KittiFixture {
  std::filesystem::path root, seq;
  Eigen::Isometry3d Tr;
  std::vector<Eigen::Isometry3d> cam_poses;
};

// root/sequences/07/{velodyne/00000k.bin, times.txt, calib.txt}, root/poses/07.txt.
KittiFixture MakeKitti(const std::string& name, int frames, int times_lines = -1) {
  KittiFixture f;
  f.root = test::MakeTempDir(name);
  f.seq = f.root / "sequences" / "07";
  f.Tr = test::SomeTransform(1.2, {0.1, -0.3, 0.2});
  std::string times, poses;
  for (int k = 0; k < frames; ++k) {
    test::WriteKittiScan(f.seq / "velodyne" / fmt::format("{:06d}.bin", k),
                         test::RingPoints(8 + k, 0.1f * k));
    f.cam_poses.push_back(test::SomeTransform(0.05 * k, {0.5 * k, 0.01 * k * k, -0.2 * k}));
    poses += test::Kitti12(f.cam_poses.back()) + "\n";
  }
  for (int k = 0; k < (times_lines < 0 ? frames : times_lines); ++k)
    times += fmt::format("{:.6e}\n", 0.1 * k);
  test::WriteText(f.seq / "times.txt", times);
  test::WriteText(f.seq / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: " + test::Kitti12(f.Tr) + "\n");
  test::WriteText(f.root / "poses" / "07.txt", poses);
  return f;
}

TEST(KittiTest, ReadsTheLayoutWithGroundTruthInTheLidarFrame) {
  const KittiFixture f = MakeKitti("kitti_gt", 3);
  for (const auto& path : {f.seq, f.root}) {  // the sequence folder or the dataset root with one sequence
    EXPECT_EQ(DetectFormat(path), "kitti");
    auto source = OpenSequence(path);
    EXPECT_EQ(source->Info().num_frames, 3u);
    EXPECT_FALSE(source->Info().has_imu);
    EXPECT_FALSE(source->Info().has_point_time);
    EXPECT_TRUE(source->Info().has_ground_truth);
    for (int k = 0; k < 3; ++k) {
      const auto frame = source->Next();
      ASSERT_TRUE(frame);
      EXPECT_EQ(frame->scan.Size(), static_cast<std::size_t>(8 + k));
      EXPECT_FLOAT_EQ(frame->scan.intensity[0], 0.5f);
      EXPECT_EQ(frame->scan.start_stamp_ns, SecondsToNs(0.1 * k));
      EXPECT_EQ(frame->scan.duration_s, 0.0);
      ASSERT_TRUE(frame->T_world_body_gt);
      EXPECT_LT(MaxDiff(*frame->T_world_body_gt, f.Tr.inverse() * f.cam_poses[k] * f.Tr), 1e-12);
    }
    EXPECT_FALSE(source->Next());
  }
}

TEST(KittiTest, AzimuthTimeFollowsAClockwiseSweepStartingBehind) {
  const double sweep = 0.1;
  const std::vector<Eigen::Vector3f> points = {
      {-10, 1e-4f, 0}, {0, 10, 0}, {10, 0, 0}, {0, -10, 0}, {-10, -1e-4f, 0}};
  const std::vector<float> t = AzimuthTimeOffsets(points, sweep);
  // behind-left (start), left, ahead (middle), right, behind-right (end)
  EXPECT_NEAR(t[0], 0.0, 1e-6);
  EXPECT_NEAR(t[1], 0.025, 1e-7);
  EXPECT_NEAR(t[2], 0.05, 1e-7);
  EXPECT_NEAR(t[3], 0.075, 1e-7);
  EXPECT_NEAR(t[4], 0.1, 1e-6);
}

TEST(KittiTest, SynthesizedTimeCentresTheSweepOnTheStampAndInterpolatesGroundTruthToItsEnd) {
  const KittiFixture f = MakeKitti("kitti_synth", 3);
  LoaderOptions options;
  options.synthesize_point_time = true;
  auto source = OpenSequence(f.seq, "kitti", {}, options);
  EXPECT_TRUE(source->Info().has_point_time);
  EXPECT_THAT(source->Info().point_time_note, HasSubstr("azimuth"));
  const auto frame = source->Next();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->scan.start_stamp_ns, -50'000'000);
  EXPECT_NEAR(frame->scan.duration_s, 0.1, 1e-12);
  ASSERT_EQ(frame->scan.time_offset_s.size(), frame->scan.Size());
  EXPECT_NEAR(frame->scan.time_offset_s.front(), 0.1 / 16, 1e-6);  // first ring point, half a step after +pi
  // The sweep ends 0.05 s after the stamp of pose 0: half-way to pose 1.
  const Eigen::Isometry3d T0 = f.Tr.inverse() * f.cam_poses[0] * f.Tr,
                          T1 = f.Tr.inverse() * f.cam_poses[1] * f.Tr;
  ASSERT_TRUE(frame->T_world_body_gt);
  EXPECT_LT((frame->T_world_body_gt->translation() - 0.5 * (T0.translation() + T1.translation())).norm(),
            1e-12);
}

TEST(KittiTest, ReadsTheSimulatorsImuAndExtrinsicBesideTheScans) {
  const KittiFixture f = MakeKitti("kitti_imu", 2);
  test::WriteText(f.seq / "imu.txt",
                  "0.0 0.1 0.2 0.3 0 0 9.81\n0.05 0 0 0 0 0 9.8\n0.1 0 0 0 0 0 9.8\n0.15 0 0 0 0 0 9.8\n");
  const Eigen::Isometry3d T_imu_lidar = test::SomeTransform(0.4, {0, 0, 0.2});
  std::string matrix;
  for (int r = 0; r < 4; ++r) {
    matrix += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", T_imu_lidar.matrix()(r, 0),
                          T_imu_lidar.matrix()(r, 1), T_imu_lidar.matrix()(r, 2), T_imu_lidar.matrix()(r, 3));
  }
  test::WriteText(f.seq / "T_imu_lidar.txt", matrix);
  auto source = OpenSequence(f.seq);
  EXPECT_TRUE(source->Info().has_imu);
  EXPECT_LT(MaxDiff(source->Info().T_imu_lidar, T_imu_lidar), 1e-12);
  // The simulator's times.txt is the sweep start: sweep 0 covers [0, 0.1], its IMU (prev end, end].
  const auto f0 = source->Next();
  ASSERT_TRUE(f0);
  EXPECT_EQ(f0->scan.EndStampNs(), 100'000'000);
  ASSERT_EQ(f0->imu.size(), 3u);
  EXPECT_DOUBLE_EQ(f0->imu[0].gyro_rad_s.y(), 0.2);
  const auto f1 = source->Next();
  ASSERT_TRUE(f1);
  EXPECT_EQ(f1->imu.size(), 1u);
}

TEST(KittiTest, MissingTimesIsAnErrorNamingTheFile) {
  const KittiFixture f = MakeKitti("kitti_notimes", 2);
  std::filesystem::remove(f.seq / "times.txt");
  try {
    OpenSequence(f.seq);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("times.txt: missing"));
  }
}

TEST(KittiTest, FewerTimesThanScansFailsAtTheFirstScanWithoutAStamp) {
  const KittiFixture f = MakeKitti("kitti_shorttimes", 3, 2);
  auto source = OpenSequence(f.seq);
  EXPECT_TRUE(source->Next());
  EXPECT_TRUE(source->Next());
  try {
    source->Next();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("times.txt: has 2 stamps, expected one for"));
    EXPECT_THAT(e.what(), HasSubstr("000002.bin (line 3)"));
  }
}

TEST(KittiTest, NonMonotonicTimesKeepTheFramesBeforeTheBadLine) {
  const KittiFixture f = MakeKitti("kitti_badtimes", 4);
  test::WriteText(f.seq / "times.txt", "0.0\n0.1\n0.05\n0.3\n");
  auto source = OpenSequence(f.seq);
  EXPECT_TRUE(source->Next());
  EXPECT_TRUE(source->Next());
  EXPECT_THAT([&] { source->Next(); }, ::testing::ThrowsMessage<InputError>(HasSubstr("times.txt:3:")));
}

TEST(KittiTest, TruncatedScanNamesTheFileAndTheRecord) {
  const KittiFixture f = MakeKitti("kitti_truncated", 3);
  std::filesystem::resize_file(f.seq / "velodyne" / "000001.bin", 9 * 16 - 5);
  auto source = OpenSequence(f.seq);
  EXPECT_TRUE(source->Next());
  try {
    source->Next();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("000001.bin: 139 bytes is not a multiple of the 16-byte record"));
    EXPECT_THAT(e.what(), HasSubstr("record 8 is truncated"));
  }
}

TEST(KittiTest, GroundTruthWithoutCalibIsAnError) {
  const KittiFixture f = MakeKitti("kitti_nocalib", 2);
  std::filesystem::remove(f.seq / "calib.txt");
  EXPECT_THAT([&] { OpenSequence(f.seq); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("calib.txt: missing")));
}

}  // namespace
}  // namespace pgff::loaders
