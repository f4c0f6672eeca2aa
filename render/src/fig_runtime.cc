// Runtime figure (paper Table 8 / Fig. 10): per-module time per frame (stacked), a table of the module
// times and the histogram of IEKF iterations.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "figure_common.h"

namespace pgff::render::detail {

namespace {

struct Module {
  const char* column;
  const char* label;
  Rgba8 color;
};

constexpr Module kModules[] = {{"ms_imu", "IMU + deskew", {31, 119, 180, 255}},
                               {"ms_preprocess", "preprocess", {255, 127, 14, 255}},
                               {"ms_weights", "PGFF weights", {44, 160, 44, 255}},
                               {"ms_update", "IEKF update", {214, 39, 40, 255}},
                               {"ms_map", "map update", {148, 103, 189, 255}}};

double Percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1) + 0.5)];
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  std::size_t n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n ? s / n : std::nan("");
}

// Frames in bins of per_bin (the last bin may be short) so that bars stay at least 3 px wide.
struct FrameBins {
  std::size_t rows = 0, count = 0, per_bin = 1;
  std::vector<double> lefts, rights;

  explicit FrameBins(std::size_t frame_rows)
      : rows(frame_rows),
        count(std::min<std::size_t>(frame_rows, 300)),
        per_bin((frame_rows + count - 1) / count) {
    for (std::size_t b = 0; b < count; ++b) {
      lefts.push_back(static_cast<double>(b * per_bin));
      rights.push_back(static_cast<double>(std::min(rows, (b + 1) * per_bin)));
    }
  }

  /// Mean of the finite values in each bin (0 for a bin without any).
  std::vector<double> Means(const std::vector<double>& v) const {
    std::vector<double> out_v(count, 0.0);
    for (std::size_t b = 0; b < count; ++b) {
      double s = 0;
      std::size_t n = 0;
      for (std::size_t i = b * per_bin; i < std::min(rows, (b + 1) * per_bin); ++i) {
        if (std::isfinite(v[i])) {
          s += v[i];
          ++n;
        }
      }
      out_v[b] = n ? s / n : 0.0;
    }
    return out_v;
  }
};

// (a) stacked bars of the module times; what the modules do not account for is "other".
void DrawStackedTimes(Canvas& canvas, const Rect& a, const results::FramesTable& f, const FrameBins& bins,
                      const std::vector<double>& total) {
  canvas.PanelLabel(a, 0, fmt::format("time per module (mean of {} frames per bar)", bins.per_bin));
  const std::vector<double> total_b = bins.Means(total);
  // Headroom for the legend above the bars.
  const double y_max = std::max(1.0, *std::max_element(total_b.begin(), total_b.end()) * 1.4);
  PlotAxes pa(canvas, a, {0.0, static_cast<double>(f.rows)}, {0.0, y_max}, "frame", "time [ms]");
  pa.DrawFrame();
  std::vector<LegendEntry> legend;
  std::vector<double> bottoms(bins.count, 0.0);
  for (const Module& m : kModules) {
    if (!f.Has(m.column)) continue;
    const std::vector<double> v = bins.Means(f.Column(m.column));
    pa.Bars(bins.lefts, bins.rights, v, m.color, bottoms);
    for (std::size_t b = 0; b < bins.count; ++b) bottoms[b] += v[b];
    legend.push_back({m.label, m.color, LegendMark::kBox});
  }
  std::vector<double> other(bins.count);
  for (std::size_t b = 0; b < bins.count; ++b) other[b] = std::max(0.0, total_b[b] - bottoms[b]);
  pa.Bars(bins.lefts, bins.rights, other, {190, 190, 190, 255}, bottoms);
  legend.push_back({"other", {190, 190, 190, 255}, LegendMark::kBox});
  canvas.Legend(pa.data_rect().Right() - 170, pa.data_rect().y + 10, legend);
}

struct SlowestModule {
  std::string label;
  double mean_ms = -1;
};

// One table row: module, mean, median, p95, share of the mean total; returns the mean.
double DrawTimeRow(Canvas& canvas, const double (&col)[5], double y, const std::string& label,
                   const std::vector<double>& v, double mean_total) {
  const double mean = Mean(v);
  const std::string cells[] = {label, fmt::format("{:.2f}", mean), fmt::format("{:.2f}", Percentile(v, 0.5)),
                               fmt::format("{:.2f}", Percentile(v, 0.95)),
                               fmt::format("{:.1f} %", 100.0 * mean / mean_total)};
  for (int c = 0; c < 5; ++c)
    canvas.Text(col[c] + (c ? 70 : 0), y, cells[c], {.size = 13, .align = c ? Align::kRight : Align::kLeft});
  return mean;
}

