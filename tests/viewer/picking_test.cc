// Picking a displayed point by pixel, without a display: the ray through the pixel, the few-pixel
// tolerance, the front point winning over the one it hides, and the attributes the panel shows.
#include "pgff/viewer/picking.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pgff/viewer/view_camera.h"
#include "test_clouds.h"

namespace pgff::viewer {
namespace {

// Looking straight down at the origin from 20 m (+y up in the image), 800 x 600 pixels.
ViewCamera TopCamera() {
  ViewCamera camera;
  camera.eye_world = {0, 0, 20};
  camera.center_world = Eigen::Vector3d::Zero();
  camera.up_world = Eigen::Vector3d::UnitY();
  camera.width_px = 800;
  camera.height_px = 600;
  return camera;
}

TEST(ViewerPointPick, APixelNearAProjectedPointGivesThatPoint) {
  const AttributedCloud grid = testing::GridCloud(20, 20, 1.0);  // 1 m apart: ~36 px at 20 m
  const ViewCamera camera = TopCamera();
  const Eigen::Vector2d pixel = *camera.Project(grid.points[47].cast<double>());
  const auto pick = PickPoint(grid, camera, pixel + Eigen::Vector2d(2, 2));
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->index, 47u);
  EXPECT_NEAR(pick->distance_px, std::sqrt(8.0), 1e-6);
  EXPECT_NEAR(pick->depth_m, 20.0, 1e-5);
  // Ten pixels from every point (between grid points, beyond the 5 px tolerance): nothing.
  EXPECT_FALSE(PickPoint(grid, camera, pixel + Eigen::Vector2d(12, 12)));
  EXPECT_FALSE(PickPoint(grid, camera, {-50, -50}));
}

TEST(ViewerPointPick, ThePointInFrontWinsOverTheOneItHides) {
  AttributedCloud cloud;
  cloud.points = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 5.0f}, {0.2f, 0.0f, 10.0f}};  // 10 m: 0.2 m ~ 14 px
  cloud.attributes = {{"weight", {0.1f, 0.5f, 0.9f}}};
  const ViewCamera camera = TopCamera();
  const Eigen::Vector2d centre = *camera.Project(Eigen::Vector3d::Zero());
  const auto pick = PickPoint(cloud, camera, centre);
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->index, 1u);  // z = 5 m is in front of z = 0 under the same pixel
  EXPECT_NEAR(pick->depth_m, 15.0, 1e-5);
  // Under the pixel of the third point it is the nearest projection (and in front of the others).
  const auto third = PickPoint(cloud, camera, *camera.Project(cloud.points[2].cast<double>()));
  ASSERT_TRUE(third);
  EXPECT_EQ(third->index, 2u);
}

TEST(ViewerPointPick, AttributesAndTheirPanelText) {
  const AttributedCloud line = testing::LineCloud(11);  // weight i/10, consensus i/20, time NaN
  const auto values = PointAttributes(line, 4);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0].first, "weight");
  EXPECT_FLOAT_EQ(values[0].second, 0.4f);
  EXPECT_FLOAT_EQ(values[1].second, 0.2f);
  EXPECT_TRUE(std::isnan(values[2].second));
  EXPECT_EQ(DescribePoint(line, 4, "map"),
            "map point 4\nx 4.000  y 0.000  z 0.400 m\nweight 0.4\nconsensus 0.2\ntime -");
  EXPECT_TRUE(PointAttributes(line, 11).empty());
  EXPECT_EQ(DescribePoint(line, 11, "map"), "");
}

TEST(ViewerPointPick, AClickPicksTheScanInFrontOfTheMapAndTheMapWhereTheScanIsNot) {
  ViewerScene scene;
  scene.map = testing::GridCloud(4, 1, 2.0);  // x = 1, 3, 5, 7 m at z = 0; weight = index
  scene.map_display = scene.map;
  AttributedCloud scan;
  scan.points = {{1.0f, 1.0f, 2.0f}};
  scan.attributes = {{"surprise", {0.25f}}};
  ViewState state;
  state.frame = 7;
  ViewCamera camera = TopCamera();
  camera.up_world = {0, 1, 0};
  camera.eye_world = {1, 1, 20};  // straight above the scan point
  camera.center_world = {1, 1, 0};
  const Eigen::Vector2d above_scan = *camera.Project(scan.points[0].cast<double>());
  const auto scan_pick = PickDrawnPoint(scene, state, scan, camera, above_scan, 50.0);
  ASSERT_TRUE(scan_pick);
  EXPECT_EQ(*scan_pick, "frame 7 scan point 0\nx 1.000  y 1.000  z 2.000 m\nsurprise 0.25");
  const auto map_pick = PickDrawnPoint(scene, state, scan, camera, *camera.Project({3, 1, 0}));
  ASSERT_TRUE(map_pick);
  EXPECT_EQ(map_pick->rfind("map point 1\n", 0), 0u) << *map_pick;
  state.layers.map = false;  // a hidden map is not picked
  EXPECT_FALSE(PickDrawnPoint(scene, state, scan, camera, *camera.Project({3, 1, 0})));
}

}  // namespace
}  // namespace pgff::viewer
