#include "figure_common.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgff/eval/association.h"

namespace pgff::render::detail {

Rgba8 SeriesColor(std::size_t i) {
  static constexpr Rgba8 kPalette[] = {{31, 119, 180, 255}, {44, 160, 44, 255}, {148, 103, 189, 255},
                                       {255, 127, 14, 255}, {140, 86, 75, 255}, {227, 119, 194, 255},
                                       {23, 190, 207, 255}, {188, 189, 34, 255}};
  return kPalette[i % std::size(kPalette)];
}

Rgba8 WithAlpha(Rgba8 c, std::uint8_t a) {
  c.a = a;
  return c;
}

std::vector<Eigen::Vector3f> Positions3f(const Trajectory& trajectory) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(trajectory.Size());
  for (std::size_t i = 0; i < trajectory.Size(); ++i) points.push_back(trajectory.Position(i).cast<float>());
  return points;
}

AttributedCloud Subsample(const AttributedCloud& cloud, std::size_t max_points) {
  if (cloud.Size() <= max_points || max_points == 0) return cloud;
  const std::size_t step = (cloud.Size() + max_points - 1) / max_points;
  AttributedCloud out;
  for (const auto& [name, values] : cloud.attributes) out.attributes.push_back({name, {}});
  for (std::size_t i = 0; i < cloud.Size(); i += step) {
    out.points.push_back(cloud.points[i]);
    for (std::size_t a = 0; a < cloud.attributes.size(); ++a) {
      out.attributes[a].values.push_back(cloud.attributes[a].values[i]);
    }
  }
  return out;
}

AlignedEstimate AlignToGroundTruth(const Trajectory& estimate,
                                   const std::optional<Trajectory>& ground_truth) {
  AlignedEstimate result;
  result.trajectory = estimate;
  result.error_m.assign(estimate.Size(), std::numeric_limits<double>::quiet_NaN());
  if (!ground_truth || ground_truth->Empty() || estimate.Size() < 3) return result;
  const eval::Association association = eval::Associate(*ground_truth, estimate);
  if (!association.Ok() || association.Size() < 3) return result;
  const Trajectory ref = eval::Subset(*ground_truth, association.ref_indices);
  const Trajectory est = eval::Subset(estimate, association.est_indices);
  const auto transform = eval::ComputeAlignment(ref, est, eval::Alignment::kSe3);
  if (!transform) return result;
  result.trajectory = eval::Transformed(estimate, *transform);
  result.transform = *transform;
  result.aligned = true;
  for (std::size_t k = 0; k < association.Size(); ++k) {
    const std::size_t e = association.est_indices[k];
    result.error_m[e] =
        (result.trajectory.Position(e) - ground_truth->Position(association.ref_indices[k])).norm();
  }
  return result;
}

void DrawTopViewPanel(Canvas& canvas, const PlotAxes& axes, int supersample,
                      const std::function<void(OffscreenRenderer&)>& draw) {
  const Rect& r = axes.data_rect();
  const int w = std::max(1, static_cast<int>(std::lround(r.w))),
            h = std::max(1, static_cast<int>(std::lround(r.h)));
  OffscreenRenderer renderer({.width_px = w, .height_px = h, .supersample = supersample});
  const TopViewWindow window{axes.x_range().min, axes.x_range().max, axes.y_range().min, axes.y_range().max};
  renderer.SetCamera(TopViewCamera(window, w, h));
  renderer.Clear();
  draw(renderer);
  canvas.DrawImage(renderer.Read(), r);
}

std::vector<double> FrameTimesS(const results::FramesTable& frames) {
  std::vector<double> t = frames.Column("stamp_ns");
  if (t.empty() || !std::isfinite(t.front())) return frames.Column("index");
  const double t0 = t.front();
  for (double& v : t) v = (v - t0) * 1e-9;
  return t;
}

Bounds3 PercentileBounds(const std::vector<Eigen::Vector3f>& points, double lower_percent,
                         double upper_percent) {
  Bounds3 bounds;
  if (points.empty()) return bounds;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<float> v;
    v.reserve(points.size());
    for (const Eigen::Vector3f& p : points) v.push_back(p[axis]);
    const ValueRange r = PercentileRange(v, lower_percent, upper_percent);
    bounds.min[axis] = r.min;
    bounds.max[axis] = r.max;
  }
  return bounds;
}

Bounds3 BoundsOfAll(const std::vector<const std::vector<Eigen::Vector3f>*>& sets) {
  Bounds3 bounds;
  for (const auto* set : sets) {
    for (const Eigen::Vector3f& p : *set) {
      if (p.allFinite()) bounds.Extend(p.cast<double>());
    }
  }
  return bounds;
}

std::string FormatMetres(double m) {
  if (!std::isfinite(m)) return "n/a";
  if (std::abs(m) >= 100) return fmt::format("{:.0f} m", m);
  if (std::abs(m) >= 1) return fmt::format("{:.2f} m", m);
  return fmt::format("{:.3f} m", m);
}

double Rmse(const std::vector<double>& errors) {
  double sum = 0;
  std::size_t n = 0;
  for (double e : errors) {
    if (std::isfinite(e)) {
      sum += e * e;
      ++n;
    }
  }
  return n ? std::sqrt(sum / n) : std::nan("");
}

}  // namespace pgff::render::detail