// (b) table of module times.
SlowestModule DrawTimeTable(Canvas& canvas, const Rect& b, const results::FramesTable& f,
                            const std::vector<double>& total, double mean_total) {
  canvas.PanelLabel(b, 1, "module times [ms]");
  const double col[] = {b.x + 10, b.x + 230, b.x + 330, b.x + 430, b.x + 530};
  double y = b.y + 30;
  const char* heads[] = {"module", "mean", "median", "p95", "share"};
  for (int c = 0; c < 5; ++c)
    canvas.Text(col[c] + (c ? 70 : 0), y, heads[c],
                {.size = 13, .bold = true, .align = c ? Align::kRight : Align::kLeft});
  canvas.Polyline({{b.x, y + 8}, {b.x + 610, y + 8}}, {80, 80, 80, 255}, 1.0);
  SlowestModule slowest;
  for (const Module& m : kModules) {
    if (!f.Has(m.column)) continue;
    y += 26;
    const double mean = DrawTimeRow(canvas, col, y, m.label, f.Column(m.column), mean_total);
    if (mean > slowest.mean_ms) slowest = {m.label, mean};
  }
  canvas.Polyline({{b.x, y + 8}, {b.x + 610, y + 8}}, {80, 80, 80, 255}, 1.0);
  DrawTimeRow(canvas, col, y + 26, "total", total, mean_total);
  return slowest;
}

// (c) histogram of IEKF iterations; returns their mean.
double DrawIterations(Canvas& canvas, const Rect& c, const results::FramesTable& f) {
  canvas.PanelLabel(c, 2, "IEKF iterations per frame");
  std::vector<double> iterations = f.Column("iterations");
  iterations.erase(std::remove_if(iterations.begin(), iterations.end(), [](double v) { return !(v > 0); }),
                   iterations.end());
  const double it_max = iterations.empty() ? 1.0 : *std::max_element(iterations.begin(), iterations.end());
  const Histogram h = MakeHistogram(iterations, static_cast<int>(it_max), 0.5, it_max + 0.5);
  const double h_max = *std::max_element(h.counts.begin(), h.counts.end());
  PlotAxes pc(canvas, c, {0.5, it_max + 0.5}, {0.0, std::max(1.0, h_max * 1.12)}, "iterations", "frames");
  pc.DrawFrame();
  pc.HistogramBars(h, WithAlpha(kEstimateColor, 220));
  if (iterations.empty()) pc.Note("no IEKF updates");
  return Mean(iterations);
}

}  // namespace

FigureResult RenderRuntime(const results::ResultsFolder& folder, const std::filesystem::path& out,
                           const FigureOptions&) {
  const results::FramesTable& f = *folder.frames;
  const std::vector<double> total = f.Column("ms_total");
  const FrameBins bins(f.rows);
  const int width = 1300, height = 1050;
  Canvas canvas(width, height, out);
  const double mean_total = Mean(total);
  const double top =
      canvas.Title("Runtime per frame", fmt::format("{} frames, mean {:.1f} ms per frame ({:.1f} Hz)", f.rows,
                                                    mean_total, 1000.0 / mean_total));
  const Rect a{20, top + 30, width - 40.0, 450};
  DrawStackedTimes(canvas, a, f, bins, total);
  const Rect b{20, a.Bottom() + 50, 620, height - a.Bottom() - 70};
  const SlowestModule slowest = DrawTimeTable(canvas, b, f, total, mean_total);
  const Rect c{680, a.Bottom() + 50, width - 700.0, height - a.Bottom() - 70};
  const double mean_it = DrawIterations(canvas, c, f);
  canvas.Finish();
  return {out, fmt::format(
                   "Time per frame split by module (stacked, {} frames per bar): mean {:.1f} ms per frame; "
                   "the largest share is {} ({:.1f} ms). The table gives mean, median and 95th percentile "
                   "per module; right: IEKF iterations per frame (mean {:.2f}).",
                   bins.per_bin, mean_total, slowest.label, slowest.mean_ms, mean_it)};
}

}  // namespace pgff::render::detail
