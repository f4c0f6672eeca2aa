// The sweep assembler on synthetic spinning streams: packet-clouds merged into whole turns with their
// per-point times, a two-revolution cloud split in two, whole sweeps passed through, a sensor that does not
// spin cut by period.
#include "logs/sweep_assembler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "logs/azimuth.h"

namespace pgff::loaders {
namespace {

constexpr TimeNs kT0 = 1'700'000'000'000'000'000;
constexpr int kPointsPerTurn = 360;
constexpr double kTurnS = 0.1;
constexpr double kPointDtS = kTurnS / kPointsPerTurn;

// Point k of a spinning stream: azimuth k degrees (negative: clockwise), 10 m away, at kT0 + k * dt; the
// same coordinates every turn, so a turn ends exactly where it began.
Eigen::Vector3f StreamPoint(int k, bool clockwise) {
  const double a = (clockwise ? -1.0 : 1.0) * (k % kPointsPerTurn) * std::numbers::pi / 180.0;
  return {static_cast<float>(10.0 * std::cos(a)), static_cast<float>(10.0 * std::sin(a)), 0.5f};
}

// Points [first, first + count) of the stream as one cloud, starting at its first point.
ScanConversion StreamCloud(int first, int count, bool clockwise = false, bool with_time = true) {
  ScanConversion c;
  c.scan.start_stamp_ns = kT0 + SecondsToNs(first * kPointDtS);
  for (int k = first; k < first + count; ++k) {
    c.scan.points_lidar.push_back(StreamPoint(k, clockwise));
    c.scan.ring.push_back(static_cast<std::uint16_t>(k % 16));
    if (with_time) c.scan.time_offset_s.push_back(static_cast<float>((k - first) * kPointDtS));
  }
  c.scan.duration_s = (count - 1) * kPointDtS;
  c.dropped_origin = 1;
  return c;
}

void ExpectTurn(const ScanConversion& sweep, int first_point, bool clockwise) {
  ASSERT_EQ(sweep.scan.Size(), static_cast<std::size_t>(kPointsPerTurn));
  // Stamps carry the float32 rounding of the offsets they came from (15 ns at 0.2 s).
  EXPECT_NEAR(static_cast<double>(sweep.scan.start_stamp_ns - kT0), first_point * kPointDtS * 1e9, 50.0);
  EXPECT_NEAR(sweep.scan.duration_s, (kPointsPerTurn - 1) * kPointDtS, 1e-7);
  ASSERT_TRUE(sweep.scan.HasTime());
  for (int i = 0; i < kPointsPerTurn; i += 37) {
    EXPECT_NEAR(sweep.scan.time_offset_s[i], i * kPointDtS, 1e-7) << i;
    EXPECT_EQ(sweep.scan.points_lidar[i], StreamPoint(first_point + i, clockwise)) << i;
    EXPECT_EQ(sweep.scan.ring[i], (first_point + i) % 16) << i;
  }
}

TEST(SweepAssemblerTest, TenPacketCloudsOfATurnMergeIntoOneSweepWithTheirPointTimes) {
  SweepAssembler assembler;
  const int per_packet = kPointsPerTurn / 10;
  for (int k = 0; k < 10; ++k)
    EXPECT_TRUE(assembler.Add(StreamCloud(k * per_packet, per_packet)).empty()) << k;
  EXPECT_EQ(assembler.Report().mode, SweepAssembly::kMerge);
  // The first point of the 11th packet is one turn on: it completes the sweep.
  const std::vector<ScanConversion> done = assembler.Add(StreamCloud(10 * per_packet, per_packet));
  ASSERT_EQ(done.size(), 1u);
  ExpectTurn(done[0], 0, false);
  EXPECT_EQ(done[0].dropped_origin, 10u);
  const SweepAssemblyReport& r = assembler.Report();
  EXPECT_EQ(r.clouds_in, 11u);
  EXPECT_EQ(r.sweeps_out, 1u);
  EXPECT_EQ(r.cuts_at_wrap, 1u);
  const std::optional<ScanConversion> rest = assembler.Flush();
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->scan.Size(), static_cast<std::size_t>(per_packet));
  EXPECT_FALSE(assembler.Flush());
}

TEST(SweepAssemblerTest, PacketCloudsWithoutPointTimeMergeWholeAtTheirStamps) {
  SweepAssembler assembler;
  std::vector<ScanConversion> sweeps;
  for (int k = 0; k < 25; ++k) {
    for (ScanConversion& s : assembler.Add(StreamCloud(k * 36, 36, true, false)))
      sweeps.push_back(std::move(s));
  }
  ASSERT_EQ(sweeps.size(), 2u);
  EXPECT_EQ(sweeps[0].scan.Size(), 360u);
  EXPECT_FALSE(sweeps[0].scan.HasTime());
  EXPECT_EQ(sweeps[1].scan.start_stamp_ns, kT0 + SecondsToNs(360 * kPointDtS));
  EXPECT_NEAR(sweeps[1].scan.duration_s, 324 * kPointDtS, 1e-9);  // first to last cloud stamp
}

TEST(SweepAssemblerTest, ATwoRevolutionCloudSplitsIntoTwoSweeps) {
  SweepAssembler assembler;
  const std::vector<ScanConversion> first =
      assembler.Add(StreamCloud(0, 2 * kPointsPerTurn, /*clockwise=*/true));
  EXPECT_EQ(assembler.Report().mode, SweepAssembly::kSplit);
  ASSERT_EQ(first.size(), 1u);
  ExpectTurn(first[0], 0, true);
  const std::optional<ScanConversion> second = assembler.Flush();
  ASSERT_TRUE(second);
  ExpectTurn(*second, kPointsPerTurn, true);
  EXPECT_EQ(assembler.Report().sweeps_out, 2u);
}

TEST(SweepAssemblerTest, WholeSweepCloudsPassThroughUnchanged) {
  SweepAssembler assembler;
  const std::vector<ScanConversion> out = assembler.Add(StreamCloud(0, kPointsPerTurn));
  EXPECT_EQ(assembler.Report().mode, SweepAssembly::kOff);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].scan.start_stamp_ns, kT0);
  EXPECT_EQ(out[0].scan.points_lidar, StreamCloud(0, kPointsPerTurn).scan.points_lidar);
  EXPECT_NEAR(RevolutionsTurned(out[0].scan), 359.0 / 360.0, 1e-9);
}

