// Reading speed of the loaders on the real scans of the shared data (frames per second): KITTI .bin
// (HDL-64E, ~122k points) and NCLT velodyne_sync (HDL-32E, 23.5k points), each through OpenSequence on a
// temporary folder that repeats the real file, so that the whole streaming path is timed (listing, file
// read, decode, stamps). Without the shared data nothing is registered and the binary says so.
// CloudFile/*: the KITTI scan (with its intensity) as PCD (ascii, binary, binary_compressed) and binary
// PLY, written by Open3D, read by pgff's readers (ReadCloudFile) and, as the baseline they replaced, by
// Open3D's tensor reader.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <open3d/t/geometry/PointCloud.h>
#include <open3d/t/io/PointCloudIO.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "cloud_folder/cloud_file.h"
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

// The scan as `name` (its extension and option choose the format) in `dir`, written by Open3D.
fs::path WriteCloud(const fs::path& dir, const std::string& name, const pgff::Scan& scan,
                    const open3d::io::WritePointCloudOption& option) {
  const auto n = static_cast<std::int64_t>(scan.Size());
  std::vector<float> xyz;
  for (const auto& p : scan.points_lidar) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  open3d::t::geometry::PointCloud cloud(open3d::core::Tensor(xyz, {n, 3}, open3d::core::Float32));
  cloud.SetPointAttr("intensity", open3d::core::Tensor(scan.intensity, {n, 1}, open3d::core::Float32));
  const fs::path path = dir / name;
  if (!open3d::t::io::WritePointCloud(path.string(), cloud, option)) std::abort();
  return path;
}

void BM_ReadCloudFile(benchmark::State& state, const fs::path* path) {
  std::size_t points = 0;
  for (auto _ : state) {
    points = pgff::loaders::ReadCloudFile(*path).scan.Size();
    benchmark::DoNotOptimize(points);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["points"] = static_cast<double>(points);
}

void BM_Open3dReadPointCloud(benchmark::State& state, const fs::path* path) {
  std::int64_t points = 0;
  for (auto _ : state) {
    open3d::t::geometry::PointCloud cloud;
    if (!open3d::t::io::ReadPointCloud(path->string(), cloud)) std::abort();
    points = cloud.GetPointPositions().GetShape(0);
    benchmark::DoNotOptimize(points);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["points"] = static_cast<double>(points);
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
  static const fs::path cloud_dir = fs::temp_directory_path() / "pgff_bench_loaders_clouds";
  fs::create_directories(cloud_dir);
  using Option = open3d::io::WritePointCloudOption;
  const pgff::Scan kitti = pgff::loaders::ReadKittiBin(kitti_scan);
  static const fs::path clouds[] = {
      WriteCloud(cloud_dir, "ascii.pcd", kitti,
                 Option(Option::IsAscii::Ascii, Option::Compressed::Uncompressed)),
      WriteCloud(cloud_dir, "binary.pcd", kitti,
                 Option(Option::IsAscii::Binary, Option::Compressed::Uncompressed)),
      WriteCloud(cloud_dir, "binary_compressed.pcd", kitti,
                 Option(Option::IsAscii::Binary, Option::Compressed::Compressed)),
      WriteCloud(cloud_dir, "binary.ply", kitti,
                 Option(Option::IsAscii::Binary, Option::Compressed::Uncompressed))};
  for (const fs::path& path : clouds) {
    const std::string label = path.stem().string() + path.extension().string();
    benchmark::RegisterBenchmark(("CloudFile/pgff/" + label).c_str(), BM_ReadCloudFile, &path)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("CloudFile/open3d/" + label).c_str(), BM_Open3dReadPointCloud, &path)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(cloud_dir);
  fs::remove_all(kitti_dir);
  fs::remove_all(nclt_dir);
  return 0;
}
