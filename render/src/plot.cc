#include "pgff/render/plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgff::render {

std::vector<double> NiceTicks(double min, double max, int target) {
  if (!(max > min) || !std::isfinite(min) || !std::isfinite(max)) return {min};
  const double raw = (max - min) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (f * magnitude >= raw) {
      step = f * magnitude;
      break;
    }
  }
  std::vector<double> ticks;
  for (double v = std::ceil(min / step - 1e-9) * step; v <= max + step * 1e-9; v += step) {
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  const double a = std::abs(value);
  if (a >= 1e6 || (a > 0 && a < 1e-3)) return fmt::format("{:.2g}", value);
  int decimals = 0;  // as many as the step needs: 2.5 -> 1, 0.25 -> 2, 20 -> 0
  if (!(step > 0)) decimals = 2;
  while (step > 0 && decimals < 6) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    ++decimals;
  }
  return fmt::format("{:.{}f}", value, decimals);
}

AxisRange RangeOf(const std::vector<double>& values, double pad) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-12) {
    const double d = std::max(std::abs(lo) * 0.1, 0.5);
    return {lo - d, hi + d};
  }
  return {lo - pad * (hi - lo), hi + pad * (hi - lo)};
}

Histogram MakeHistogram(const std::vector<double>& values, int bins, double lo, double hi) {
  Histogram h{lo, hi, std::vector<double>(std::max(1, bins), 0.0)};
  const double width = h.BinWidth();
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int b = std::clamp(static_cast<int>(std::floor((v - lo) / width)), 0, bins - 1);
    h.counts[b] += 1.0;
  }
  return h;
}

namespace {
constexpr Rgba8 kAxisColor{50, 50, 50, 255};
constexpr Rgba8 kGridColor{225, 225, 225, 255};
}  // namespace

PlotAxes::PlotAxes(Canvas& canvas, const Rect& area, AxisRange x, AxisRange y, std::string x_label,
                   std::string y_label, bool log_y)
    : canvas_(canvas),
      area_(area),
      x_(x),
      y_(y),
      x_label_(std::move(x_label)),
      y_label_(std::move(y_label)),
      log_y_(log_y) {
  const double left = y_label_.empty() ? 50 : 72, bottom = x_label_.empty() ? 26 : 46;
  data_ = {area.x + left, area.y + 6, area.w - left - 12, area.h - bottom - 6};
  if (log_y_) {
    y_.min = std::log10(std::max(y_.min, 1e-300));
    y_.max = std::log10(std::max(y_.max, 1e-300));
    if (y_.max <= y_.min) y_.max = y_.min + 1;
  }
}

void PlotAxes::SetEqualAspect() {
  const double sx = (x_.max - x_.min) / data_.w, sy = (y_.max - y_.min) / data_.h;
  if (sx > sy) {
    const double c = 0.5 * (y_.min + y_.max), half = 0.5 * sx * data_.h;
    y_ = {c - half, c + half};
  } else {
    const double c = 0.5 * (x_.min + x_.max), half = 0.5 * sy * data_.w;
    x_ = {c - half, c + half};
  }
}

double PlotAxes::X(double x) const {
  return data_.x + (x - x_.min) / (x_.max - x_.min) * data_.w;
}

double PlotAxes::Y(double y) const {
  const double v = log_y_ ? std::log10(std::max(y, 1e-300)) : y;
  return data_.Bottom() - (v - y_.min) / (y_.max - y_.min) * data_.h;
}

double PlotAxes::ClampY(double y) const {
  return std::clamp(y, data_.y, data_.Bottom());
}

