// Reading speed of the log readers (issue 18), MB/s and frames/s:
//  - a synthetic log written by pgff's own exporter (log_export.h): 300 VLP-16-sized sweeps (28.8k points,
//    PointCloud2 with per-point time) and a 200 Hz IMU, as MCAP (zstd) and as a ROS 1 bag (lz4); once the
//    container alone (LogReader: records, decompression) and once to frames (OpenSequence: decode, sweeps,
//    IMU binning);
//  - the real recordings of the shared data: Velodyne and Ouster pcaps, the ROS 2 sqlite3 bags of raw
//    VLP-16 / VLP-32 packets and the ROS 1 bag of Ouster packets, to frames.
// A bag must read much faster than the odometry consumes it (tens of frames/s at most).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "bag/log_reader.h"
#include "pgff/loaders/log_export.h"
#include "pgff/loaders/open_sequence.h"

namespace {

namespace fs = std::filesystem;
using pgff::TimeNs;

constexpr int kSweeps = 300;
constexpr int kPointsPerSweep = 28800;  // VLP-16: 16 beams x 1800 firings
constexpr TimeNs kSweepNs = 100'000'000, kImuNs = 5'000'000;

fs::path WriteSyntheticLog(pgff::loaders::LogExportFormat format) {
  const fs::path path =
      fs::temp_directory_path() /
      (format == pgff::loaders::LogExportFormat::kMcap ? "pgff_bench_logs.mcap" : "pgff_bench_logs.bag");
  pgff::loaders::LogExportWriter writer(path, format, Eigen::Isometry3d::Identity());
  pgff::ImuSamples imu;
  const TimeNs start_ns = 1'700'000'000LL * 1'000'000'000LL;
  for (TimeNs t = start_ns; t <= start_ns + kSweeps * kSweepNs; t += kImuNs) {
    pgff::ImuSample s;
    s.stamp_ns = t;
    s.accel_mps2 = Eigen::Vector3d(0, 0, 9.81);
    imu.push_back(s);
  }
  writer.SetImu(std::move(imu));
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> range(2.0f, 60.0f);
  for (int k = 0; k < kSweeps; ++k) {
    pgff::Scan scan;
    scan.start_stamp_ns = start_ns + k * kSweepNs;
    scan.duration_s = 0.1;
    for (int i = 0; i < kPointsPerSweep; ++i) {
      const float azimuth = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i / 16) / 1800.0f;
      const float elevation = (static_cast<float>(i % 16) - 7.5f) * 2.0f * static_cast<float>(M_PI) / 180.0f;
      const float r = range(rng);
      scan.points_lidar.emplace_back(r * std::cos(elevation) * std::cos(azimuth),
                                     r * std::cos(elevation) * std::sin(azimuth), r * std::sin(elevation));
      scan.intensity.push_back(static_cast<float>(i % 255));
      scan.ring.push_back(static_cast<std::uint16_t>(i % 16));
      scan.time_offset_s.push_back(0.1f * static_cast<float>(i / 16) / 1800.0f);
    }
    writer.WriteFrame(scan);
  }
  writer.Close();
  return path;
}

double FileBytes(const fs::path& path) {
  if (fs::is_regular_file(path)) return static_cast<double>(fs::file_size(path));
  double bytes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(path)) {
    if (entry.is_regular_file()) bytes += static_cast<double>(entry.file_size());
  }
  return bytes;
}

void BM_ReadContainer(benchmark::State& state, const fs::path* path) {
  std::size_t messages = 0;
  for (auto _ : state) {
    auto reader = pgff::loaders::OpenLogReader(*path);
    while (auto message = reader->Next()) ++messages;
  }
  benchmark::DoNotOptimize(messages);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * FileBytes(*path)));
}

void BM_ReadFrames(benchmark::State& state, const fs::path* path, pgff::loaders::LoaderOptions options) {
  std::size_t frames = 0, points = 0;
  for (auto _ : state) {
    auto source = pgff::loaders::OpenSequence(*path, "auto", {}, options);
    while (auto frame = source->Next()) {
      ++frames;
      points += frame->scan.Size();
    }
  }
  benchmark::DoNotOptimize(points);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * FileBytes(*path)));
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  using pgff::loaders::LogExportFormat;
  static const fs::path mcap = WriteSyntheticLog(LogExportFormat::kMcap);
  static const fs::path bag = WriteSyntheticLog(LogExportFormat::kRosbag1);
  const pgff::loaders::LoaderOptions defaults;
  benchmark::RegisterBenchmark("Container/synthetic_mcap_zstd", BM_ReadContainer, &mcap)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Container/synthetic_ros1_lz4", BM_ReadContainer, &bag)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Frames/synthetic_mcap_zstd", BM_ReadFrames, &mcap, defaults)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Frames/synthetic_ros1_lz4", BM_ReadFrames, &bag, defaults)
      ->Unit(benchmark::kMillisecond);

  const fs::path data(PGFF_SHARED_DATA_DIR);
  static const fs::path vlp16 = data / "pcap/velodyne/vlp-16-test-90deg-1-50-frames.pcap";
  static const fs::path hdl32 = data / "pcap/velodyne/monterey-first-100-packets.pcap";
  static const fs::path os128 = data / "pcap/ouster/OS-1-128_v2.3.0_1024x10_lb_n3.pcap";
  static const fs::path ros2_vlp16 = data / "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400471837873222";
  static const fs::path ros1_ouster = data / "bags/ros1_ouster/512x10_raw.bag";
  if (fs::exists(vlp16)) {
    pgff::loaders::LoaderOptions hdl32_options;
    hdl32_options.calibration_file = (data / "pcap/velodyne/HDL-32.xml").string();
    benchmark::RegisterBenchmark("Frames/pcap_vlp16", BM_ReadFrames, &vlp16, defaults)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("Frames/pcap_hdl32_imu", BM_ReadFrames, &hdl32, hdl32_options)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("Frames/pcap_ouster_os1_128", BM_ReadFrames, &os128, defaults)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("Frames/ros2_sqlite_vlp16_packets", BM_ReadFrames, &ros2_vlp16, defaults)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("Frames/ros1_ouster_packets", BM_ReadFrames, &ros1_ouster, defaults)
        ->Unit(benchmark::kMillisecond);
  } else {
    std::printf("bench_logs: shared data absent (%s): only the synthetic logs are measured\n",
                data.string().c_str());
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove(mcap);
  fs::remove(bag);
  return 0;
}
