// Colormaps for per-point attributes and plots: viridis (sequential), turbo (rainbow-like, for ranges
// where detail matters more than perceptual order) and cool-warm (diverging, Moreland 2009).
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "pgff/render/image.h"

namespace pgff::render {

enum class Colormap { kViridis, kTurbo, kCoolWarm };

std::string_view ColormapName(Colormap colormap);
std::optional<Colormap> ParseColormap(std::string_view name);

/// Colour at t in [0, 1] (clamped; NaN gives mid grey).
Rgba8 MapColor(Colormap colormap, double t);

struct ValueRange {
  double min = 0.0;
  double max = 1.0;
};

/// The [lower, upper] percentiles of the finite values (robust colour range); {0, 1} when there are none,
/// widened by a small epsilon when all values are equal.
ValueRange PercentileRange(const std::vector<float>& values, double lower_percent = 2.0,
                           double upper_percent = 98.0);

/// One colour per value: (v - range.min) / (range.max - range.min) through the colormap.
std::vector<Rgba8> ColorizeValues(const std::vector<float>& values, Colormap colormap, ValueRange range);

}  // namespace pgff::render
