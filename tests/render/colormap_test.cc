#include "pgff/render/colormap.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace pgff::render {
namespace {

void ExpectColor(Rgba8 got, int r, int g, int b, int tolerance) {
  EXPECT_NEAR(got.r, r, tolerance);
  EXPECT_NEAR(got.g, g, tolerance);
  EXPECT_NEAR(got.b, b, tolerance);
  EXPECT_EQ(got.a, 255);
}

// Reference values: matplotlib's viridis and turbo (entries 0, 128, 255 of the 256-entry tables, which
// matplotlib uses for 0, 0.5, 1) and Moreland's cool-warm table (0, 0.5, 1).
TEST(Colormap, ViridisAtZeroHalfOne) {
  ExpectColor(MapColor(Colormap::kViridis, 0.0), 68, 1, 84, 0);
  ExpectColor(MapColor(Colormap::kViridis, 0.5), 33, 145, 140, 2);
  ExpectColor(MapColor(Colormap::kViridis, 1.0), 253, 231, 37, 0);
}

TEST(Colormap, TurboAtZeroHalfOne) {
  ExpectColor(MapColor(Colormap::kTurbo, 0.0), 48, 18, 59, 0);
  ExpectColor(MapColor(Colormap::kTurbo, 0.5), 164, 252, 60, 3);
  ExpectColor(MapColor(Colormap::kTurbo, 1.0), 122, 4, 3, 0);
}

TEST(Colormap, CoolWarmAtZeroHalfOne) {
  ExpectColor(MapColor(Colormap::kCoolWarm, 0.0), 59, 76, 192, 1);
  ExpectColor(MapColor(Colormap::kCoolWarm, 0.5), 221, 221, 221, 1);
  ExpectColor(MapColor(Colormap::kCoolWarm, 1.0), 180, 4, 38, 1);
  // The two halves are mirror images in lightness: equally far from the centre, equally light.
  const Rgba8 a = MapColor(Colormap::kCoolWarm, 0.25), b = MapColor(Colormap::kCoolWarm, 0.75);
  EXPECT_NEAR(0.3 * a.r + 0.59 * a.g + 0.11 * a.b, 0.3 * b.r + 0.59 * b.g + 0.11 * b.b, 25);
}

TEST(Colormap, ClampsAndNamesRoundTrip) {
  EXPECT_EQ(MapColor(Colormap::kViridis, -3.0), MapColor(Colormap::kViridis, 0.0));
  EXPECT_EQ(MapColor(Colormap::kTurbo, 7.0), MapColor(Colormap::kTurbo, 1.0));
  for (Colormap c : {Colormap::kViridis, Colormap::kTurbo, Colormap::kCoolWarm}) {
    EXPECT_EQ(ParseColormap(ColormapName(c)), c);
  }
  EXPECT_FALSE(ParseColormap("jet").has_value());
}

TEST(Colormap, ColorizeUsesTheRange) {
  const std::vector<float> values{10.f, 15.f, 20.f, 99.f};
  const auto colors = ColorizeValues(values, Colormap::kViridis, {10.0, 20.0});
  ASSERT_EQ(colors.size(), 4u);
  ExpectColor(colors[0], 68, 1, 84, 1);
  ExpectColor(colors[1], 33, 145, 140, 2);
  ExpectColor(colors[2], 253, 231, 37, 1);
  EXPECT_EQ(colors[3], colors[2]);
  const ValueRange range = PercentileRange({1.f, 2.f, 3.f, 4.f, 5.f}, 0.0, 100.0);
  EXPECT_DOUBLE_EQ(range.min, 1.0);
  EXPECT_DOUBLE_EQ(range.max, 5.0);
}

}  // namespace
}  // namespace pgff::render
