// The viewer's scene model without a display: colouring, level of detail, camera projection, picking and
// what a results folder turns into (synthetic folder of tests/render/synthetic_results.h: 200 frames,
// poses from frame 2, frames 80-95 degenerate, a snapshot of frame 100, six loop hypotheses).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../render/synthetic_results.h"
#include "pgff/common/error.h"
#include "pgff/results/ply.h"
#include "pgff/viewer/coloring.h"
#include "pgff/viewer/display_cloud.h"
#include "pgff/viewer/frame_panel.h"
#include "pgff/viewer/picking.h"
#include "pgff/viewer/scene.h"
#include "pgff/viewer/view_camera.h"
#include "pgff/viewer/viewer.h"

namespace pgff::viewer {
namespace {

namespace fs = std::filesystem;

AttributedCloud LineCloud(int n) {
  AttributedCloud cloud;
  PointAttribute weight{"weight", {}}, consensus{"consensus", {}}, empty{"time", {}};
  for (int i = 0; i < n; ++i) {
    cloud.points.emplace_back(static_cast<float>(i), 0.0f, static_cast<float>(0.1 * i));
    weight.values.push_back(static_cast<float>(i) / (n - 1));
    consensus.values.push_back(0.5f * static_cast<float>(i) / (n - 1));
    empty.values.push_back(NAN);
  }
  cloud.attributes = {weight, consensus, empty};
  return cloud;
}

// A flat grid of nx x ny points, spacing_m apart, with a weight equal to the point's index.
AttributedCloud GridCloud(int nx, int ny, double spacing_m) {
  AttributedCloud cloud;
  PointAttribute index{"weight", {}};
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      cloud.points.emplace_back(static_cast<float>((x + 0.5) * spacing_m), static_cast<float>((y + 0.5) * spacing_m),
                                0.0f);
      index.values.push_back(static_cast<float>(cloud.points.size() - 1));
    }
  }
  cloud.attributes = {index};
  return cloud;
}

