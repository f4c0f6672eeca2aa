// Per-frame odometry time (issue 4: <= 20 ms per HDL-64E frame on 2 threads, with the per-module
// breakdown; issue 5: PGFF weighting <= 10 % of the frame and total within +5 % of uniform).
//
// A simulated mixed-world walk (HDL-64E or HDL-32E, 3DM-GX3-25 IMU, sweep distortion on) is simulated once
// into memory; each benchmark iteration runs the odometry over all its frames from a fresh start, with the
// built-in sensor preset and the method's configuration exactly as `pgff run` builds them. Time is the
// wall time of the frames after the first kWarmUpFrames (IMU initialisation and the first map), reported
// per frame; the counters are medians over those frames of the frame's own module timers (FrameDiagnostics,
// the same numbers as frames.csv), and cpu_ms the median process CPU time per frame. Arguments: threads
// (TBB max_allowed_parallelism).
//
//   build/benchmarks/bench_odometry --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pgff/app/config_loader.h"
#include "pgff/features/consensus.h"
#include "pgff/features/pgff_weighting.h"
#include "pgff/features/surprise.h"
#include "pgff/features/surprise_map.h"
#include "pgff/odometry/lio.h"
#include "pgff/pipeline/odometry_setup.h"
#include "pgff/sim/sequence.h"

