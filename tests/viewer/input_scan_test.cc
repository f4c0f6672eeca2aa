// Frame scans that do not come from snapshots/: a sequence opened for a quick look (sensor frame) and a
// results folder's input re-read for frames without a snapshot (placed with the frame's estimated pose).
#include <gtest/gtest.h>

#include <filesystem>

#include "../render/synthetic_results.h"
#include "pgff/viewer/coloring.h"
#include "pgff/viewer/frame_panel.h"
#include "pgff/viewer/scene.h"
#include "pgff/viewer/viewer.h"
#include "test_clouds.h"

namespace pgff::viewer {
namespace {

namespace fs = std::filesystem;

ViewerScene SyntheticScene() {
  static const fs::path dir = [] {
    const fs::path d = render::testing::FreshDir("viewer_input_scan");
    render::testing::WriteSyntheticResults(d);
    return d;
  }();
  return LoadScene(dir);
}

AttributedCloud ScanWithTimeAndRing() {
  AttributedCloud scan;
  scan.points = {{1.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.5f}};
  scan.attributes = {{"time", {0.0f, 0.05f}}, {"ring", {3.0f, 7.0f}}};
  return scan;
}

TEST(ViewerInputScans, ASequenceSceneScrubsItsScansInTheSensorFrame) {
  const ViewerScene scene =
      SequenceScene("/data/seq", {{10, ScanWithTimeAndRing()}, {11, testing::LineCloud(5)}});
  EXPECT_TRUE(scene.IsSequence());
  EXPECT_FALSE(scene.IsBarePly());
  EXPECT_EQ(scene.FrameIndices(), (std::vector<long>{10, 11}));
  EXPECT_EQ(scene.ScanSource(10), "sequence");
  EXPECT_EQ(scene.ScanSource(12), "");
  const AttributedCloud scan = scene.FrameScan(10);
  ASSERT_EQ(scan.Size(), 2u);
  EXPECT_EQ(scan.points[1], Eigen::Vector3f(0.0f, 2.0f, 0.5f));  // not moved
  EXPECT_EQ(scene.input_note, "2 frames of /data/seq in the sensor frame");
  EXPECT_EQ(ScanSourceText(scene, 11), "scan: sensor frame");
  ViewState state;
  state.frame = 10;
  EXPECT_TRUE(ShowsScan(scene, state));
}

TEST(ViewerInputScans, AFolderFrameWithoutSnapshotIsReReadAndPlacedAtItsEstimatedPose) {
  ViewerScene scene = SyntheticScene();  // snapshot of frame 100 only
  EXPECT_EQ(scene.ScanSource(50), "");
  EXPECT_EQ(ScanSourceText(scene, 50), "no scan: no snapshot");
  scene.input_note = "the input /gone is not available";
  EXPECT_EQ(ScanSourceText(scene, 50), "no scan: no snapshot; the input /gone is not available");
  int reads = 0;
  scene.input_scans = [&reads](long frame) {
    ++reads;
    return frame == 50 ? ScanWithTimeAndRing() : AttributedCloud{};
  };
  EXPECT_EQ(scene.ScanSource(50), "input");
  EXPECT_EQ(scene.ScanSource(100), "snapshot");  // a snapshot wins over the input
  EXPECT_EQ(scene.ScanSource(1), "");            // frame 1 has no pose to place its scan
  EXPECT_EQ(ScanSourceText(scene, 1), "no scan: the frame has no pose");
  EXPECT_EQ(ScanSourceText(scene, 50), "scan: re-read from the input");
  const Eigen::Isometry3d& T_world_body = scene.estimated.poses[*scene.PoseOfFrame(50)];
  const AttributedCloud scan = scene.FrameScan(50);
  ASSERT_EQ(scan.Size(), 2u);
  EXPECT_LT((scan.points[1].cast<double>() - T_world_body * Eigen::Vector3d(0, 2, 0.5)).norm(), 1e-5);
  EXPECT_FALSE((T_world_body * Eigen::Vector3d(0, 2, 0.5)).isApprox(Eigen::Vector3d(0, 2, 0.5)));
  scene.FrameScan(50);  // scrubbing back and forth re-reads a log: the last scan is kept
  EXPECT_EQ(reads, 1);
}

TEST(ViewerInputScans, AScanIsColouredByWhatItHas) {
  const AttributedCloud input = ScanWithTimeAndRing();
  EXPECT_EQ(ScanColorAttribute(input, "ring"), "ring");
  EXPECT_EQ(ScanColorAttribute(input, "weight"), "time");  // an input scan has no weights
  EXPECT_EQ(ScanColorAttribute(testing::LineCloud(5), "surprise"), "weight");
  AttributedCloud bare;
  bare.points = {{0, 0, 1}};
  EXPECT_EQ(ScanColorAttribute(bare, "weight"), "height");
}

}  // namespace
}  // namespace pgff::viewer
