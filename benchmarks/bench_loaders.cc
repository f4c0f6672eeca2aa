// Reading speed of the loaders on the real scans of the shared data (frames per second): KITTI .bin
// (HDL-64E, ~122k points) and NCLT velodyne_sync (HDL-32E, 23.5k points), each through OpenSequence on a
// temporary folder that repeats the real file, so that the whole streaming path is timed (listing, file
// read, decode, stamps). Without the shared data nothing is registered and the binary says so.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "pgff/loaders/kitti.h"
#include "pgff/loaders/nclt.h"
#include "pgff/loaders/open_sequence.h"

namespace {

namespace fs = std::filesystem;

constexpr int kRepeats = 50;  // frames per pass over a folder

// A folder of `kRepeats` links to `scan`, named as `name(k)`, inside `subdir` of a fresh temp folder.
fs::path RepeatedFolder(const std::string& label, const fs::path& scan, const std::string& subdir,
                        std::string (*name)(int)) {
  const fs::path root = fs::temp_directory_path() / ("pgff_bench_loaders_" + label);
  fs::remove_all(root);
  fs::create_directories(root / subdir);
  for (int k = 0; k < kRepeats; ++k) fs::create_symlink(scan, root / subdir / name(k));
  return root;
}

std::string KittiName(int k) {
  return fmt::format("{:06d}.bin", k);
}
std::string NcltName(int k) {
  return fmt::format("{}.bin", 1326652795280148LL + 100000LL * k);
}

void BM_ReadSequence(benchmark::State& state, const fs::path* dir, const char* format) {
  std::size_t points = 0;
  for (auto _ : state) {
    auto source = pgff::loaders::OpenSequence(*dir, format);
    while (const auto frame = source->Next()) points += frame->scan.Size();
  }
  benchmark::DoNotOptimize(points);
  state.SetItemsProcessed(state.iterations() * kRepeats);  // items = frames: items_per_second is fps
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kRepeats), benchmark::Counter::kIsRate);
}

// With and without the reused read buffer that the sources keep: on a VM most of a 2 MB scan's read time
// is the page faults of a fresh buffer.
void BM_DecodeKittiBin(benchmark::State& state, const fs::path* scan) {
  std::vector<float> buffer;
  const bool reuse = state.range(0) != 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pgff::loaders::ReadKittiBin(*scan, reuse ? &buffer : nullptr).Size());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_DecodeNcltSync(benchmark::State& state, const fs::path* scan) {
  for (auto _ : state) benchmark::DoNotOptimize(pgff::loaders::ReadNcltSyncScan(*scan).Size());
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const fs::path data(PGFF_SHARED_DATA_DIR);
  static const fs::path kitti_scan = data / "scans/kitti00_94_95/000094.bin";
  static const fs::path nclt_scan = data / "scans/nclt_velodyne_sync/1326652795280148.bin";
  if (!fs::exists(kitti_scan) || !fs::exists(nclt_scan)) {
    std::printf("bench_loaders: skipped, shared data absent (%s)\n", data.string().c_str());
    return 0;
  }
  static const fs::path kitti_dir = RepeatedFolder("kitti", kitti_scan, "", KittiName);
  static const fs::path nclt_dir = RepeatedFolder("nclt", nclt_scan, "velodyne_sync", NcltName);
  benchmark::RegisterBenchmark("ReadSequence/kitti_bin_hdl64", BM_ReadSequence, &kitti_dir, "bin-dir")
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("ReadSequence/nclt_sync_hdl32", BM_ReadSequence, &nclt_dir, "nclt")
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Decode/kitti_bin_hdl64", BM_DecodeKittiBin, &kitti_scan)
      ->ArgName("reuse_buffer")
      ->Arg(0)
      ->Arg(1)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Decode/nclt_sync_hdl32", BM_DecodeNcltSync, &nclt_scan)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(kitti_dir);
  fs::remove_all(nclt_dir);
  return 0;
}
