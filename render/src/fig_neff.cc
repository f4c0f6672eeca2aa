// N_eff figure (paper Fig. 9): effective sample size of the particle set per frame with the resampling
// threshold gamma * M and the frames that resampled; distribution of the largest particle weight.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "figure_common.h"

namespace pgff::render::detail {

FigureResult RenderNeff(const results::ResultsFolder& folder, const std::filesystem::path& out,
                        const FigureOptions&) {
  const results::FramesTable& f = *folder.frames;
  const std::vector<double> t = FrameTimesS(f);
  const std::vector<double> n_eff = f.Column("n_eff");
  const std::vector<double> m = f.Column("num_particles");
  const std::vector<double> resampled = f.Column("resampled");
  const std::vector<double> w_max = f.Column("max_particle_weight");
  const double gamma = folder.ConfigNumber("consensus", "gamma").value_or(0.5);
  std::vector<double> threshold(f.rows), particles(f.rows, std::nan("")), rs_t, rs_n;
  double m_max = 0, n_sum = 0;
  std::size_t n_count = 0;
  for (std::size_t i = 0; i < f.rows; ++i) {
    threshold[i] = std::isfinite(m[i]) && m[i] > 0 && std::isfinite(n_eff[i]) ? gamma * m[i] : std::nan("");
    if (std::isfinite(m[i]) && std::isfinite(n_eff[i])) {
      m_max = std::max(m_max, m[i]);
      particles[i] = m[i];
    }
    if (std::isfinite(n_eff[i])) {
      n_sum += n_eff[i];
      ++n_count;
    }
    if (resampled[i] == 1.0) {
      rs_t.push_back(t[i]);
      rs_n.push_back(n_eff[i]);
    }
  }
  const bool seconds = f.HasValues("stamp_ns");
  const int width = 1300, height = 950;
  Canvas canvas(width, height, out);
  const double top = canvas.Title("Particle set health: effective sample size",
                                  fmt::format("{} frames, gamma = {:g}", f.rows, gamma));
  const Rect a{20, top + 30, width - 40.0, 470};
  canvas.PanelLabel(a, 0, "N_eff per frame");
  const double y_max = std::max({m_max, RangeOf(n_eff).max, 1.0}) * 1.08;
  PlotAxes pa(canvas, a, RangeOf(t, 0.01), {0.0, y_max}, seconds ? "time [s]" : "frame", "N_eff [particles]");
  pa.DrawFrame();
  pa.Line(t, particles, {170, 170, 170, 255}, 1.2, true);
  pa.Line(t, threshold, {214, 39, 40, 255}, 1.5, true);
  pa.Line(t, n_eff, kEstimateColor, 1.6);
  pa.Scatter(rs_t, rs_n, {214, 39, 40, 255}, 3.5);
  canvas.Legend(pa.data_rect().Right() - 250, pa.data_rect().y + 10,
                {{"N_eff", kEstimateColor},
                 {fmt::format("threshold gamma M"), {214, 39, 40, 255}, LegendMark::kDashedLine},
                 {"M (particles)", {170, 170, 170, 255}, LegendMark::kDashedLine},
                 {fmt::format("resampled ({})", rs_t.size()), {214, 39, 40, 255}, LegendMark::kDisc}});

  const Rect b{20, a.Bottom() + 50, width - 40.0, height - a.Bottom() - 70};
  canvas.PanelLabel(b, 1, "largest normalised particle weight");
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
  canvas.Finish();
  const double mean_n = n_count ? n_sum / n_count : std::nan("");
  return {out, fmt::format(
                   "Effective sample size N_eff of the particle set over {} frames (mean {:.1f} of up to "
                   "{:g} particles); the red dashed line is the resampling threshold gamma M (gamma = {:g}) "
                   "and red dots mark the {} frames that resampled. Bottom: distribution of the largest "
                   "normalised particle weight (1/M = uniform).",
                   f.rows, mean_n, m_max, gamma, rs_t.size())};
}

}  // namespace pgff::render::detail
