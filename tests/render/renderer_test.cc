// The offscreen renderer draws what the camera says, with no display.
#include <gtest/gtest.h>

#include <cstdlib>

#include "pgff/render/camera.h"
#include "pgff/render/gl_renderer.h"

namespace pgff::render {
namespace {

constexpr Rgba8 kWhite{255, 255, 255, 255};
constexpr Rgba8 kRed{230, 20, 30, 255};

TEST(OffscreenRenderer, WorksWithDisplayUnset) {
  ::unsetenv("DISPLAY");
  OffscreenRenderer renderer({.width_px = 64, .height_px = 48, .supersample = 1});
  EXPECT_NE(renderer.GlDescription().find("llvmpipe"), std::string::npos) << renderer.GlDescription();
  const Image image = renderer.Read();
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 48);
  EXPECT_EQ(CountPixelsUnlike(image, kWhite), 0u);
}

// A top view of x in [0, 10], y in [0, 5] on 200x100 pixels: 20 px per metre, y up.
TEST(OffscreenRenderer, PointAtKnownProjectionHasItsColour) {
  ::unsetenv("DISPLAY");
  const TopViewWindow window{0.0, 10.0, 0.0, 5.0};
  const Camera camera = TopViewCamera(window, 200, 100);
  const Eigen::Vector3f p(2.5f, 1.0f, 0.0f);  // pixel centre (50.5, 80.5) would be (2.525, 0.975)
  const auto uv = camera.Project(p.cast<double>());
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 50.0, 1e-9);
  EXPECT_NEAR(uv->y(), 80.0, 1e-9);

  for (int supersample : {1, 2, 3}) {
    OffscreenRenderer renderer({.width_px = 200, .height_px = 100, .supersample = supersample});
    renderer.SetCamera(camera);
    renderer.Clear();
    renderer.DrawPoints({p}, {kRed}, 6.0f);
    const Image image = renderer.Read();
    // The 2x2 pixels around the projection are fully inside the 6 px disc.
    for (int y : {79, 80}) {
      for (int x : {49, 50}) EXPECT_EQ(image.At(x, y), kRed) << "supersample " << supersample;
    }
    EXPECT_EQ(image.At(10, 10), kWhite);
    EXPECT_EQ(image.At(150, 80), kWhite);
    EXPECT_EQ(image.At(50, 20), kWhite);  // y is up: not mirrored
    // About pi * 3^2 pixels are covered, none far away.
    const std::size_t covered = CountPixelsUnlike(image, kWhite, 8);
    EXPECT_GT(covered, 16u);
    EXPECT_LT(covered, 50u);
  }
}

TEST(OffscreenRenderer, HigherPointIsDrawnOnTopInTopView) {
  const Camera camera = TopViewCamera({0, 4, 0, 4}, 40, 40);
  OffscreenRenderer renderer({.width_px = 40, .height_px = 40, .supersample = 1});
  renderer.SetCamera(camera);
  renderer.Clear();
  const Rgba8 blue{0, 0, 255, 255};
  renderer.DrawPoints({Eigen::Vector3f(2, 2, 5)}, {kRed}, 8.0f);
  renderer.DrawPoints({Eigen::Vector3f(2, 2, 1)}, {blue}, 8.0f);  // lower, drawn later: hidden
  EXPECT_EQ(renderer.Read().At(20, 20), kRed);
}

TEST(OffscreenRenderer, PerPointSizesAndLines) {
  const Camera camera = TopViewCamera({0, 10, 0, 10}, 100, 100);
  OffscreenRenderer renderer({.width_px = 100, .height_px = 100, .supersample = 2});
  renderer.SetCamera(camera);
  renderer.Clear();
  renderer.DrawPoints({Eigen::Vector3f(2, 5, 0), Eigen::Vector3f(8, 5, 0)}, {kRed}, 1.0f, {2.0f, 16.0f});
  Image image = renderer.Read();
  EXPECT_EQ(image.At(80, 50), kRed);
  EXPECT_EQ(image.At(80 + 6, 50), kRed);    // inside the 16 px disc
  EXPECT_EQ(image.At(20 + 4, 50), kWhite);  // outside the 2 px disc
  renderer.DrawLineStrip({Eigen::Vector3f(0, 1.05f, 0), Eigen::Vector3f(10, 1.05f, 0)}, {0, 0, 0, 255}, 3.0f);
  image = renderer.Read();
  EXPECT_EQ(image.At(30, 89), (Rgba8{0, 0, 0, 255}));  // y = 1.05 m -> row 89.5
}

TEST(Camera, PerspectivePresetSeesTheWholeBox) {
  Bounds3 bounds;
  bounds.Extend({-20, -10, 0});
  bounds.Extend({30, 15, 8});
  const Camera camera = FitPerspective(bounds, 320, 240);
  for (double x : {-20.0, 30.0}) {
    for (double y : {-10.0, 15.0}) {
      for (double z : {0.0, 8.0}) {
        const auto uv = camera.Project({x, y, z});
        ASSERT_TRUE(uv.has_value());
        EXPECT_GT(uv->x(), 0.0);
        EXPECT_LT(uv->x(), 320.0);
        EXPECT_GT(uv->y(), 0.0);
        EXPECT_LT(uv->y(), 240.0);
      }
    }
  }
  // Up is up: a higher point is higher in the image.
  EXPECT_LT(camera.Project({5, 2, 8})->y(), camera.Project({5, 2, 0})->y());
}

}  // namespace
}  // namespace pgff::render
