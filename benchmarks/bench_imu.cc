// Speed of the IMU module per LiDAR frame: forward propagation of state and covariance through one 10 Hz
// sweep of IMU samples, and the backward-propagation deskew of HDL-64E- and HDL-32E-sized sweeps.
// Synthetic inputs (a constant twist), built outside the timed loops.
#include <benchmark/benchmark.h>

#include <cmath>

#include "pgff/imu/deskew.h"
#include "pgff/imu/propagation.h"
#include "pgff/lie/so3.h"

namespace {

using namespace pgff;

constexpr TimeNs kStartNs = 1'600'000'000'000'000'000;

/// Samples of a platform turning at 0.5 rad/s while accelerating, at rate_hz over [0, duration].
ImuSamples TurningImu(double rate_hz, double duration_s) {
  ImuSamples samples;
  const int n = static_cast<int>(std::round(rate_hz * duration_s)) + 1;
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.stamp_ns = kStartNs + SecondsToNs(k / rate_hz);
    s.gyro_rad_s = Eigen::Vector3d(0.01, -0.02, 0.5);
    s.accel_mps2 = Eigen::Vector3d(0.3, 0.1, 9.81);
    samples.push_back(s);
  }
  return samples;
}

void BM_PropagateOneSweep(benchmark::State& state) {
  const double rate_hz = static_cast<double>(state.range(0));
  const ImuSamples samples = TurningImu(rate_hz, 0.1);
  NavState start;
  start.stamp_ns = kStartNs;
  const state::Cov P = state::Cov::Identity() * 1e-4;
  for (auto _ : state) {
    const PropagationResult r = Propagate(start, P, samples, kStartNs + 100'000'000, ImuParams{});
    benchmark::DoNotOptimize(r.P(0, 0));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(samples.size()));
}
BENCHMARK(BM_PropagateOneSweep)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMicrosecond);

/// A sweep of num_points points on a 20 m cylinder, times spread over 0.1 s in firing order, lasers_per_time
/// consecutive points sharing one time (a Velodyne firing; 1 = every point its own time, as after azimuth
/// synthesis).
Scan SyntheticSweep(int num_points, int lasers_per_time) {
  Scan scan;
  scan.start_stamp_ns = kStartNs;
  scan.duration_s = 0.1;
  for (int i = 0; i < num_points; ++i) {
    const double f = static_cast<double>(i - i % lasers_per_time) / num_points;
    const double azimuth = M_PI - 2.0 * M_PI * f;
    scan.points_lidar.emplace_back(20.f * std::cos(azimuth), 20.f * std::sin(azimuth), 0.5f);
    scan.time_offset_s.push_back(static_cast<float>(0.1 * f));
  }
  return scan;
}

void BM_DeskewSweep(benchmark::State& state) {
  const Scan sweep = SyntheticSweep(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  NavState start;
  start.stamp_ns = kStartNs;
  const PropagationResult r =
      Propagate(start, state::Cov::Zero(), TurningImu(200.0, 0.2), kStartNs + 100'000'000, ImuParams{});
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  T_imu_lidar.translation() = Eigen::Vector3d(0.0, 0.0, 0.28);
  for (auto _ : state) {
    state.PauseTiming();
    Scan scan = sweep;
    state.ResumeTiming();
    const DeskewStats stats = DeskewToScanEnd(scan, r.poses, T_imu_lidar, kStartNs + 100'000'000);
    benchmark::DoNotOptimize(stats.max_correction_m);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
// HDL-64E-like (~64k raw points) and HDL-32E-like (~35k) sweeps; distinct times or one per firing.
BENCHMARK(BM_DeskewSweep)
    ->Args({64000, 1})
    ->Args({64000, 64})
    ->Args({35000, 1})
    ->Args({35000, 32})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
