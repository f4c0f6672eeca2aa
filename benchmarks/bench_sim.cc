// Speed of the simulator (issue 3: "at least 20 HDL-32E scans per second on 2 cores; report the figure") and
// of its ray casting against Open3D 0.16's RaycastingScene (issue 3: "Embree 3 directly or via Open3D's
// RaycastingScene, whichever measures faster").
//
// World: the open world of seed 1 (default parameters, no moving objects: the static scene the figure
// is about), walked with an HDL-32E at 10 Hz. BM_SimulateScan is the whole sweep as `pgff simulate` computes
// it (poses per firing, ray casting, detection and noise, compaction); frames cycle over the middle of the
// route. BM_CastRays_* cast the same rays, those of one sweep (69,504, each from the LiDAR pose at its firing
// time), with our RayCaster (Embree 3 directly, one rtcIntersect1 per ray, parallel over firings as the
// simulator does) and with open3d::t::geometry::RaycastingScene::CastRays on an (N, 6) Float32 tensor.
// Both run on 1 and 2 threads; read the medians of the default 5 repetitions (real time).
#include <benchmark/benchmark.h>
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

#include "pgff/sim/lidar_sim.h"
#include "pgff/sim/raycaster.h"
#include "pgff/sim/sequence.h"

namespace {

using pgff::sim::SequenceSimulator;
using pgff::sim::SimulationParams;

constexpr std::size_t kFirstFrame = 100;  // clear of the rest at the start of the route
constexpr std::size_t kNumFrames = 50;

SimulationParams OpenWorldHdl32(int threads) {
  SimulationParams p;
  p.world = "open";
  p.sensor = "hdl32";
  p.seed = 1;
  p.lidar.threads = threads;
  return p;
}

SequenceSimulator& Simulator(int threads) {
  static std::map<int, std::unique_ptr<SequenceSimulator>> simulators;
  auto& s = simulators[threads];
  if (!s) s = std::make_unique<SequenceSimulator>(OpenWorldHdl32(threads));
  return *s;
}

void BM_SimulateScan(benchmark::State& state) {
  SequenceSimulator& simulator = Simulator(static_cast<int>(state.range(0)));
  std::size_t frame = 0, points = 0;
  for (auto _ : state) {
    const pgff::Scan scan = simulator.SimulateFrame(kFirstFrame + frame++ % kNumFrames);
    points += scan.Size();
    benchmark::DoNotOptimize(scan.points_lidar.data());
  }
  const double rays = static_cast<double>(simulator.lidar_model().PointsPerRevolution());
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] =
      benchmark::Counter(rays * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimulateScan)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMillisecond);

// The rays of one sweep in the world frame, firing by firing as SimulateScan casts them.
struct Sweep {
  std::vector<Eigen::Vector3f> origins, dirs;
  int rings = 0;
  float min_range_m = 0.f, max_range_m = 0.f;
};

const Sweep& TheSweep() {
  static const Sweep sweep = [] {
    SequenceSimulator& simulator = Simulator(1);
    const pgff::sim::LidarModel& model = simulator.lidar_model();
    Sweep s;
    s.rings = model.NumRings();
    s.min_range_m = static_cast<float>(model.min_range_m);
    s.max_range_m = static_cast<float>(model.max_range_m);
    const double t0 = simulator.ScanStartTime(kFirstFrame);
    for (int k = 0; k < model.firings_per_revolution; ++k) {
      const double t = t0 + model.SweepDurationS() * k / model.firings_per_revolution;
      const Eigen::Isometry3f T =
          (simulator.trajectory().Evaluate(t).T_world_body() * simulator.params().T_imu_lidar())
              .cast<float>();
      for (int ring = 0; ring < s.rings; ++ring) {
        s.origins.push_back(T.translation());
        s.dirs.push_back(T.linear() * pgff::sim::BeamDirectionLidar(model, ring, k));
      }
    }
    return s;
  }();
  return sweep;
}

void BM_CastRays_EmbreeDirect(benchmark::State& state) {
  const Sweep& sweep = TheSweep();
  const pgff::sim::RayCaster caster(Simulator(1).world());
  const int firings = static_cast<int>(sweep.dirs.size()) / sweep.rings;
  std::vector<float> range(sweep.dirs.size());
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(0, firings, [&](int k) {
        for (int r = 0; r < sweep.rings; ++r) {
          const std::size_t i = static_cast<std::size_t>(k) * sweep.rings + r;
          range[i] =
              caster.CastOne(sweep.origins[i], sweep.dirs[i], sweep.min_range_m, sweep.max_range_m).range_m;
        }
      });
    });
    benchmark::DoNotOptimize(range.data());
  }
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(sweep.dirs.size() * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastRays_EmbreeDirect)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_CastRays_Open3dRaycastingScene(benchmark::State& state) {
  namespace core = open3d::core;
  const Sweep& sweep = TheSweep();
  const pgff::sim::TriangleMesh& mesh = Simulator(1).world().mesh;
  const int threads = static_cast<int>(state.range(0));
  core::Tensor vertices({static_cast<int64_t>(mesh.vertices.size()), 3}, core::Float32);
  core::Tensor triangles({static_cast<int64_t>(mesh.triangles.size()), 3}, core::UInt32);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) vertices.GetDataPtr<float>()[3 * i + c] = mesh.vertices[i][c];
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      triangles.GetDataPtr<uint32_t>()[3 * i + c] = static_cast<uint32_t>(mesh.triangles[i][c]);
  }
  open3d::t::geometry::RaycastingScene scene(threads);
  scene.AddTriangles(vertices, triangles);
  core::Tensor rays({static_cast<int64_t>(sweep.dirs.size()), 6}, core::Float32);
  float* ray = rays.GetDataPtr<float>();
  for (std::size_t i = 0; i < sweep.dirs.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      ray[6 * i + c] = sweep.origins[i][c];
      ray[6 * i + 3 + c] = sweep.dirs[i][c];
    }
  }
  // Same rays, same answers: count the hits that agree with ours within 1 mm (all should, bar the few rays
  // that start inside min_range_m of a surface).
  const auto check = scene.CastRays(rays, threads);
  const float* t_hit = check.at("t_hit").GetDataPtr<float>();
  const pgff::sim::RayCaster caster(Simulator(1).world());
  std::size_t agree = 0;
  for (std::size_t i = 0; i < sweep.dirs.size(); ++i) {
    const pgff::sim::RayHit ours =
        caster.CastOne(sweep.origins[i], sweep.dirs[i], sweep.min_range_m, sweep.max_range_m);
    const bool theirs =
        std::isfinite(t_hit[i]) && t_hit[i] >= sweep.min_range_m && t_hit[i] <= sweep.max_range_m;
    agree += ours.hit == theirs && (!ours.hit || std::abs(ours.range_m - t_hit[i]) < 1e-3f);
  }
  for (auto _ : state) {
    auto result = scene.CastRays(rays, threads);
    benchmark::DoNotOptimize(result.at("t_hit").GetDataPtr<float>());
  }
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(sweep.dirs.size() * state.iterations()), benchmark::Counter::kIsRate);
  state.counters["agree_frac"] = static_cast<double>(agree) / static_cast<double>(sweep.dirs.size());
}
BENCHMARK(BM_CastRays_Open3dRaycastingScene)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
