// Speed of the trajectory metrics on the evo KITTI 00 files (4541 poses). The files are read once,
// outside the timed loops; without the shared data folder nothing is registered and the binary says so.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "pgff/eval/align.h"
#include "pgff/eval/association.h"
#include "pgff/eval/kitti.h"
#include "pgff/eval/metrics.h"
#include "pgff/common/trajectory_io.h"

namespace {

using namespace pgff::eval;
using pgff::ReadKitti;

struct Data {
  pgff::Trajectory gt;
  pgff::Trajectory est;
};

RpeOptions Metres(double delta_m) {
  RpeOptions options;
  options.delta = delta_m;
  options.delta_unit = DeltaUnit::kMeters;
  return options;
}

void BM_AteSe3AndRpe10m(benchmark::State& state, const Data* data) {
  for (auto _ : state) {
    const Association association = Associate(data->gt, data->est);
    const pgff::Trajectory ref = Subset(data->gt, association.ref_indices);
    const pgff::Trajectory est = Subset(data->est, association.est_indices);
    const AteResult ate = ComputeAte(ref, est, Alignment::kSe3);
    const RpeResult rpe = ComputeRpe(ref, est, Metres(10.0));
    benchmark::DoNotOptimize(ate.statistics.rmse + rpe.translation.rmse);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(data->gt.Size()));
}

void BM_AteSe3(benchmark::State& state, const Data* data) {
  for (auto _ : state)
    benchmark::DoNotOptimize(ComputeAte(data->gt, data->est, Alignment::kSe3).statistics.rmse);
}

void BM_RpeFrames1(benchmark::State& state, const Data* data) {
  for (auto _ : state)
    benchmark::DoNotOptimize(ComputeRpe(data->gt, data->est, RpeOptions{}).translation.rmse);
}

void BM_RpeMetres100AllPairs(benchmark::State& state, const Data* data) {
  RpeOptions options = Metres(100.0);
  options.all_pairs = true;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeRpe(data->gt, data->est, options).translation.rmse);
}

void BM_KittiDevkitSim3(benchmark::State& state, const Data* data) {
  for (auto _ : state) benchmark::DoNotOptimize(EvaluateKitti(data->gt, data->est).t_err_percent);
}

void BM_ReadKitti(benchmark::State& state, const std::filesystem::path* path) {
  for (auto _ : state) benchmark::DoNotOptimize(ReadKitti(*path).Size());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const std::filesystem::path dir = std::filesystem::path(PGFF_SHARED_DATA_DIR) / "trajectories/evo";
  static const std::filesystem::path gt_path = dir / "KITTI_00_gt.txt";
  const std::filesystem::path est_path = dir / "KITTI_00_ORB.txt";
  if (!std::filesystem::exists(gt_path) || !std::filesystem::exists(est_path)) {
    std::printf("bench_eval: skipped, shared data absent (%s)\n", dir.string().c_str());
    return 0;
  }
  static const Data data{ReadKitti(gt_path), ReadKitti(est_path)};
  benchmark::RegisterBenchmark("AteSe3AndRpe10m/kitti00", BM_AteSe3AndRpe10m, &data)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("AteSe3/kitti00", BM_AteSe3, &data)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("RpeFrames1/kitti00", BM_RpeFrames1, &data)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("RpeMetres100AllPairs/kitti00", BM_RpeMetres100AllPairs, &data)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("KittiDevkitSim3/kitti00", BM_KittiDevkitSim3, &data)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("ReadKitti/kitti00_gt", BM_ReadKitti, &gt_path)->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