namespace pgff {
namespace {

constexpr std::size_t kWarmUpFrames = 10;

struct RecordedFrame {
  Scan scan;
  ImuSamples imu;
};

struct Recording {
  Eigen::Isometry3d T_imu_lidar;
  std::vector<RecordedFrame> frames;
};

const Recording& SimulatedWalk(const std::string& sensor) {
  static std::map<std::string, Recording> cache;
  auto it = cache.find(sensor);
  if (it != cache.end()) return it->second;
  sim::SimulationParams sp;
  sp.world = "mixed";
  sp.sensor = sensor;
  sp.duration_s = 4.0;
  sp.seed = 1;
  sp.lidar.threads = 2;
  sim::SequenceSimulator simulator(sp);
  Recording r;
  r.T_imu_lidar = sp.T_imu_lidar();
  const auto& imu = simulator.imu().samples;
  std::size_t next_imu = 0;
  for (std::size_t i = 0; i < simulator.NumFrames(); ++i) {
    RecordedFrame f;
    f.scan = simulator.SimulateFrame(i);
    while (next_imu < imu.size() && imu[next_imu].stamp_ns <= f.scan.EndStampNs())
      f.imu.push_back(imu[next_imu++]);
    r.frames.push_back(std::move(f));
  }
  return cache.emplace(sensor, std::move(r)).first->second;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// CPU time of the whole process (every thread), ms: less sensitive than wall time to other jobs on a shared
// machine; at threads:1 it is the frame's own work, at 2 it includes TBB's worker spinning.
double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// The configuration `pgff run --method METHOD` builds for the sensor. pgff is the default weighting
// (surprise from descriptors cached in the map, consensus on the plane met at the prior); pgff-knn: pgff
// with examples/config/paper-literal.yaml (eq 3 from the k nearest scan points, eq 12 searched per particle
// through the planes reused from the prior); pgff-literal: pgff-knn with a plane search per particle and
// point, consensus.reuse_prior_planes = false; pgff-map-search: the default surprise with the searched
// consensus (consensus.correspondence_at_prior = false); pgff-lightweight: pgff with
// examples/config/lightweight.yaml, as `--config` would apply it; pgff-nodeg: pgff with degeneracy.mode =
// off, the paper's update, to price the degeneracy-aware information of issue 22.
PgffConfig ConfigFor(const std::string& sensor, const std::string& method) {
  PgffConfig config;
  ApplyPreset(sensor, config);
  config.run.method = OdometryMethod::kPgff;
  if (method == "pgff-lightweight") {
    ApplyConfigFile(PGFF_SOURCE_DIR "/examples/config/lightweight.yaml", config);
  } else if (method == "pgff-knn" || method == "pgff-literal") {
    ApplyConfigFile(PGFF_SOURCE_DIR "/examples/config/paper-literal.yaml", config);
    config.consensus.reuse_prior_planes = method == "pgff-knn";
  } else if (method == "pgff-map-search") {
    config.consensus.correspondence_at_prior = false;
  } else if (method == "pgff-nodeg") {
    config.degeneracy.mode = DegeneracyMode::kOff;
  } else {
    config.run.method = ParseSpellingOrThrow<OdometryMethod>(method, "method");
  }
  return config;
}

// Process CPU ms of each frame after the warm-up, one pass over the walk.
std::vector<double> FrameCpuMs(const Recording& recording, const PgffConfig& config) {
  LioOdometry lio(MakeLioParams(config), recording.T_imu_lidar, MakeWeighting(config));
  std::vector<double> cpu_ms;
  for (std::size_t i = 0; i < recording.frames.size(); ++i) {
    const double cpu0_ms = ProcessCpuMs();
    const LioFrameOutput out = lio.ProcessFrame(recording.frames[i].scan, recording.frames[i].imu, i);
    if (i >= kWarmUpFrames && out.has_pose) cpu_ms.push_back(ProcessCpuMs() - cpu0_ms);
  }
  return cpu_ms;
}

// uniform, pgff, pgff-knn, pgff-literal, pgff-map-search, pgff-lightweight and pgff-nodeg in turn within each
// iteration, so that they see the same load on a shared machine: counters are each method's median process
// CPU ms per frame and the ratios to uniform (the issue 22 target: pgff <= 1.10x). Time is uniform's wall
// time per frame.
void BM_MethodsPaired(benchmark::State& state, const std::string& sensor) {
  const Recording& recording = SimulatedWalk(sensor);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  const std::vector<std::string> methods = {
      "uniform", "pgff", "pgff-knn", "pgff-literal", "pgff-map-search", "pgff-lightweight", "pgff-nodeg"};
  std::map<std::string, std::vector<double>> cpu_ms;
  for (auto _ : state) {
    for (const std::string& method : methods) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<double> frames = FrameCpuMs(recording, ConfigFor(sensor, method));
      if (method == "uniform") {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        state.SetIterationTime(s / recording.frames.size());
      }
      cpu_ms[method].insert(cpu_ms[method].end(), frames.begin(), frames.end());
    }
  }
  for (const std::string& method : methods) state.counters[method + "_cpu_ms"] = Median(cpu_ms[method]);
  state.counters["pgff_ratio"] = state.counters["pgff_cpu_ms"] / state.counters["uniform_cpu_ms"];
  state.counters["lightweight_ratio"] =
      state.counters["pgff-lightweight_cpu_ms"] / state.counters["uniform_cpu_ms"];
  state.counters["literal_ratio"] = state.counters["pgff-literal_cpu_ms"] / state.counters["uniform_cpu_ms"];
  state.counters["knn_ratio"] = state.counters["pgff-knn_cpu_ms"] / state.counters["uniform_cpu_ms"];
  state.counters["map_search_ratio"] =
      state.counters["pgff-map-search_cpu_ms"] / state.counters["uniform_cpu_ms"];
  state.counters["nodeg_ratio"] = state.counters["pgff-nodeg_cpu_ms"] / state.counters["uniform_cpu_ms"];
}

void BM_OdometryFrame(benchmark::State& state, const std::string& sensor, const std::string& method) {
  const Recording& recording = SimulatedWalk(sensor);
  const PgffConfig config = ConfigFor(sensor, method);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  std::map<std::string, std::vector<double>> module_ms;
  std::vector<double> raw_points, iterations, cpu_ms;
  for (auto _ : state) {
    std::unique_ptr<PointWeighting> weighting = MakeWeighting(config);
    const auto* pgff = dynamic_cast<const PgffWeighting*>(weighting.get());
    LioOdometry lio(MakeLioParams(config), recording.T_imu_lidar, std::move(weighting));
    double timed_s = 0.0;
    std::size_t timed_frames = 0;
    for (std::size_t i = 0; i < recording.frames.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const double cpu0_ms = ProcessCpuMs();
      const LioFrameOutput out = lio.ProcessFrame(recording.frames[i].scan, recording.frames[i].imu, i);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double frame_cpu_ms = ProcessCpuMs() - cpu0_ms;
      if (i < kWarmUpFrames || !out.has_pose) continue;
      timed_s += dt;
      ++timed_frames;
      const ModuleTimesMs& t = out.diagnostics.ms;
      module_ms["imu_ms"].push_back(t.imu);
      module_ms["preprocess_ms"].push_back(t.preprocess);
      module_ms["weights_ms"].push_back(t.weights);
      module_ms["update_ms"].push_back(t.update);
      module_ms["map_ms"].push_back(t.map);
      module_ms["total_ms"].push_back(t.total);
      raw_points.push_back(static_cast<double>(out.diagnostics.points_in));
      cpu_ms.push_back(frame_cpu_ms);
      iterations.push_back(out.diagnostics.iterations);
      if (pgff != nullptr && config.surprise.neighbourhood == SurpriseNeighbourhood::kMap) {
        const MapSurpriseStats& m = pgff->LastMapSurpriseStats();
        module_ms["map_descriptors"].push_back(static_cast<double>(m.computed_descriptors));
        module_ms["map_surprise_computed"].push_back(static_cast<double>(m.computed_surprise));
        module_ms["map_queried_voxels"].push_back(static_cast<double>(m.queried_voxels));
        module_ms["map_outside_voxels"].push_back(
            static_cast<double>(pgff->LastSurprise().points_outside_map_voxels));
        module_ms["map_unknown_points"].push_back(
            static_cast<double>(pgff->LastSurprise().points_without_neighbours));
      }
    }
    state.SetIterationTime(timed_s / std::max<std::size_t>(1, timed_frames));  // per frame
  }
  for (const auto& [name, values] : module_ms) state.counters[name] = Median(values);
  state.counters["raw_points"] = Median(raw_points);
  state.counters["cpu_ms"] = Median(cpu_ms);
  // Means too: a run's throughput is its mean frame time, which the medians hide the spikes of.
  state.counters["weights_mean_ms"] = Mean(module_ms["weights_ms"]);
  state.counters["cpu_mean_ms"] = Mean(cpu_ms);
  double sum_iterations = 0.0;
  for (double x : iterations) sum_iterations += x;
  state.counters["mean_iterations"] = sum_iterations / std::max<std::size_t>(1, iterations.size());
  const double total = state.counters["total_ms"];
  state.counters["weights_share"] = total > 0.0 ? state.counters["weights_ms"] / total : 0.0;
}

// The update's plane fits alone (issue 4: the update dominates the frame): the local map after 30 frames
// of the HDL-64E walk, rebuilt with the benchmark's knn and max_neighbour_distance_m, queried at the next
// frame's registration points placed at its estimated pose. One thread; time per frame of queries.
void BM_FitPlanesOneFrame(benchmark::State& state) {
  const Recording& recording = SimulatedWalk("hdl64");
  PgffConfig config;
  ApplyPreset("hdl64", config);
  config.run.method = OdometryMethod::kUniform;
  LioOdometry lio(MakeLioParams(config), recording.T_imu_lidar, nullptr);
  std::vector<Eigen::Vector3d> queries_world;
  for (std::size_t i = 0; i <= 30 && i < recording.frames.size(); ++i) {
    const LioFrameOutput out = lio.ProcessFrame(recording.frames[i].scan, recording.frames[i].imu, i);
    if (i < 30) continue;
    const Eigen::Isometry3d T_world_lidar = out.state.T_world_imu() * recording.T_imu_lidar;
    for (std::size_t k : out.registration_indices) {
      queries_world.push_back(T_world_lidar * out.deskewed_scan.points_lidar[k].cast<double>());
    }
  }
  LocalMapParams map_params = config.local_map;
  map_params.knn = static_cast<int>(state.range(0));
  map_params.max_neighbour_distance_m = state.range(1) / 100.0;
  map_params.max_points_per_voxel = std::max(map_params.max_points_per_voxel, map_params.knn);
  LocalMap map(map_params);
  map.Insert(lio.map().Points());
  int valid = 0;
  for (auto _ : state) {
    valid = 0;
    for (const Eigen::Vector3d& q : queries_world)
      valid += map.FitPlane(q, config.iekf.plane_threshold_m).valid ? 1 : 0;
  }
  state.counters["queries"] = static_cast<double>(queries_world.size());
  state.counters["valid_share"] = static_cast<double>(valid) / std::max<std::size_t>(1, queries_world.size());
}
BENCHMARK(BM_FitPlanesOneFrame)
    ->ArgNames({"knn", "max_cm"})
    ->Args({10, 224})
    ->Args({10, 150})
    ->Args({10, 100})
    ->Args({5, 224})
    ->Unit(benchmark::kMillisecond);

// The two halves of the PGFF weighting on one HDL-64E frame (frame 30 of the walk, at its prior): the
// surprise (eqs 3-10) and the particle consensus (eqs 11-17) with the default lazy share. Threads as above.
struct WeightingFrame {
  std::vector<Eigen::Vector3d> points_imu;
  NavState prior;
  state::Cov P_prior;
  std::unique_ptr<LioOdometry> lio;  // owns the local map of frames 0-29
};

const WeightingFrame& Frame30() {
  static const WeightingFrame frame = [] {
    const Recording& recording = SimulatedWalk("hdl64");
    PgffConfig config;
    ApplyPreset("hdl64", config);
    config.run.method = OdometryMethod::kUniform;
    WeightingFrame f;
    f.lio = std::make_unique<LioOdometry>(MakeLioParams(config), recording.T_imu_lidar, nullptr);
    LioFrameOutput out;
    for (std::size_t i = 0; i < 30; ++i)
      out = f.lio->ProcessFrame(recording.frames[i].scan, recording.frames[i].imu, i);
    // Frame 30's points at frame 29's posterior: the prior of a constant pose is close enough for timing.
    const LioFrameOutput next = [&] {
      LioOdometry copy(MakeLioParams(config), recording.T_imu_lidar, nullptr);
      LioFrameOutput o;
      for (std::size_t i = 0; i <= 30; ++i)
        o = copy.ProcessFrame(recording.frames[i].scan, recording.frames[i].imu, i);
      return o;
    }();
    for (std::size_t k : next.registration_indices) {
      f.points_imu.push_back(recording.T_imu_lidar * next.deskewed_scan.points_lidar[k].cast<double>());
    }
    f.prior = out.state;
    f.P_prior = out.covariance;
    return f;
  }();
  return frame;
}

// neighbourhood: 0 knn (eq 3), 1 cells.
void BM_SurpriseOneFrame(benchmark::State& state) {
  const WeightingFrame& f = Frame30();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  SurpriseParams params;
  params.neighbourhood = state.range(1) == 0 ? SurpriseNeighbourhood::kKnn : SurpriseNeighbourhood::kCells;
  std::size_t isolated = 0;
  for (auto _ : state) {
    const SurpriseResult r = ComputeSurprise(f.points_imu, params);
    isolated = r.points_without_neighbours;
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(f.points_imu.size());
  state.counters["without_neighbours"] = static_cast<double>(isolated);
}
BENCHMARK(BM_SurpriseOneFrame)
    ->ArgNames({"threads", "neighbourhood"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// neighbourhood = map on frame 30 at its prior: warm 0 starts each iteration from an empty cache (every
// descriptor computed: the first frame, or a map that changed everywhere), warm 1 reuses the cache of the
// previous iteration on the same map (per point lookups only: the floor).
void BM_MapSurpriseOneFrame(benchmark::State& state) {
  const WeightingFrame& f = Frame30();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  SurpriseParams params;
  params.neighbourhood = SurpriseNeighbourhood::kMap;
  MapSurprise cache(params);
  const LocalMap& map = f.lio->map();
  SurpriseResult r = cache.Compute(f.points_imu, f.prior.R_world_imu, f.prior.p_world_imu, map, true);
  for (auto _ : state) {
    if (state.range(1) == 0) cache.Clear();
    r = cache.Compute(f.points_imu, f.prior.R_world_imu, f.prior.p_world_imu, map, true);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(f.points_imu.size());
  state.counters["without_neighbours"] = static_cast<double>(r.points_without_neighbours);
  state.counters["outside_map_voxels"] = static_cast<double>(r.points_outside_map_voxels);
  state.counters["descriptors"] = static_cast<double>(cache.LastStats().computed_descriptors);
  state.counters["queried_voxels"] = static_cast<double>(cache.LastStats().queried_voxels);
}
BENCHMARK(BM_MapSurpriseOneFrame)
    ->ArgNames({"threads", "warm"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// correspondence: 0 searched per particle (through the reused prior planes), 1 fixed at the prior (the
// default). The lazy mask comes from the k-NN surprise of the scan.
void BM_ConsensusOneFrame(benchmark::State& state) {
  const WeightingFrame& f = Frame30();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  ConsensusParams params;
  params.correspondence_at_prior = state.range(1) == 1;
  SurpriseParams surprise_params;
  surprise_params.neighbourhood = SurpriseNeighbourhood::kKnn;
  const SurpriseResult surprise = ComputeSurprise(f.points_imu, surprise_params);
  PgffWeighting weighting(surprise_params, params, 1);
  const std::vector<bool> evaluate = weighting.LazyMask(surprise.surprise);
  ParticleConsensus consensus(params, 1);
  const PoseCovariance Sigma = f.P_prior.topLeftCorner<6, 6>();
  int particles = 0;
  for (auto _ : state) {
    const ConsensusResult r = consensus.Evaluate(f.points_imu, evaluate, f.prior, Sigma, f.lio->map());
    particles = r.num_particles;
  }
  state.counters["particles"] = particles;
  state.counters["evaluated"] = static_cast<double>(std::count(evaluate.begin(), evaluate.end(), true));
}
BENCHMARK(BM_ConsensusOneFrame)
    ->ArgNames({"threads", "correspondence"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void Register() {
  for (const std::string sensor : {"hdl64", "hdl32"}) {
    benchmark::RegisterBenchmark(("BM_MethodsPaired/" + sensor).c_str(), BM_MethodsPaired, sensor)
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  for (const std::string sensor : {"hdl64", "hdl32"}) {
    for (const std::string method : {"uniform", "pgff", "pgff-knn", "pgff-lightweight", "gnc", "pgff-gnc"}) {
      benchmark::RegisterBenchmark(("BM_OdometryFrame/" + sensor + "/" + method).c_str(), BM_OdometryFrame,
                                   sensor, method)
          ->ArgName("threads")
          ->Arg(1)
          ->Arg(2)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(2);
    }
  }
}

}  // namespace
}  // namespace pgff

int main(int argc, char** argv) {
  pgff::Register();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