void PlotAxes::DrawFrame(bool grid) {
  const std::vector<double> xt = NiceTicks(x_.min, x_.max, std::max(3, static_cast<int>(data_.w / 90)));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  std::vector<double> yt;
  double ystep = 1.0;
  if (log_y_) {
    for (double e = std::ceil(y_.min); e <= y_.max + 1e-9; e += 1.0) yt.push_back(e);
  } else {
    yt = NiceTicks(y_.min, y_.max, std::max(3, static_cast<int>(data_.h / 60)));
    ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  }
  for (double v : xt) {
    const double px = X(v);
    if (!x_tick_labels_) continue;
    if (grid) canvas_.Polyline({{px, data_.y}, {px, data_.Bottom()}}, kGridColor, 0.8);
    canvas_.Polyline({{px, data_.Bottom()}, {px, data_.Bottom() + 4}}, kAxisColor, 1.0);
    if (x_tick_labels_)
      canvas_.Text(px, data_.Bottom() + 17, FormatTick(v, xstep), {.size = 11, .align = Align::kCenter});
  }
  for (double v : yt) {
    const double py = data_.Bottom() - (v - y_.min) / (y_.max - y_.min) * data_.h;
    if (grid) canvas_.Polyline({{data_.x, py}, {data_.Right(), py}}, kGridColor, 0.8);
    canvas_.Polyline({{data_.x - 4, py}, {data_.x, py}}, kAxisColor, 1.0);
    const std::string label = log_y_ ? fmt::format("1e{:g}", v) : FormatTick(v, ystep);
    canvas_.Text(data_.x - 7, py, label, {.size = 11, .align = Align::kRight, .middle = true});
  }
  canvas_.StrokeRect(data_, kAxisColor, 1.0);
  if (!x_label_.empty()) {
    canvas_.Text(data_.x + data_.w / 2, data_.Bottom() + 38, x_label_,
                 {.size = 12.5, .align = Align::kCenter});
  }
  if (!y_label_.empty()) {
    canvas_.Text(area_.x + 14, data_.y + data_.h / 2, y_label_,
                 {.size = 12.5, .align = Align::kCenter, .middle = true, .angle_deg = 90});
  }
}

void PlotAxes::Line(const std::vector<double>& xs, const std::vector<double>& ys, Rgba8 color, double width,
                    bool dashed) {
  canvas_.Clip(data_);
  std::vector<Eigen::Vector2d> run;
  auto flush = [&] {
    canvas_.Polyline(run, color, width, dashed);
    run.clear();
  };
  for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i]) || (log_y_ && ys[i] <= 0)) {
      flush();
      continue;
    }
    run.emplace_back(X(xs[i]), Y(ys[i]));
  }
  flush();
  canvas_.ResetClip();
}

void PlotAxes::Scatter(const std::vector<double>& xs, const std::vector<double>& ys, Rgba8 color,
                       double radius) {
  canvas_.Clip(data_.Inset(-radius));
  for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (std::isfinite(xs[i]) && std::isfinite(ys[i])) canvas_.Disc(X(xs[i]), Y(ys[i]), radius, color);
  }
  canvas_.ResetClip();
}

void PlotAxes::Bars(const std::vector<double>& lefts, const std::vector<double>& rights,
                    const std::vector<double>& heights, Rgba8 color, const std::vector<double>& bottoms) {
  canvas_.Clip(data_);
  for (std::size_t i = 0; i < heights.size(); ++i) {
    if (!std::isfinite(heights[i]) || heights[i] == 0) continue;
    const double b = bottoms.empty() ? (log_y_ ? std::pow(10.0, y_.min) : 0.0) : bottoms[i];
    const double y0 = ClampY(Y(b)), y1 = ClampY(Y(b + heights[i]));
    const double x0 = X(lefts[i]), x1 = X(rights[i]);
    canvas_.FillRect({x0, std::min(y0, y1), std::max(x1 - x0, 0.5), std::abs(y0 - y1)}, color);
  }
  canvas_.ResetClip();
}

void PlotAxes::HistogramBars(const Histogram& h, Rgba8 color, double scale) {
  std::vector<double> lefts, rights, heights;
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    lefts.push_back(h.lo + h.BinWidth() * i);
    rights.push_back(h.lo + h.BinWidth() * (i + 1));
    heights.push_back(h.counts[i] * scale);
  }
  Bars(lefts, rights, heights, color);
}

void PlotAxes::HLine(double y, Rgba8 color, bool dashed, double width) {
  const double py = Y(y);
  if (py < data_.y || py > data_.Bottom()) return;
  canvas_.Polyline({{data_.x, py}, {data_.Right(), py}}, color, width, dashed);
}

void PlotAxes::VLine(double x, Rgba8 color, bool dashed, double width) {
  const double px = X(x);
  if (px < data_.x || px > data_.Right()) return;
  canvas_.Polyline({{px, data_.y}, {px, data_.Bottom()}}, color, width, dashed);
}

void PlotAxes::VSpan(double x0, double x1, Rgba8 color) {
  const double a = std::clamp(X(x0), data_.x, data_.Right()), b = std::clamp(X(x1), data_.x, data_.Right());
  if (b > a) canvas_.FillRect({a, data_.y, b - a, data_.h}, color);
}

void PlotAxes::Text(double x, double y, const std::string& text, const TextStyle& style) {
  canvas_.Text(X(x), Y(y), text, style);
}

void PlotAxes::Note(const std::string& text) {
  canvas_.Text(data_.x + data_.w / 2, data_.y + data_.h / 2, text,
               {.size = 13, .color = {110, 110, 110, 255}, .align = Align::kCenter, .middle = true});
}

}  // namespace pgff::render