// ColorizeValues looks colours up in a 1024-entry table: one step of 1/1024 off MapColor at most.
::testing::AssertionResult ColorNear(render::Rgba8 a, render::Rgba8 b, int tolerance = 2) {
  const int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
  if (d <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "colours differ by " << d << " (" << int(a.r) << "," << int(a.g) << ","
                                       << int(a.b) << " vs " << int(b.r) << "," << int(b.g) << "," << int(b.b) << ")";
}

fs::path SyntheticFolder() {
  static const fs::path dir = [] {
    const fs::path d = render::testing::FreshDir("viewer_scene");
    render::testing::WriteSyntheticResults(d);
    return d;
  }();
  return dir;
}

TEST(ViewerColoring, WeightUsesViridisOverThePercentileRange) {
  const AttributedCloud cloud = LineCloud(101);
  const Coloring c = ColorCloud(cloud, "weight");
  EXPECT_EQ(c.colormap, render::Colormap::kViridis);
  EXPECT_NEAR(c.range.min, 0.02, 1e-6);
  EXPECT_NEAR(c.range.max, 0.98, 1e-6);
  EXPECT_TRUE(ColorNear(c.colors[50], render::MapColor(render::Colormap::kViridis, 0.5)));
  EXPECT_TRUE(ColorNear(c.colors[0], render::MapColor(render::Colormap::kViridis, 0.0)));    // clamped below the range
  EXPECT_TRUE(ColorNear(c.colors[100], render::MapColor(render::Colormap::kViridis, 1.0)));  // clamped above it
}

TEST(ViewerColoring, HeightIsZThroughTurbo) {
  const Coloring c = ColorCloud(LineCloud(101), "height");
  EXPECT_EQ(c.colormap, render::Colormap::kTurbo);
  EXPECT_NEAR(c.range.min, 0.2, 1e-5);  // z = 0.1 i: 2nd and 98th percentile
  EXPECT_NEAR(c.range.max, 9.8, 1e-5);
  EXPECT_TRUE(ColorNear(c.colors[50], render::MapColor(render::Colormap::kTurbo, (5.0 - 0.2) / 9.6)));
}

TEST(ViewerColoring, ConsensusKeepsItsUnitRange) {
  const Coloring c = ColorCloud(LineCloud(11), "consensus");
  EXPECT_EQ(c.range.min, 0.0);
  EXPECT_EQ(c.range.max, 1.0);
  EXPECT_TRUE(ColorNear(c.colors[10], render::MapColor(render::Colormap::kViridis, 0.5)));  // consensus 0.5
}

TEST(ViewerColoring, ChoicesSkipAttributesWithoutValuesAndUnknownNamesThrow) {
  const AttributedCloud cloud = LineCloud(5);
  EXPECT_EQ(ColorChoices(cloud), (std::vector<std::string>{"height", "weight", "consensus"}));
  try {
    ColorCloud(cloud, "surprise");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("surprise"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("height, weight, consensus"), std::string::npos);
  }
}

TEST(ViewerColoring, ColorBarRunsFromMaxAtTheTopToMinAtTheBottom) {
  const render::Image bar = ColorBarImage(render::Colormap::kViridis, 4, 11);
  EXPECT_EQ(bar.At(0, 0), render::MapColor(render::Colormap::kViridis, 1.0));
  EXPECT_EQ(bar.At(3, 10), render::MapColor(render::Colormap::kViridis, 0.0));
  EXPECT_EQ(bar.At(2, 5), render::MapColor(render::Colormap::kViridis, 0.5));
  render::Image image(400, 200, {255, 255, 255, 255});
  const PixelRect r = PasteColorBar(image, render::Colormap::kTurbo);
  EXPECT_EQ(r.x + r.width, 400 - 16);
  EXPECT_EQ(image.At(r.x + 1, r.y), render::MapColor(render::Colormap::kTurbo, 1.0));
  EXPECT_EQ(image.At(r.x + 1, r.y + r.height - 1), render::MapColor(render::Colormap::kTurbo, 0.0));
  EXPECT_EQ(image.At(r.x - 1, r.y), (render::Rgba8{40, 40, 40, 255}));  // the frame
}

TEST(ViewerDisplayCloud, VoxelSubsampleKeepsTheFirstPointOfEachVoxel) {
  const AttributedCloud grid = GridCloud(100, 100, 0.1);  // 10 m x 10 m
  const std::vector<std::size_t> kept = VoxelSubsampleIndices(grid, 1.0);
  ASSERT_EQ(kept.size(), 100u);
  EXPECT_EQ(kept[0], 0u);
  EXPECT_EQ(kept[1], 10u);   // the next voxel along x starts at x index 10
  EXPECT_EQ(kept[10], 1000u);  // the second row of voxels starts at y index 10
  const AttributedCloud selected = SelectPoints(grid, kept);
  EXPECT_EQ((*selected.Find("weight"))[1], 10.0f);
  EXPECT_EQ(selected.points[1], grid.points[10]);
}

TEST(ViewerDisplayCloud, BudgetSubsampleFitsTheBudgetWithoutThrowingMostPointsAway) {
  const AttributedCloud grid = GridCloud(1000, 1000, 0.05);  // 1 M points on 50 m x 50 m
  const BudgetSubsample sub = SubsampleToBudget(grid, 20'000);
  EXPECT_LE(sub.cloud.Size(), 20'000u);
  EXPECT_GE(sub.cloud.Size(), 16'000u);  // 80 % of the budget
  EXPECT_GT(sub.voxel_m, 0.05);
  EXPECT_TRUE(sub.cloud.CheckConsistent().empty());
  // A start that is too coarse (the box estimate of a flat cloud) is refined down to the budget too.
  AttributedCloud flat = GridCloud(1000, 200, 0.05);  // 200 k points on 50 m x 10 m
  flat.points.back().z() = 100.0f;                      // and one high point: a 50 000 m^3 box
  const BudgetSubsample refined = SubsampleToBudget(flat, 150'000);
  EXPECT_LE(refined.cloud.Size(), 150'000u);
  EXPECT_GE(refined.cloud.Size(), 120'000u);
  const BudgetSubsample all = SubsampleToBudget(grid, 2'000'000);
  EXPECT_EQ(all.cloud.Size(), grid.Size());
  EXPECT_EQ(all.voxel_m, 0.0);
}

TEST(ViewerCamera, ProjectsLikeGluLookAtAndPerspective) {
  ViewCamera c;
  c.eye_world = {0, 0, 10};
  c.center_world = {0, 0, 0};
  c.up_world = {0, 1, 0};
  c.fov_y_deg = 90.0;
  c.width_px = 200;
  c.height_px = 100;
  const auto origin = c.Project({0, 0, 0});
  ASSERT_TRUE(origin);
  EXPECT_NEAR(origin->x(), 100.0, 1e-9);
  EXPECT_NEAR(origin->y(), 50.0, 1e-9);
  const auto up = c.Project({0, 5, 0});  // tan(45 deg) = 1: y = 5 at 10 m is half way to the top
  EXPECT_NEAR(up->y(), 25.0, 1e-9);
  const auto right = c.Project({5, 0, 0});  // aspect 2: a quarter of the way to the right edge
  EXPECT_NEAR(right->x(), 125.0, 1e-9);
  EXPECT_FALSE(c.Project({0, 0, 20}));  // behind the camera
}

TEST(ViewerCamera, OrbitTurnsTheEyeAboutTheVerticalThroughTheCentre) {
  ViewCamera c;
  c.center_world = {1, 2, 0};
  c.eye_world = {11, 2, 5};
  c.up_world = {0, 0, 1};
  const ViewCamera turned = Orbit(c, 90.0);
  EXPECT_NEAR((turned.eye_world - Eigen::Vector3d(1, 12, 5)).norm(), 0.0, 1e-9);
  EXPECT_EQ(turned.center_world, c.center_world);
}

TEST(ViewerCamera, PresetsSeeTheWholeBox) {
  render::Bounds3 box;
  box.Extend({-20, -10, 0});
  box.Extend({30, 15, 3});
  for (const char* preset : {"top", "orbit"}) {
    const ViewCamera c = MakeCamera(ParseCameraSpec(preset), box, 640, 400);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p((corner & 1) ? 30 : -20, (corner & 2) ? 15 : -10, (corner & 4) ? 3 : 0);
      const auto px = c.Project(p);
      ASSERT_TRUE(px) << preset;
      EXPECT_GE(px->x(), 0) << preset;
      EXPECT_LE(px->x(), 640) << preset;
      EXPECT_GE(px->y(), 0) << preset;
      EXPECT_LE(px->y(), 400) << preset;
    }
  }
  const ViewCamera top = MakeCamera(ParseCameraSpec("top"), box, 640, 400);
  EXPECT_LT(top.Project({-20, 0, 0})->x(), top.Project({30, 0, 0})->x());  // +x to the right
  EXPECT_GT(top.Project({0, -10, 0})->y(), top.Project({0, 15, 0})->y());  // +y up in the image
}

TEST(ViewerCamera, ParsesSpecsAndSizesAndRejectsBadOnes) {
  const CameraSpec explicit_spec = ParseCameraSpec("1,2,3,4,5,6");
  EXPECT_EQ(explicit_spec.preset, CameraPreset::kExplicit);
  EXPECT_EQ(explicit_spec.eye_world, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(explicit_spec.center_world, Eigen::Vector3d(4, 5, 6));
  EXPECT_THROW(ParseCameraSpec("side"), InputError);
  EXPECT_THROW(ParseCameraSpec("1,2,3,1,2,3"), InputError);
  EXPECT_THROW(ParseCameraSpec("1,2,3,4,5,x"), InputError);
  EXPECT_EQ(ParseSize("640x400"), Eigen::Vector2i(640, 400));
  EXPECT_THROW(ParseSize("640"), InputError);
  EXPECT_THROW(ParseSize("640x400x3"), InputError);
  EXPECT_THROW(ParseSize("8x8"), InputError);
}

TEST(ViewerScene, ReadsTheFolderWithFramesOfPosesLoopsAndSnapshots) {
  const ViewerScene scene = LoadScene(SyntheticFolder());
  EXPECT_FALSE(scene.IsBarePly());
  EXPECT_EQ(scene.map.Size(), 20'000u);
  EXPECT_EQ(scene.map_display.Size(), 20'000u);  // within the default budget
  ASSERT_EQ(scene.estimated.Size(), 198u);
  EXPECT_EQ(scene.pose_frames.front(), 2);  // no pose for the first two frames
  EXPECT_EQ(scene.pose_frames.back(), 199);
  EXPECT_EQ(scene.PoseOfFrame(100), std::optional<std::size_t>(98));
  EXPECT_FALSE(scene.PoseOfFrame(1));
  EXPECT_EQ(scene.FrameIndices().size(), 200u);
  ASSERT_EQ(scene.loops.size(), 6u);
  EXPECT_EQ(std::count_if(scene.loops.begin(), scene.loops.end(),
                          [](const LoopSegment& l) { return l.status == "committed"; }),
            2);
  EXPECT_EQ(scene.loops[0].query_world, scene.estimated.Position(180));  // frame 182
  EXPECT_EQ(scene.keyframes, (std::vector<long>{2, 5, 10, 20, 40, 60, 150, 160, 170, 182, 185, 195}));
  ASSERT_EQ(scene.snapshots.size(), 1u);
  EXPECT_EQ(scene.snapshots.begin()->first, 100);
}

TEST(ViewerScene, GroundTruthIsMovedOntoTheEstimate) {
  const ViewerScene scene = LoadScene(SyntheticFolder());
  ASSERT_TRUE(scene.ground_truth);
  // The synthetic estimate drifts by at most 0.3 * 0.02 * 200 * 0.05 m (+ 2 cm noise) from the truth.
  const std::size_t frame100 = 100;  // ground truth has every frame
  EXPECT_LT((scene.ground_truth->Position(frame100) - scene.estimated.Position(98)).norm(), 0.2);
}

TEST(ViewerScene, BudgetSubsamplesTheDisplayAndFullResolutionRestoresIt) {
  SceneOptions options;
  options.point_budget = 5'000;
  ViewerScene scene = LoadScene(SyntheticFolder(), options);
  EXPECT_LE(scene.map_display.Size(), 5'000u);
  EXPECT_GT(scene.map_display.Size(), 1'000u);
  EXPECT_GT(scene.display_voxel_m, 0.0);
  SetFullResolution(scene, true, options.point_budget);
  EXPECT_EQ(scene.map_display.Size(), 20'000u);
  EXPECT_EQ(scene.display_voxel_m, 0.0);
}

TEST(ViewerScene, OpensABarePlyAndNamesWhatItCannotOpen) {
  const fs::path ply = render::testing::FreshDir("viewer_bare") / "cloud.ply";
  results::WritePly(ply, LineCloud(7));
  const ViewerScene scene = LoadScene(ply);
  EXPECT_TRUE(scene.IsBarePly());
  EXPECT_EQ(scene.map.Size(), 7u);
  try {
    LoadScene(ply.parent_path() / "missing.txt");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.txt"), std::string::npos);
  }
}

TEST(ViewerScene, SnapshotFramesComeFromTheFileName) {
  EXPECT_EQ(SnapshotFrame("snapshots/frame_000108.ply"), std::optional<long>(108));
  EXPECT_FALSE(SnapshotFrame("frame_.ply"));
  EXPECT_FALSE(SnapshotFrame("frame_12a.ply"));
  EXPECT_FALSE(SnapshotFrame("map.ply"));
}

TEST(ViewerScene, AFrameScanIsMovedFromTheOdometryFrameIntoTheMapFrame) {
  const ViewerScene scene = LoadScene(SyntheticFolder());
  // Synthetic odometry drifts from the estimate; the snapshot of frame 100 is taken as odometry-frame.
  const Eigen::Isometry3d correction = scene.ScanCorrection(100);
  const Eigen::Isometry3d expected = scene.estimated.poses[98] * scene.odometry.poses[98].inverse();
  EXPECT_LT((correction.matrix() - expected.matrix()).norm(), 1e-12);
  EXPECT_GT(correction.translation().norm(), 0.01);  // not the identity: the test would prove nothing
  const AttributedCloud raw = results::ReadPly(scene.snapshots.at(100));
  const AttributedCloud moved = scene.FrameScan(100);
  ASSERT_EQ(moved.Size(), raw.Size());
  EXPECT_LT((moved.points[7] - (correction.cast<float>() * raw.points[7])).norm(), 1e-5);
  EXPECT_EQ(scene.FrameScan(50).Size(), 0u);  // no snapshot
  EXPECT_TRUE(scene.ScanCorrection(1).isApprox(Eigen::Isometry3d::Identity()));  // no pose
}

TEST(ViewerPicking, APixelNearAProjectedPoseGivesThatPoseAndItsFrame) {
  const ViewerScene scene = LoadScene(SyntheticFolder());
  render::Bounds3 box;
  for (std::size_t i = 0; i < scene.estimated.Size(); ++i) box.Extend(scene.estimated.Position(i));
  const ViewCamera camera = MakeCamera(ParseCameraSpec("top"), box, 800, 600);
  const Eigen::Vector2d pixel = *camera.Project(scene.estimated.Position(50));
  const auto pick = PickPose(scene, camera, pixel + Eigen::Vector2d(2, -1));
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->pose, 50u);
  EXPECT_EQ(pick->frame, 52);
  EXPECT_NEAR(pick->distance_px, std::sqrt(5.0), 1e-9);
  EXPECT_FALSE(PickPose(scene, camera, {-100, -100}));
  const auto point = NearestPoint(scene.map, scene.map.points[123].cast<double>() + Eigen::Vector3d(0, 0, 1e-4), 0.01);
  ASSERT_TRUE(point);
  EXPECT_EQ(scene.map.points[*point], scene.map.points[123]);
}

TEST(ViewerFramePanel, RowsAndMarksOfAFrame) {
  const ViewerScene scene = LoadScene(SyntheticFolder());
  const auto row = FrameRow(scene, 85);
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[0], (std::pair<std::string, std::string>{"index", "85"}));
  EXPECT_EQ(row[1], (std::pair<std::string, std::string>{"stamp_ns", "1600000008500000000"}));  // exact
  const auto degenerate = std::find_if(row.begin(), row.end(), [](const auto& kv) { return kv.first == "degenerate"; });
  ASSERT_NE(degenerate, row.end());
  EXPECT_EQ(degenerate->second, "1");
  EXPECT_EQ(FrameMarks(scene, 85), std::vector<std::string>{"degenerate"});
  EXPECT_EQ(FrameMarks(scene, 100), std::vector<std::string>{"snapshot"});
  EXPECT_EQ(FrameMarks(scene, 182), std::vector<std::string>{"loop"});
  EXPECT_TRUE(FrameRow(scene, 5000).empty());
  EXPECT_EQ(TimelineSummary(scene),
            "degenerate: 80-95 | loops: 150, 160, 170, 182, 185, 195 | snapshots: 100");
  EXPECT_EQ(TimelineSummary(scene, 2), "degenerate: 80-95 | loops: 150, 160, ... (+4) | snapshots: 100");
}

TEST(ViewerLayers, HideTurnsNamedLayersOffAndRejectsUnknownNames) {
  Layers layers;
  HideLayers("odometry,ground-truth", layers);
  EXPECT_FALSE(layers.odometry);
  EXPECT_FALSE(layers.ground_truth);
  EXPECT_TRUE(layers.estimated);
  EXPECT_TRUE(layers.map);
  try {
    HideLayers("map,trees", layers);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'trees'"), std::string::npos);
  }
}

}  // namespace
}  // namespace pgff::viewer
