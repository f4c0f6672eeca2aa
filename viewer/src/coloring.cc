#include "pgff/viewer/coloring.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"

namespace pgff::viewer {

namespace {

bool HasFinite(const std::vector<float>& values) {
  return std::any_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

std::vector<float> Heights(const AttributedCloud& cloud) {
  std::vector<float> z(cloud.Size());
  for (std::size_t i = 0; i < cloud.Size(); ++i) z[i] = cloud.points[i].z();
  return z;
}

}  // namespace

std::vector<std::string> ColorChoices(const AttributedCloud& cloud) {
  std::vector<std::string> choices{"height"};
  for (const PointAttribute& a : cloud.attributes)
    if (HasFinite(a.values)) choices.push_back(a.name);
  return choices;
}

Coloring ColorCloud(const AttributedCloud& cloud, const std::string& attribute) {
  Coloring c;
  c.attribute = attribute;
  std::vector<float> heights;
  const std::vector<float>* values = cloud.Find(attribute);
  if (attribute == "height") {
    heights = Heights(cloud);
    values = &heights;
    c.colormap = render::Colormap::kTurbo;
  }
  if (values == nullptr) {
    std::string names;
    for (const std::string& n : ColorChoices(cloud)) names += (names.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("--color: the map has no attribute '{}' (one of {})", attribute, names));
  }
  c.range = attribute == "consensus" ? render::ValueRange{0.0, 1.0} : render::PercentileRange(*values);
  c.colors = render::ColorizeValues(*values, c.colormap, c.range);
  return c;
}

render::Image ColorBarImage(render::Colormap colormap, int width_px, int height_px) {
  render::Image bar(width_px, height_px);
  for (int y = 0; y < height_px; ++y) {
    const double t = height_px > 1 ? 1.0 - static_cast<double>(y) / (height_px - 1) : 0.5;
    const render::Rgba8 color = render::MapColor(colormap, t);
    for (int x = 0; x < width_px; ++x) bar.At(x, y) = color;
  }
  return bar;
}

PixelRect PasteColorBar(render::Image& image, render::Colormap colormap, int margin_px) {
  const int bar_w = std::max(4, image.width / 40);
  const int bar_h = std::max(8, image.height / 2);
  PixelRect rect{image.width - margin_px - bar_w, (image.height - bar_h) / 2, bar_w, bar_h};
  if (rect.x < 1 || rect.y < 1) return {};
  const render::Image bar = ColorBarImage(colormap, bar_w, bar_h);
  for (int y = -1; y <= bar_h; ++y) {
    for (int x = -1; x <= bar_w; ++x) {
      const bool frame = x < 0 || y < 0 || x == bar_w || y == bar_h;
      image.At(rect.x + x, rect.y + y) = frame ? render::Rgba8{40, 40, 40, 255} : bar.At(x, y);
    }
  }
  return rect;
}

std::string ScanColorAttribute(const AttributedCloud& scan, const std::string& requested) {
  const std::vector<std::string> choices = ColorChoices(scan);
  const auto has = [&](const std::string& name) {
    return std::find(choices.begin(), choices.end(), name) != choices.end();
  };
  if (has(requested)) return requested;
  for (const char* fallback : {"weight", "time", "intensity", "ring"})
    if (has(fallback)) return fallback;
  return "height";
}

}  // namespace pgff::viewer
