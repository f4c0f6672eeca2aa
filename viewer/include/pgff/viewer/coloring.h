// Colouring the map and a frame's scan by a per-point attribute, and the colour bar that goes with it.
// "height" is the point's z; every other name is a PLY attribute (intensity, time, weight, surprise,
// consensus, or whatever the file holds).
#pragma once

#include <string>
#include <vector>

#include "pgff/mapping/attributed_cloud.h"
#include "pgff/render/colormap.h"
#include "pgff/render/image.h"

namespace pgff::viewer {

/// "height" followed by the cloud's attributes that have at least one finite value, in file order.
std::vector<std::string> ColorChoices(const AttributedCloud& cloud);

struct Coloring {
  std::string attribute;
  render::Colormap colormap = render::Colormap::kViridis;
  render::ValueRange range;
  std::vector<render::Rgba8> colors;  ///< one per point; NaN values are mid grey
};

/// Consensus is in [0, 1] by construction (DESIGN.md 6) and keeps that range; other attributes use the
/// 2-98 percentile range so that a few outliers do not wash the map out. Height uses turbo (detail over
/// order), the rest viridis. Throws InputError naming the choices when the attribute is not in the cloud.
Coloring ColorCloud(const AttributedCloud& cloud, const std::string& attribute);

/// The attribute a frame's scan is coloured by: `requested` when the scan has values of it, else the first
/// of weight, time, intensity, ring that it has (snapshots hold weights, input scans time/intensity/ring),
/// else height.
std::string ScanColorAttribute(const AttributedCloud& scan, const std::string& requested);

/// A vertical colour bar, range.max at the top row and range.min at the bottom row.
render::Image ColorBarImage(render::Colormap colormap, int width_px, int height_px);

/// Pastes the colour bar at the right edge of `image` (a margin of `margin_px`, a dark frame around it).
/// Returns the rectangle of the bar's colours {x0, y0, width, height}.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};
PixelRect PasteColorBar(render::Image& image, render::Colormap colormap, int margin_px = 16);

}  // namespace pgff::viewer
