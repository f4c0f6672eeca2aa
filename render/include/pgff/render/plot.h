// Plot axes on a Canvas: ticks at round values, labels, grid, lines, scatter, bars, spans, linear or
// logarithmic y. Data outside the ranges is clipped.
#pragma once

#include <string>
#include <vector>

#include "pgff/render/canvas.h"

namespace pgff::render {

struct AxisRange {
  double min = 0.0;
  double max = 1.0;
};

/// Round tick values (1, 2, 5 x 10^k steps) inside [min, max], about `target` of them.
std::vector<double> NiceTicks(double min, double max, int target = 6);
/// A tick label with as many decimals as the step needs.
std::string FormatTick(double value, double step);
/// [min, max] of the finite values, widened by `pad` of the span (and made non-empty).
AxisRange RangeOf(const std::vector<double>& values, double pad = 0.05);

struct Histogram {
  double lo = 0.0, hi = 1.0;
  std::vector<double> counts;
  double BinWidth() const { return (hi - lo) / static_cast<double>(counts.size()); }
};
/// Counts of the finite values in `bins` equal bins over [lo, hi] (values outside go to the end bins).
Histogram MakeHistogram(const std::vector<double>& values, int bins, double lo, double hi);

class PlotAxes {
 public:
  /// `area` includes room for tick labels and axis labels; the data area is inside it.
  PlotAxes(Canvas& canvas, const Rect& area, AxisRange x, AxisRange y, std::string x_label,
           std::string y_label, bool log_y = false);

  /// Widens one range so that one metre is as long on x as on y (top views). Call before drawing.
  void SetEqualAspect();
  const Rect& data_rect() const { return data_; }
  AxisRange x_range() const { return x_; }
  AxisRange y_range() const { return y_; }
  double X(double x) const;
  double Y(double y) const;

  void DrawFrame(bool grid = true);
  /// No numbers under the x axis (for categorical bars labelled by the caller).
  void HideXTickLabels() { x_tick_labels_ = false; }
  /// NaN values break the line.
  void Line(const std::vector<double>& xs, const std::vector<double>& ys, Rgba8 color, double width = 1.5,
            bool dashed = false);
  void Scatter(const std::vector<double>& xs, const std::vector<double>& ys, Rgba8 color,
               double radius = 3.0);
  /// Bars from `bottoms` (or the axis) up to bottoms + heights, between lefts[i] and rights[i].
  void Bars(const std::vector<double>& lefts, const std::vector<double>& rights,
            const std::vector<double>& heights, Rgba8 color, const std::vector<double>& bottoms = {});
  void HistogramBars(const Histogram& histogram, Rgba8 color, double scale = 1.0);
  void HLine(double y, Rgba8 color, bool dashed = true, double width = 1.2);
  void VLine(double x, Rgba8 color, bool dashed = true, double width = 1.2);
  void VSpan(double x0, double x1, Rgba8 color);
  void Text(double x, double y, const std::string& text, const TextStyle& style = {});
  /// A message in the middle of the data area (e.g. "no degenerate frames").
  void Note(const std::string& text);

 private:
  double ClampY(double y) const;
  Canvas& canvas_;
  Rect area_, data_;
  AxisRange x_, y_;
  std::string x_label_, y_label_;
  bool log_y_;
  bool x_tick_labels_ = true;
};

}  // namespace pgff::render
