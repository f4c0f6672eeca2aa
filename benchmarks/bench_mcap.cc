// Reading speed of the MCAP reader (MB/s of file) on a ~200 MB file of PointCloud2 messages written by
// pgff's MCAP writer, chunks uncompressed and zstd: the LogReader::Next() loop alone, and with the CDR
// decode of every cloud. The files are written once to the temp folder and removed at exit.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "bag/mcap_reader.h"
#include "bag/mcap_writer.h"
#include "msgs/cdr.h"

namespace {

namespace fs = std::filesystem;
using pgff::loaders::Compression;

constexpr int kRings = 32, kColumns = 1800;  // an HDL-32E-like scan: 57600 points
constexpr int kScans = 220;                  // x 0.92 MB = ~203 MB of messages

pgff::loaders::msgs::PointCloud2 MakeScan(int scan) {
  pgff::loaders::msgs::PointCloud2 cloud;
  cloud.header.frame_id = "velodyne";
  cloud.header.stamp_ns = 1'700'000'000'000'000'000 + scan * 100'000'000LL;
  cloud.height = 1;
  cloud.width = kRings * kColumns;
  cloud.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"intensity", 12, 7, 1}};
  cloud.point_step = 16;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.resize(cloud.row_step);
  auto* out = reinterpret_cast<float*>(cloud.data.data());
  for (int c = 0; c < kColumns; ++c) {
    const double azimuth = 2.0 * M_PI * c / kColumns;
    for (int r = 0; r < kRings; ++r) {
      const double elevation = (-30.67 + 1.33 * r) * M_PI / 180.0;
      const double range = 8.0 + 3.0 * std::sin(azimuth * 3 + scan * 0.05) + 0.01 * ((c * 7 + r * 13) % 17);
      *out++ = static_cast<float>(range * std::cos(elevation) * std::cos(azimuth));
      *out++ = static_cast<float>(range * std::cos(elevation) * std::sin(azimuth));
      *out++ = static_cast<float>(range * std::sin(elevation));
      *out++ = static_cast<float>((c + r * 5) % 256);
    }
  }
  return cloud;
}

fs::path WrittenFile(Compression compression) {
  const fs::path path =
      fs::temp_directory_path() /
      fmt::format("pgff_bench_mcap_{}.mcap", compression == Compression::kNone ? "none" : "zstd");
  if (fs::exists(path)) return path;
  pgff::loaders::McapWriter writer(path, {compression, 4 << 20});
  const std::uint16_t channel = writer.AddRos2Topic("/points", "sensor_msgs/msg/PointCloud2");
  for (int scan = 0; scan < kScans; ++scan) {
    const auto cloud = MakeScan(scan);
    writer.Write(channel, cloud.header.stamp_ns, pgff::loaders::msgs::cdr::Encode(cloud));
  }
  writer.Close();
  return path;
}

void ReadMcap(benchmark::State& state, Compression compression, bool decode) {
  const fs::path path = WrittenFile(compression);
  std::size_t clouds = 0;
  for (auto _ : state) {
    const auto reader = pgff::loaders::OpenMcap(path);
    while (auto message = reader->Next()) {
      if (decode) {
        const auto cloud = pgff::loaders::msgs::cdr::DecodePointCloud2(message->data, "bench");
        benchmark::DoNotOptimize(cloud.data.data());
      }
      benchmark::DoNotOptimize(message->data.data());
      ++clouds;
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * fs::file_size(path)));
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.counters["clouds"] = static_cast<double>(clouds) / static_cast<double>(state.iterations());
}

void Cleanup() {
  for (const char* name : {"none", "zstd"})
    fs::remove(fs::temp_directory_path() / fmt::format("pgff_bench_mcap_{}.mcap", name));
}

}  // namespace

BENCHMARK_CAPTURE(ReadMcap, none, Compression::kNone, false)->Unit(benchmark::kMillisecond)->Repetitions(3);
BENCHMARK_CAPTURE(ReadMcap, zstd, Compression::kZstd, false)->Unit(benchmark::kMillisecond)->Repetitions(3);
BENCHMARK_CAPTURE(ReadMcap, none_decode, Compression::kNone, true)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3);
BENCHMARK_CAPTURE(ReadMcap, zstd_decode, Compression::kZstd, true)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  Cleanup();
  return 0;
}
