// Hypotheses figure (paper Fig. 7): the posterior of the loop hypotheses over frames, with the commit and
// reject thresholds, the frame each was resolved and its outcome; counts per status.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "figure_common.h"

namespace pgff::render::detail {

namespace {

Rgba8 StatusColor(const std::string& status) {
  if (status == "committed") return {44, 160, 44, 255};
  if (status == "rejected") return {214, 39, 40, 255};
  if (status == "pruned") return {140, 140, 140, 255};
  if (status == "expired") return {255, 127, 14, 255};
  if (status == "pending") return {31, 119, 180, 255};
  return {148, 103, 189, 255};
}

constexpr const char* kStatuses[] = {"committed", "rejected", "pruned", "expired", "pending", "unverified"};

struct Thresholds {
  double tau_commit = 50.0;
  double tau_reject = 0.01;
};

// The hypotheses with the longest evidence, committed ones first, at most 24 lines.
std::vector<const results::LoopRecord*> ShownHypotheses(const std::vector<results::LoopRecord>& loops) {
  std::vector<const results::LoopRecord*> shown;
  for (const results::LoopRecord& r : loops) {
    if (!r.posterior_history.empty()) shown.push_back(&r);
  }
  std::stable_sort(shown.begin(), shown.end(),
                   [](const results::LoopRecord* a, const results::LoopRecord* b) {
                     const bool ca = a->status == "committed", cb = b->status == "committed";
                     if (ca != cb) return ca;
                     return a->posterior_history.size() > b->posterior_history.size();
                   });
  if (shown.size() > 24) shown.resize(24);
  return shown;
}

// Frame range of the shown histories; the posterior range spans both thresholds and every value (log y).
PlotAxes PosteriorAxes(Canvas& canvas, const Rect& a, const std::vector<const results::LoopRecord*>& shown,
                       const Thresholds& tau) {
  std::vector<double> frames, posteriors;
  for (const results::LoopRecord* r : shown) {
    for (const auto& [fr, p] : r->posterior_history) {
      frames.push_back(static_cast<double>(fr));
      posteriors.push_back(p);
    }
  }
  AxisRange pr{tau.tau_reject / 10, tau.tau_commit * 10};
  for (double p : posteriors) {
    if (p > 0) pr = {std::min(pr.min, p / 2), std::max(pr.max, p * 2)};
  }
  return PlotAxes(canvas, a, RangeOf(frames, 0.03), pr, "frame", "posterior ratio", true);
}

// (a) the posterior of each shown hypothesis over frames, with the thresholds and a legend of the counts.
void DrawPosteriorPanel(Canvas& canvas, const Rect& a, const std::vector<const results::LoopRecord*>& shown,
                        std::size_t total, const Thresholds& tau, std::map<std::string, int>& counts) {
  canvas.PanelLabel(a, 0,
                    fmt::format("posterior over frames ({} of {} hypotheses shown)", shown.size(), total));
  PlotAxes pa = PosteriorAxes(canvas, a, shown, tau);
  pa.DrawFrame();
  pa.HLine(tau.tau_commit, {44, 160, 44, 255});
  pa.HLine(tau.tau_reject, {214, 39, 40, 255});
  pa.Text(pa.x_range().min, tau.tau_commit, fmt::format("  tau_commit = {:g}", tau.tau_commit),
          {.size = 11, .color = {44, 130, 44, 255}});
  pa.Text(pa.x_range().min, tau.tau_reject, fmt::format("  tau_reject = {:g}", tau.tau_reject),
          {.size = 11, .color = {190, 30, 30, 255}});
  for (const results::LoopRecord* r : shown) {
    std::vector<double> x, y;
    for (const auto& [f, p] : r->posterior_history) {
      x.push_back(static_cast<double>(f));
      y.push_back(p);
    }
    const Rgba8 color = StatusColor(r->status);
    pa.Line(x, y, WithAlpha(color, 220), 1.6);
    if (r->status == "committed" || r->status == "rejected") pa.Scatter({x.back()}, {y.back()}, color, 4.5);
  }
  if (shown.empty()) pa.Note("no posterior history in loops.csv");
  std::vector<LegendEntry> legend;
  for (const char* s : kStatuses) {
    if (counts.count(s)) legend.push_back({fmt::format("{} ({})", s, counts[s]), StatusColor(s)});
  }
  canvas.Legend(pa.data_rect().Right() - 190, pa.data_rect().y + 10, legend);
}

// (b) one bar per status, labelled underneath and with its count on top.
void DrawOutcomePanel(Canvas& canvas, const Rect& b, std::map<std::string, int>& counts) {
  canvas.PanelLabel(b, 1, "hypotheses per outcome");
  double cmax = 1;
  for (const auto& [s, n] : counts) cmax = std::max(cmax, static_cast<double>(n));
  PlotAxes pb(canvas, b, {0.0, static_cast<double>(std::size(kStatuses))}, {0.0, cmax * 1.15}, "",
              "hypotheses");
  pb.HideXTickLabels();
  pb.DrawFrame();
  for (std::size_t i = 0; i < std::size(kStatuses); ++i) {
    const double n = counts.count(kStatuses[i]) ? counts[kStatuses[i]] : 0;
    pb.Bars({i + 0.2}, {i + 0.8}, {n}, StatusColor(kStatuses[i]));
    canvas.Text(pb.X(i + 0.5), pb.Y(n) - 6, fmt::format("{:g}", n), {.size = 12, .align = Align::kCenter});
    canvas.Text(pb.X(i + 0.5), pb.data_rect().Bottom() + 34, kStatuses[i],
                {.size = 12, .align = Align::kCenter});
  }
}

}  // namespace

FigureResult RenderHypotheses(const results::ResultsFolder& folder, const std::filesystem::path& out,
                              const FigureOptions&) {
  const std::vector<results::LoopRecord>& loops = *folder.loops;
  const Thresholds tau{folder.ConfigNumber("hypotheses", "tau_commit").value_or(50.0),
                       folder.ConfigNumber("hypotheses", "tau_reject").value_or(0.01)};
  const std::vector<const results::LoopRecord*> shown = ShownHypotheses(loops);
  // counts[...] inserts absent statuses with 0: the title's committed and rejected then also show in the
  // panel (a) legend, so the title is drawn before the panels.
  std::map<std::string, int> counts;
  for (const results::LoopRecord& r : loops) ++counts[r.status];

  const int width = 1300, height = 950;
  Canvas canvas(width, height, out);
  const double top = canvas.Title("Loop closure hypotheses",
                                  fmt::format("{} hypotheses, {} committed, {} rejected", loops.size(),
                                              counts["committed"], counts["rejected"]));
  const Rect a{20, top + 30, width - 40.0, 520};
  DrawPosteriorPanel(canvas, a, shown, loops.size(), tau, counts);
  DrawOutcomePanel(canvas, {20, a.Bottom() + 50, width - 40.0, height - a.Bottom() - 70}, counts);
  canvas.Finish();
  return {out, fmt::format(
                   "Posterior ratio of the {} longest-lived loop hypotheses (of {}) over frames, coloured by "
                   "outcome, with the commitment threshold tau_commit = {:g} and the rejection threshold "
                   "tau_reject = {:g}; dots mark commits and rejections. {} committed, {} rejected, {} "
                   "pruned, {} expired, {} pending.",
                   shown.size(), loops.size(), tau.tau_commit, tau.tau_reject, counts["committed"],
                   counts["rejected"], counts["pruned"], counts["expired"], counts["pending"])};
}

}  // namespace pgff::render::detail
