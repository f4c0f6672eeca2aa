// Failure figure (paper Fig. 12): the degenerate frames on the trajectory, the condition number over time
// with degenerate spans shaded, and the per-frame mean weight of normal vs degenerate frames.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "figure_common.h"

namespace pgff::render::detail {

namespace {

// The positions of the frames flagged degenerate, and how many were flagged (some may have no pose).
struct DegenerateFrames {
  std::vector<Eigen::Vector3f> positions;
  std::size_t count = 0;
};

DegenerateFrames FindDegenerate(const results::ResultsFolder& folder, const std::vector<double>& degenerate) {
  const results::FramesTable& f = *folder.frames;
  const std::vector<double> index = f.Column("index");
  DegenerateFrames bad;
  for (std::size_t i = 0; i < f.rows; ++i) {
    if (degenerate[i] != 1.0) continue;
    ++bad.count;
    if (auto p = folder.FramePosition(static_cast<long>(index[i]))) bad.positions.push_back(p->cast<float>());
  }
  return bad;
}

// (a) top view.
void DrawTrajectoryPanel(Canvas& canvas, const Rect& a, const std::vector<Eigen::Vector3f>& path,
                         const DegenerateFrames& bad, int supersample) {
  canvas.PanelLabel(a, 0, "trajectory, degenerate frames in red");
  const Bounds3 bounds = BoundsOfAll({&path});
  const double pad = 0.05 * std::max(bounds.Size().x(), bounds.Size().y()) + 0.5;
  PlotAxes pa(canvas, a, {bounds.min.x() - pad, bounds.max.x() + pad},
              {bounds.min.y() - pad, bounds.max.y() + pad}, "x [m]", "y [m]");
  pa.SetEqualAspect();
  DrawTopViewPanel(canvas, pa, supersample, [&](OffscreenRenderer& r) {
    r.DrawLineStrip(path, kEstimateColor, 2.0f);
    r.DrawMarkers(bad.positions, kDegenerateColor, 7.0f);
  });
  pa.DrawFrame(false);
  canvas.ScaleBar(pa.data_rect().x + 20, pa.data_rect().Bottom() - 16,
                  (pa.x_range().max - pa.x_range().min) / pa.data_rect().w);
  canvas.Legend(pa.data_rect().x + 10, pa.data_rect().y + 10,
                {{"trajectory", kEstimateColor}, {"degenerate frame", kDegenerateColor, LegendMark::kDisc}});
}

// (b) condition number over time, degenerate spans shaded.
void DrawConditionPanel(Canvas& canvas, const Rect& b, const results::FramesTable& f,
                        const std::vector<double>& t, const std::vector<double>& degenerate) {
  canvas.PanelLabel(b, 1, "condition number of the update");
  const std::vector<double> cond = f.Column("condition_number");
  AxisRange cr = RangeOf(cond, 0.0);
  cr.min = std::max(cr.min, 1.0);
  cr.max = std::max(cr.max * 1.5, cr.min * 10);
  const bool seconds = f.HasValues("stamp_ns");
  PlotAxes pb(canvas, b, RangeOf(t, 0.01), cr, seconds ? "time [s]" : "frame", "condition number", true);
  for (std::size_t i = 0; i < f.rows; ++i) {
    if (degenerate[i] != 1.0) continue;
    const double dt = i + 1 < f.rows ? t[i + 1] - t[i] : (i > 0 ? t[i] - t[i - 1] : 1.0);
    pb.VSpan(t[i], t[i] + dt, {214, 39, 40, 60});
  }
  pb.DrawFrame();
  pb.Line(t, cond, kEstimateColor, 1.3);
  if (!f.HasValues("condition_number")) pb.Note("no condition numbers in frames.csv");
}

// (c) mean weight histograms, as densities so that the few degenerate frames are comparable with the many
// normal ones.
void DrawWeightPanel(Canvas& canvas, const Rect& c, const results::FramesTable& f,
                     const std::vector<double>& degenerate) {
  canvas.PanelLabel(c, 2, "mean point weight per frame");
  const std::vector<double> w = f.Column("mean_weight");
  std::vector<double> w_normal, w_bad;
  for (std::size_t i = 0; i < f.rows; ++i) {
    if (!std::isfinite(w[i])) continue;
    (degenerate[i] == 1.0 ? w_bad : w_normal).push_back(w[i]);
  }
  const AxisRange wr = RangeOf(w, 0.02);
  const Histogram hn = MakeHistogram(w_normal, 40, wr.min, wr.max),
                  hb = MakeHistogram(w_bad, 40, wr.min, wr.max);
  const double sn = w_normal.empty() ? 0 : 1.0 / (w_normal.size() * hn.BinWidth());
  const double sb = w_bad.empty() ? 0 : 1.0 / (w_bad.size() * hb.BinWidth());
  double dmax = 1e-9;
  for (std::size_t i = 0; i < hn.counts.size(); ++i)
    dmax = std::max({dmax, hn.counts[i] * sn, hb.counts[i] * sb});
  PlotAxes pc(canvas, c, {wr.min, wr.max}, {0.0, dmax * 1.12}, "mean weight w", "density");
  pc.DrawFrame();
  pc.HistogramBars(hn, WithAlpha(kEstimateColor, 150), sn);
  pc.HistogramBars(hb, WithAlpha(kDegenerateColor, 150), sb);
  if (w_normal.empty() && w_bad.empty())
    pc.Note("no mean_weight values (method without weights)");
  else if (w_bad.empty())
    pc.Note("no degenerate frames");
  canvas.Legend(
      pc.data_rect().Right() - 230, pc.data_rect().y + 10,
      {{fmt::format("normal ({})", w_normal.size()), WithAlpha(kEstimateColor, 150), LegendMark::kBox},
       {fmt::format("degenerate ({})", w_bad.size()), WithAlpha(kDegenerateColor, 150), LegendMark::kBox}});
}

}  // namespace

FigureResult RenderFailure(const results::ResultsFolder& folder, const std::filesystem::path& out,
                           const FigureOptions& o) {
  const results::FramesTable& f = *folder.frames;
  const std::vector<double> degenerate = f.Column("degenerate");
  const std::vector<double> t = FrameTimesS(f);
  const DegenerateFrames bad = FindDegenerate(folder, degenerate);
  const std::vector<Eigen::Vector3f> path = Positions3f(folder.trajectory);
  const int width = 1400, height = 1000;
  Canvas canvas(width, height, out);
  const double top = canvas.Title(
      "Degenerate frames", fmt::format("{} of {} frames flagged degenerate ({:.1f} %)", bad.count, f.rows,
                                       100.0 * bad.count / std::max<std::size_t>(1, f.rows)));
  DrawTrajectoryPanel(canvas, {20, top + 30, 640, height - top - 50}, path, bad, o.supersample);
  const Rect b{700, top + 30, width - 720.0, (height - top - 110) / 2.0};
  DrawConditionPanel(canvas, b, f, t, degenerate);
  DrawWeightPanel(canvas, {700, b.Bottom() + 60, b.w, b.h}, f, degenerate);
  canvas.Finish();
  return {out, fmt::format(
                   "{} of {} frames were flagged degenerate (red on the trajectory and shaded in the "
                   "condition-number plot). Bottom right: distribution of the per-frame mean PGFF weight for "
                   "normal and degenerate frames (normalised densities).",
                   bad.count, f.rows)};
}

}  // namespace pgff::render::detail