// A 70-degree field of view scanned back and forth (Livox-like): the azimuth never wraps.
TEST(SweepAssemblerTest, CloudsThatNeverWrapAreCutByTheSweepPeriod) {
  SweepAssembler assembler;
  std::vector<ScanConversion> sweeps;
  for (int k = 0; k < 40; ++k) {  // 40 clouds of 10 ms
    ScanConversion c;
    c.scan.start_stamp_ns = kT0 + k * 10'000'000;
    for (int i = 0; i < 10; ++i) {
      const double a = 0.6 * std::sin(0.7 * (10 * k + i));
      c.scan.points_lidar.emplace_back(std::cos(a), std::sin(a), 0.0f);
      c.scan.time_offset_s.push_back(static_cast<float>(i * 1e-3));
    }
    for (ScanConversion& s : assembler.Add(std::move(c))) sweeps.push_back(std::move(s));
  }
  EXPECT_EQ(assembler.Report().mode, SweepAssembly::kMerge);
  EXPECT_EQ(assembler.Report().cuts_at_wrap, 0u);
  ASSERT_EQ(sweeps.size(), 3u);            // cuts at 150 ms, then 250, 350 ms
  EXPECT_EQ(sweeps[0].scan.Size(), 150u);  // 1.5 periods before the azimuth is declared unusable
  EXPECT_EQ(sweeps[1].scan.Size(), 100u);
  EXPECT_EQ(sweeps[1].scan.start_stamp_ns, kT0 + 150'000'000);
  EXPECT_EQ(assembler.Report().cuts_by_period, 3u);
}

}  // namespace
}  // namespace pgff::loaders
