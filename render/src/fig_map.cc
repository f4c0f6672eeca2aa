// Map figure: the global map (map.ply) from above, coloured by height (z) or another per-point attribute,
// with the trajectory on top.
#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "figure_common.h"

namespace pgff::render::detail {

FigureResult RenderMap(const results::ResultsFolder& folder, const std::filesystem::path& out,
                       const FigureOptions& o) {
  AttributedCloud cloud = results::ReadPly(folder.map_ply);
  const std::string by = o.color_by.empty() ? "height" : o.color_by;
  std::vector<float> values;
  std::string label;
  if (by == "height" || by == "z") {
    values.reserve(cloud.Size());
    for (const Eigen::Vector3f& p : cloud.points) values.push_back(p.z());
    label = "height z [m]";
  } else if (const std::vector<float>* a = cloud.Find(by)) {
    values = *a;
    label = by == "intensity" ? "intensity" : by;
  } else {
    std::string names = "height";
    for (const auto& [n, v] : cloud.attributes) names += ", " + n;
    throw InputError(
        fmt::format("{}: no attribute '{}' to colour by (one of {})", folder.map_ply.string(), by, names));
  }
  const ValueRange range = PercentileRange(values, 1.0, 99.0);
  // Draw low points first so that high ones win where the depth test ties (it does not for a top view).
  const std::vector<Rgba8> colors = ColorizeValues(values, Colormap::kViridis, range);
  const std::vector<Eigen::Vector3f> path = Positions3f(folder.trajectory);
  const Bounds3 bounds = BoundsOf(cloud.points);
  const int width = 1400, height = 1150;
  Canvas canvas(width, height, out);
  const double top = canvas.Title("Global map, top view",
                                  fmt::format("{} points, {:.0f} x {:.0f} m, coloured by {}", cloud.Size(),
                                              bounds.Size().x(), bounds.Size().y(), by));
  const double pad = 0.02 * std::max(bounds.Size().x(), bounds.Size().y()) + 0.2;
  PlotAxes axes(canvas, {20, top + 10, width - 170.0, height - top - 30},
                {bounds.min.x() - pad, bounds.max.x() + pad}, {bounds.min.y() - pad, bounds.max.y() + pad},
                "x [m]", "y [m]");
  axes.SetEqualAspect();
  const double m_per_px = (axes.x_range().max - axes.x_range().min) / axes.data_rect().w;
  // About one pixel per point at the figure's scale, at least 1 px.
  const float size = static_cast<float>(std::clamp(0.12 / m_per_px, 1.0, 3.0));
  DrawTopViewPanel(canvas, axes, o.supersample, [&](OffscreenRenderer& r) {
    r.DrawPoints(cloud.points, colors, size);
    if (!path.empty()) r.DrawLineStrip(path, {230, 30, 30, 230}, 1.8f);
  });
  axes.DrawFrame(false);
  canvas.ScaleBar(axes.data_rect().x + 20, axes.data_rect().Bottom() - 16, m_per_px);
  canvas.Colorbar({axes.data_rect().Right() + 25, axes.data_rect().y + 40, 22, axes.data_rect().h - 80},
                  Colormap::kViridis, range, label);
  if (!path.empty())
    canvas.Legend(axes.data_rect().x + 10, axes.data_rect().y + 10, {{"trajectory", {230, 30, 30, 255}}});
  canvas.Finish();
  return {out, fmt::format("The global map ({} points, {:.0f} m x {:.0f} m) seen from above, coloured by {} "
                           "(viridis, 1st to 99th percentile: {:.3g} to {:.3g}), with the trajectory in red.",
                           cloud.Size(), bounds.Size().x(), bounds.Size().y(), by, range.min, range.max)};
}

}  // namespace pgff::render::detail
