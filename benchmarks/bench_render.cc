// Headless rendering speed (issue 8): a 1-million-point map at 1920x1080 (OSMesa llvmpipe), with and
// without 2x supersampling, and a full report (every figure + report.html) of a synthetic 1000-frame run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "../tests/render/synthetic_results.h"
#include "pgff/render/camera.h"
#include "pgff/render/colormap.h"
#include "pgff/render/gl_renderer.h"
#include "pgff/render/report.h"

namespace {

using pgff::render::Rgba8;

struct MapData {
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgba8> colors;
};

// A street-like map: ground plus building walls, 200 m x 200 m, coloured by height.
const MapData& MillionPoints() {
  static const MapData data = [] {
    MapData d;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<float> z;
    for (int i = 0; i < 1'000'000; ++i) {
      const bool wall = u(rng) < 0.5f;
      const float x = 200.f * u(rng) - 100.f;
      float y = 200.f * u(rng) - 100.f;
      float h = 0.1f * u(rng);
      if (wall) {
        y = std::round(y / 20.f) * 20.f + 0.2f * u(rng);
        h = 12.f * u(rng);
      }
      d.points.emplace_back(x, y, h);
      z.push_back(h);
    }
    d.colors = pgff::render::ColorizeValues(z, pgff::render::Colormap::kViridis, {0.0, 12.0});
    return d;
  }();
  return data;
}

void BM_RenderMillionPointMap1920x1080(benchmark::State& state) {
  const MapData& map = MillionPoints();
  const int supersample = static_cast<int>(state.range(0));
  pgff::render::Bounds3 bounds;
  bounds.Extend({-100, -100, 0});
  bounds.Extend({100, 100, 12});
  for (auto _ : state) {
    pgff::render::OffscreenRenderer renderer(
        {.width_px = 1920, .height_px = 1080, .supersample = supersample});
    renderer.SetCamera(pgff::render::TopViewCamera(pgff::render::FitTopView(bounds, 1920, 1080), 1920, 1080));
    renderer.Clear();
    renderer.DrawPoints(map.points, map.colors, 1.5f);
    pgff::render::Image image = renderer.Read();
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["points"] = static_cast<double>(map.points.size());
}
BENCHMARK(BM_RenderMillionPointMap1920x1080)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReportOf1000FrameRun(benchmark::State& state) {
  const std::filesystem::path dir = pgff::render::testing::FreshDir("bench_report");
  pgff::render::testing::WriteSyntheticResults(
      dir, {.frames = 1000, .map_points = 1'000'000, .snapshot_points = 60'000});
  pgff::render::ReportOptions options;
  options.quiet = true;
  for (auto _ : state) {
    const pgff::render::ReportSummary summary = pgff::render::WriteReport(dir, options);
    benchmark::DoNotOptimize(summary.figures.size());
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReportOf1000FrameRun)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
