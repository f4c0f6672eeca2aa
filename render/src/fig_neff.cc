// N_eff figure (paper Fig. 9): effective sample size of the particle set per frame with the resampling
// threshold gamma * M and the frames that resampled; distribution of the largest particle weight.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "figure_common.h"

namespace pgff::render::detail {

namespace {

// Per-frame series of panel (a): the threshold gamma M and M only where N_eff is known.
struct NeffSeries {
  std::vector<double> n_eff, threshold, particles;
  std::vector<double> resampled_t, resampled_n_eff;  ///< the frames that resampled
  double m_max = 0;
  double mean_n_eff = std::nan("");
};

NeffSeries CollectNeff(const results::FramesTable& f, const std::vector<double>& t, double gamma) {
  NeffSeries s;
  s.n_eff = f.Column("n_eff");
  const std::vector<double>& n_eff = s.n_eff;
  const std::vector<double> m = f.Column("num_particles");
  const std::vector<double> resampled = f.Column("resampled");
  s.threshold.resize(f.rows);
  s.particles.assign(f.rows, std::nan(""));
  double n_sum = 0;
  std::size_t n_count = 0;
  for (std::size_t i = 0; i < f.rows; ++i) {
    s.threshold[i] = std::isfinite(m[i]) && m[i] > 0 && std::isfinite(n_eff[i]) ? gamma * m[i] : std::nan("");
    if (std::isfinite(m[i]) && std::isfinite(n_eff[i])) {
      s.m_max = std::max(s.m_max, m[i]);
      s.particles[i] = m[i];
    }
    if (std::isfinite(n_eff[i])) {
      n_sum += n_eff[i];
      ++n_count;
    }
    if (resampled[i] == 1.0) {
      s.resampled_t.push_back(t[i]);
      s.resampled_n_eff.push_back(n_eff[i]);
    }
  }
  if (n_count) s.mean_n_eff = n_sum / n_count;
  return s;
}

// (a) N_eff per frame against the resampling threshold, dots where the set resampled.
void DrawNeffPanel(Canvas& canvas, const Rect& a, const results::FramesTable& f, const std::vector<double>& t,
                   const NeffSeries& s) {
  canvas.PanelLabel(a, 0, "N_eff per frame");
  const std::vector<double>& n_eff = s.n_eff;
  const bool seconds = f.HasValues("stamp_ns");
  const double y_max = std::max({s.m_max, RangeOf(n_eff).max, 1.0}) * 1.08;
  PlotAxes pa(canvas, a, RangeOf(t, 0.01), {0.0, y_max}, seconds ? "time [s]" : "frame", "N_eff [particles]");
  pa.DrawFrame();
  pa.Line(t, s.particles, {170, 170, 170, 255}, 1.2, true);
  pa.Line(t, s.threshold, {214, 39, 40, 255}, 1.5, true);
  pa.Line(t, n_eff, kEstimateColor, 1.6);
  pa.Scatter(s.resampled_t, s.resampled_n_eff, {214, 39, 40, 255}, 3.5);
  canvas.Legend(
      pa.data_rect().Right() - 250, pa.data_rect().y + 10,
      {{"N_eff", kEstimateColor},
       {fmt::format("threshold gamma M"), {214, 39, 40, 255}, LegendMark::kDashedLine},
       {"M (particles)", {170, 170, 170, 255}, LegendMark::kDashedLine},
       {fmt::format("resampled ({})", s.resampled_t.size()), {214, 39, 40, 255}, LegendMark::kDisc}});
}

// (b) histogram of the largest weight, its range reaching down to the uniform weight 1/M.
void DrawMaxWeightPanel(Canvas& canvas, const Rect& b, const results::FramesTable& f, double m_max) {
  canvas.PanelLabel(b, 1, "largest normalised particle weight");
  const std::vector<double> w_max = f.Column("max_particle_weight");
  const AxisRange wr = RangeOf(w_max, 0.02);
  const double uniform = m_max > 0 ? 1.0 / m_max : wr.min;
  const double lo = std::max(0.0, std::min(wr.min, uniform - 0.05 * (wr.max - wr.min)));
  const Histogram h = MakeHistogram(w_max, 50, lo, wr.max);
  const double h_max = *std::max_element(h.counts.begin(), h.counts.end());
  PlotAxes pb(canvas, b, {h.lo, h.hi}, {0.0, std::max(1.0, h_max * 1.1)}, "max particle weight", "frames");
  pb.DrawFrame();
  pb.HistogramBars(h, WithAlpha(kEstimateColor, 210));
  if (m_max > 0) pb.VLine(1.0 / m_max, {60, 60, 60, 255});
  if (m_max > 0)
    pb.Text(1.0 / m_max, std::max(1.0, h_max * 1.1) * 0.95, fmt::format(" 1/M = {:.3g}", 1.0 / m_max));
}

}  // namespace

FigureResult RenderNeff(const results::ResultsFolder& folder, const std::filesystem::path& out,
                        const FigureOptions&) {
  const results::FramesTable& f = *folder.frames;
  const std::vector<double> t = FrameTimesS(f);
  const double gamma = folder.ConfigNumber("consensus", "gamma").value_or(0.5);
  const NeffSeries s = CollectNeff(f, t, gamma);
  const int width = 1300, height = 950;
  Canvas canvas(width, height, out);
  const double top = canvas.Title("Particle set health: effective sample size",
                                  fmt::format("{} frames, gamma = {:g}", f.rows, gamma));
  const Rect a{20, top + 30, width - 40.0, 470};
  DrawNeffPanel(canvas, a, f, t, s);
  DrawMaxWeightPanel(canvas, {20, a.Bottom() + 50, width - 40.0, height - a.Bottom() - 70}, f, s.m_max);
  canvas.Finish();
  return {out, fmt::format(
                   "Effective sample size N_eff of the particle set over {} frames (mean {:.1f} of up to "
                   "{:g} particles); the red dashed line is the resampling threshold gamma M (gamma = {:g}) "
                   "and red dots mark the {} frames that resampled. Bottom: distribution of the largest "
                   "normalised particle weight (1/M = uniform).",
                   f.rows, s.mean_n_eff, s.m_max, gamma, s.resampled_t.size())};
}

}  // namespace pgff::render::detail
