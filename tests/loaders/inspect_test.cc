// `pgff inspect`'s report: counts, rates, IMU gaps, NaN points, warnings, and a bad record that stops the
// reading without losing what came before.
#include "pgff/loaders/inspect.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "loader_fixtures.h"
#include "pgff/common/error.h"
#include "pgff/loaders/open_sequence.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

// A scripted source: frames at 10 Hz, IMU at 100 Hz with a gap, one NaN point, GT on some frames.
class ScriptedSource : public SequenceSource {
 public:
  explicit ScriptedSource(std::size_t frames, std::size_t fail_at = 1000)
      : frames_(frames), fail_at_(fail_at) {
    info_.format = "scripted";
    info_.has_imu = true;
    info_.has_ground_truth = true;
    info_.num_frames = frames;
  }
  const SequenceInfo& Info() const override { return info_; }
  std::optional<Frame> Next() override {
    if (next_ == fail_at_) throw InputError("scan.bin: record 3 is truncated");
    if (next_ >= frames_) return std::nullopt;
    Frame f;
    f.index = next_;
    f.scan.start_stamp_ns = static_cast<TimeNs>(next_) * 100'000'000;
    f.scan.duration_s = 0.1;
    for (std::size_t k = 0; k < 10 + next_; ++k) f.scan.points_lidar.emplace_back(1.f, 2.f, 3.f);
    if (next_ == 2) f.scan.points_lidar[0].x() = NAN;
    for (int k = 1; k <= 10; ++k) {
      const TimeNs stamp = f.scan.start_stamp_ns + k * 10'000'000;
      if (next_ == 3 && k > 2) continue;  // 0.08 s without IMU in frame 3
      f.imu.push_back({stamp, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
    }
    if (next_ != 1)
      f.T_world_body_gt = Eigen::Isometry3d(Eigen::Translation3d(static_cast<double>(next_), 0, 0));
    ++next_;
    return f;
  }

 private:
  SequenceInfo info_;
  std::size_t frames_, fail_at_, next_ = 0;
};

TEST(InspectTest, ReportsCountsRatesGapsAndWarnings) {
  ScriptedSource source(5);
  std::size_t calls = 0;
  const InspectReport r = InspectSequence(source, [&calls](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 5u);
  EXPECT_EQ(r.frames, 5u);
  EXPECT_NEAR(r.duration_s, 0.5, 1e-12);
  EXPECT_NEAR(r.scan_rate_hz, 10.0, 1e-9);
  EXPECT_EQ(r.points_min, 10u);
  EXPECT_EQ(r.points_median, 12u);
  EXPECT_EQ(r.points_max, 14u);
  EXPECT_EQ(r.non_finite_points, 1u);
  EXPECT_NEAR(r.imu_rate_hz, 100.0, 1e-6);
  EXPECT_EQ(r.imu_gaps, 1u);
  EXPECT_NEAR(r.imu_longest_gap_s, 0.09, 1e-9);
  EXPECT_EQ(r.frames_with_ground_truth, 4u);
  EXPECT_NEAR(r.ground_truth_path_m, 4.0, 1e-12);
  ASSERT_TRUE(r.accel_mean_first_s);
  EXPECT_NEAR(r.accel_mean_first_s->z(), 9.81, 1e-12);
  EXPECT_THAT(r.warnings, Contains("no per-point time: deskew will be approximate"));
  EXPECT_THAT(r.warnings, Contains(HasSubstr("1 NaN/inf points in 1 frames")));
  EXPECT_THAT(r.warnings, Contains(HasSubstr("ground truth covers 4 of 5 frames")));
  EXPECT_THAT(r.warnings, ::testing::Not(Contains(HasSubstr("big IMU gaps"))));  // 0.09 s is not big
  EXPECT_TRUE(r.stopped.empty());
  const std::string text = FormatInspectText(r);
  EXPECT_THAT(text, HasSubstr("points/scan:    min 10 / median 12 / max 14"));
  EXPECT_THAT(text, HasSubstr("warning: no per-point time"));
  const nlohmann::json json = InspectToJson(r);
  EXPECT_EQ(json["frames"], 5);
  EXPECT_EQ(json["imu"]["gaps"], 1);
}

TEST(InspectTest, ABadRecordStopsTheReadingAndKeepsTheFramesBefore) {
  ScriptedSource source(5, 3);
  const InspectReport r = InspectSequence(source);
  EXPECT_EQ(r.frames, 3u);
  EXPECT_EQ(r.stopped, "scan.bin: record 3 is truncated");
  EXPECT_THAT(r.warnings, Contains(HasSubstr("reading stopped after 3 frames: scan.bin: record 3")));
}

TEST(InspectTest, LidarOnlyFolderWarnsAboutTheMissingImu) {
  const auto dir = test::MakeTempDir("inspect_bin");
  for (int k = 0; k < 3; ++k)
    test::WriteKittiScan(dir / fmt::format("{:06d}.bin", k), test::RingPoints(20, 0.f));
  LoaderOptions options;
  options.synthesize_point_time = true;
  auto source = OpenSequence(dir, "bin-dir", {}, options);
  const InspectReport r = InspectSequence(*source);
  EXPECT_EQ(r.frames, 3u);
  EXPECT_EQ(r.frames_with_point_time, 3u);
  EXPECT_THAT(r.warnings, Contains(HasSubstr("no IMU: LiDAR-only mode")));
  EXPECT_THAT(r.warnings, Contains(HasSubstr("synthesized from azimuth")));
  EXPECT_THAT(r.warnings, Contains(HasSubstr("10 Hz")));
}

}  // namespace
}  // namespace pgff::loaders
