// Speed and memory of the global map and the PLY export (issue 6: "the global map export of a 3000-frame
// run").
//
// Data: 3000 keyframes 1 m apart on a 3 km circle (radius 477 m), each a keyframe scan of 5000 points in
// the body frame: 60 % ground (z = -1.8 m, r 2..40 m), 40 % two facades 12 m either side (z -1.8..8 m),
// with every channel present (intensity, time, weight, surprise, consensus) as in a PGFF run. The map is
// built at 0.1 m (unbounded, and bounded to 2M points so that it coarsens); the PLY of the 0.1 m map is
// written to and read back from the temp folder. Single repetitions: each build handles 15M points.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "pgff/graph/keyframes.h"
#include "pgff/mapping/global_map.h"
#include "pgff/results/ply.h"

namespace {

constexpr int kKeyframes = 3000;
constexpr int kPointsPerKeyframe = 5000;

struct Run {
  std::vector<pgff::KeyframeScan> scans;
  std::vector<Eigen::Isometry3d> poses;
};

pgff::KeyframeScan SyntheticKeyframe(std::mt19937& rng, int k) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  pgff::KeyframeScan s;
  s.start_stamp_ns = static_cast<pgff::TimeNs>(k) * 100'000'000;
  for (int i = 0; i < kPointsPerKeyframe; ++i) {
    float x, y, z;
    if (u(rng) < 0.6f) {
      const float r = 2.0f + 38.0f * u(rng), a = 2.0f * std::numbers::pi_v<float> * u(rng);
      x = r * std::cos(a), y = r * std::sin(a), z = -1.8f + 0.02f * (u(rng) - 0.5f);
    } else {
      x = 80.0f * (u(rng) - 0.5f), y = u(rng) < 0.5f ? -12.0f : 12.0f, z = -1.8f + 9.8f * u(rng);
    }
    s.x.push_back(x), s.y.push_back(y), s.z.push_back(z);
    s.intensity.push_back(255.0f * u(rng));
    s.time_offset_s.push_back(0.1f * u(rng));
    s.weight.push_back(u(rng));
    s.surprise.push_back(u(rng));
    s.consensus.push_back(u(rng));
  }
  return s;
}

const Run& TheRun() {
  static const Run run = [] {
    Run r;
    std::mt19937 rng(1);
    const double radius = kKeyframes / (2.0 * std::numbers::pi);
    for (int k = 0; k < kKeyframes; ++k) {
      const double a = static_cast<double>(k) / radius;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(radius * std::sin(a), radius * (1.0 - std::cos(a)), 0.0);
      T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix();
      r.poses.push_back(T);
      r.scans.push_back(SyntheticKeyframe(rng, k));
    }
    return r;
  }();
  return run;
}

void ReportMap(benchmark::State& state, const pgff::GlobalMap& map) {
  const pgff::GlobalMapStats s = map.stats();
  state.counters["points_in"] = static_cast<double>(s.input_points);
  state.counters["voxels"] = static_cast<double>(s.voxels);
  state.counters["voxel_m"] = s.voxel_size_m;
  state.counters["coarsenings"] = s.coarsenings;
  state.counters["MB"] = static_cast<double>(s.bytes) / 1e6;
  state.counters["Mpts/s"] = benchmark::Counter(static_cast<double>(s.input_points) * 1e-6,
                                                benchmark::Counter::kIsIterationInvariantRate);
}

void BM_GlobalMapBuild(benchmark::State& state) {
  const Run& run = TheRun();
  pgff::GlobalMapParams params;
  params.voxel_size_m = 0.1;
  params.max_points = static_cast<int>(state.range(0));
  pgff::GlobalMap map(params);
  for (auto _ : state) {
    map.Build(run.scans, run.poses);
    benchmark::DoNotOptimize(map);
  }
  ReportMap(state, map);
}
BENCHMARK(BM_GlobalMapBuild)->Arg(20'000'000)->Arg(2'000'000)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_GlobalMapToCloud(benchmark::State& state) {
  pgff::GlobalMap map(pgff::GlobalMapParams{});
  map.Build(TheRun().scans, TheRun().poses);
  std::size_t n = 0;
  for (auto _ : state) n = map.ToCloud().Size();
  state.counters["points"] = static_cast<double>(n);
}
BENCHMARK(BM_GlobalMapToCloud)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_PlyWriteRead(benchmark::State& state) {
  pgff::GlobalMap map(pgff::GlobalMapParams{});
  map.Build(TheRun().scans, TheRun().poses);
  const pgff::AttributedCloud cloud = map.ToCloud();
  const std::string path = (std::filesystem::temp_directory_path() / "pgff_bench_map.ply").string();
  const bool read = state.range(0) != 0;
  if (read) pgff::results::WritePly(path, cloud);
  for (auto _ : state) {
    if (read) {
      benchmark::DoNotOptimize(pgff::results::ReadPly(path));
    } else {
      pgff::results::WritePly(path, cloud);
    }
  }
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["points"] = static_cast<double>(cloud.Size());
  state.counters["file_MB"] = mb;
  state.counters["MB/s"] = benchmark::Counter(mb, benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_PlyWriteRead)->ArgName("read")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

/// One keyframe's downsampling: a 100k-point deskewed sweep at 0.2 m, with weights on a 10 % subset.
void BM_MakeKeyframeScan(benchmark::State& state) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-40.0f, 40.0f);
  pgff::Scan scan;
  pgff::PointWeights weights;
  std::vector<std::size_t> indices;
  for (int i = 0; i < 100'000; ++i) {
    scan.points_lidar.emplace_back(u(rng), u(rng), 0.05f * u(rng));
    scan.intensity.push_back(1.0f);
    scan.time_offset_s.push_back(1e-6f * static_cast<float>(i));
    if (i % 10 == 0) {
      indices.push_back(static_cast<std::size_t>(i));
      weights.weight.push_back(1.0f), weights.surprise.push_back(0.1f), weights.consensus.push_back(0.9f);
    }
  }
  const pgff::KeyframeScanSource source{&scan, Eigen::Isometry3d::Identity(), &weights, &indices};
  std::size_t kept = 0, bytes = 0;
  for (auto _ : state) {
    const pgff::KeyframeScan kf = pgff::MakeKeyframeScan(source, 0.2);
    kept = kf.Size(), bytes = kf.BytesUsed();
  }
  state.counters["kept"] = static_cast<double>(kept);
  state.counters["KB"] = static_cast<double>(bytes) / 1e3;
}
BENCHMARK(BM_MakeKeyframeScan)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
